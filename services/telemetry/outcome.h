#pragma once
// seek.v1.TrialRecord (the journal's outcome) <-> the TrialOutcome DDS sample: the record's
// serialised bytes under its trial id, so DDS carries the one schema the journal and the store
// share, and a signature covers exactly the bytes that travel.

#include <string>
#include <vector>

#include "seek/telemetry/telemetry.h"
#include "seek/v1/agent.pb.h"

namespace seek::telemetry {

class IdentitySigner;

// A TrialOutcome sample pointing into bytes it owns: valid as long as this object.
class OutcomeSample {
 public:
  // Throws InputError if the trial id holds a NUL character (the DDS key is a C string).
  explicit OutcomeSample(v1::TrialRecord record, double published_at = 0);
  OutcomeSample(const OutcomeSample&) = delete;
  OutcomeSample& operator=(const OutcomeSample&) = delete;
  const seek_telemetry_TrialOutcome& sample() const { return sample_; }
  const v1::TrialRecord& record() const { return record_; }
  void set_published_at(double unix_s) { sample_.published_at = unix_s; }
  // A secure fleet's robot signs each outcome before its first publication.
  void sign(const IdentitySigner& signer);

 private:
  v1::TrialRecord record_;
  std::string bytes_;
  std::string signer_certificate_;
  std::vector<unsigned char> signature_;
  seek_telemetry_TrialOutcome sample_{};
};

// The serialised record a sample carries (what its signature covers).
std::string record_bytes(const seek_telemetry_TrialOutcome& sample);

// Throws InputError naming the trial if the bytes are not a TrialRecord, or if the record's
// trial id is not the sample's key (a sample that would be stored under another instance).
v1::TrialRecord to_record(const seek_telemetry_TrialOutcome& sample);

}  // namespace seek::telemetry
