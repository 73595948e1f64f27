#include "services/telemetry/outcome.h"

#include "services/base/error.h"
#include "services/telemetry/dds.h"
#include "services/telemetry/fleet_identity.h"

namespace seek::telemetry {
namespace {

template <class Sequence, class Bytes>
void point_at(Sequence& sequence, Bytes& bytes) {
  sequence._length = sequence._maximum = static_cast<uint32_t>(bytes.size());
  sequence._buffer = reinterpret_cast<unsigned char*>(bytes.data());
}

}  // namespace

OutcomeSample::OutcomeSample(v1::TrialRecord record, double published_at)
    : record_(std::move(record)), bytes_(record_.SerializeAsString()) {
  if (record_.trial_id().find('\0') != std::string::npos) {
    throw InputError("TrialOutcome " + record_.trial_id() + ": trial_id",
                     "holds a NUL character, which a DDS key string cannot carry");
  }
  sample_.trial_id = sample_string(record_.trial_id());
  point_at(sample_.record, bytes_);
  sample_.published_at = published_at;
  sample_.signer_certificate = sample_string(signer_certificate_);
}

void OutcomeSample::sign(const IdentitySigner& signer) {
  signature_ = signer.sign(bytes_);
  signer_certificate_ = signer.certificate_pem();
  sample_.signer_certificate = sample_string(signer_certificate_);
  point_at(sample_.signature, signature_);
}

std::string record_bytes(const seek_telemetry_TrialOutcome& sample) {
  if (sample.record._length == 0) return {};
  return std::string(reinterpret_cast<const char*>(sample.record._buffer), sample.record._length);
}

v1::TrialRecord to_record(const seek_telemetry_TrialOutcome& sample) {
  const std::string key = text_of(sample.trial_id);
  v1::TrialRecord record;
  if (!record.ParseFromString(record_bytes(sample))) {
    throw InputError("TrialOutcome " + key + ": record", "not a serialised seek.v1.TrialRecord (" +
                                                             std::to_string(sample.record._length) +
                                                             " bytes)");
  }
  if (record.trial_id() != key) {
    throw InputError("TrialOutcome " + key + ": record.trial_id",
                     "is '" + record.trial_id() + "', not the sample's key");
  }
  return record;
}

}  // namespace seek::telemetry
