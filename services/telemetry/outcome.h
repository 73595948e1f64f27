#pragma once
// seek.v1.TrialRecord (the journal's outcome) <-> the TrialOutcome DDS sample, field by field.

#include <string>
#include <vector>

#include "seek/telemetry/telemetry.h"
#include "seek/v1/agent.pb.h"

namespace seek::telemetry {

class OutcomeSigner;

// A TrialOutcome sample pointing into strings it owns: valid as long as this object.
class OutcomeSample {
 public:
  // Throws InputError naming the field if a string holds a NUL character (DDS strings end there).
  explicit OutcomeSample(v1::TrialRecord record, double published_at = 0);
  OutcomeSample(const OutcomeSample&) = delete;
  OutcomeSample& operator=(const OutcomeSample&) = delete;
  const seek_telemetry_TrialOutcome& sample() const { return sample_; }
  const v1::TrialRecord& record() const { return record_; }
  void set_published_at(double unix_s) { sample_.published_at = unix_s; }
  // A secure fleet's robot signs each outcome before its first publication.
  void sign(const OutcomeSigner& signer);

 private:
  v1::TrialRecord record_;
  std::string options_json_;
  std::string triggers_json_;
  std::vector<char*> plan_ids_;
  std::string signer_certificate_;
  std::vector<unsigned char> signature_;
  seek_telemetry_TrialOutcome sample_{};
};

// Throws InputError naming the trial and field if the sample's options JSON is not PlanOptions.
v1::TrialRecord to_record(const seek_telemetry_TrialOutcome& sample);

}  // namespace seek::telemetry
