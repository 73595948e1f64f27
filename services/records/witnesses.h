#pragma once
// How closely the two witnesses of a trial must agree: seek-agent's record and seek-sim's
// truth (seekctl verify, and the fault-injection tests, apply the same rule).

#include "seek/v1/agent.pb.h"

namespace seek::records {

// The relative difference the two peak forces of a trial may have. Both low-pass the same
// measured force, but the agent only the measurements it received: with a share f of them
// lost, its filtered force is noisier and its peak higher. 5 %, plus 5 f: the fault tests
// measured up to 10.1 % at f = 2.0 % (corrupt:p=0.02).
double peak_force_relative_tolerance(const v1::TrialRecord& record);

}  // namespace seek::records
