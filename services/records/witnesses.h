#pragma once
// How closely the two witnesses of a trial must agree: seek-agent's record and seek-sim's
// truth (seekctl verify, and the fault-injection tests, apply the same rule).

#include "seek/v1/agent.pb.h"
#include "seek/v1/campaign.pb.h"

namespace seek::records {

// The difference in N the two peak forces of a trial may have. Both low-pass the same measured
// force (fri::PeakForce), but the agent only the measurements it received:
//  - 5 % of the truth's peak (float on the wire, the tare);
//  - with any lost, the most one lost sample can move the filter: alpha of a period times the
//    force's highest sample (the truth's max_raw_force). In a contact's chatter a lost low
//    sample leaves two high ones adjacent, and the agent's peak rises by up to that much;
//  - and 5 f of the peak for a share f lost, for losses close enough together to add up (the
//    fault tests measured up to 10.1 % at f = 2.0 %, corrupt:p=0.02).
// At least `floor` N.
double peak_force_tolerance(const v1::TrialRecord& record, const v1::TrialTruth& truth,
                            double floor);

}  // namespace seek::records
