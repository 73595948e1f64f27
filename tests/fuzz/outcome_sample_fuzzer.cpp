// libFuzzer target: a TrialOutcome sample as a secure fleet's aggregator receives it, through
// the checks it runs before storing (to_record, then OutcomeVerifier). The input's first byte
// picks how the sample is signed, the rest is the outcome (TrialRecord JSON):
//   0 unsigned   1 signed by robot-0   2 signed by robot-0, then a byte of the record
//   altered   3 signed by a revoked robot   (+4: the sample's key replaced by the record's
//   label, as a hostile robot could send it)
// Whatever the bytes, a sample is valid only if robot-0 signed exactly it under its own id and
// key, and a valid sample is stored as robot-0's. The fleet's PKI is made at start with seek-pki.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "services/base/error.h"
#include "services/planner/convert/json.h"
#include "services/telemetry/dds.h"
#include "services/telemetry/fleet_credentials.h"
#include "services/telemetry/outcome.h"
#include "services/telemetry/outcome_signature.h"

namespace {

using seek::telemetry::Verdict;

struct Fleet {
  std::unique_ptr<seek::telemetry::OutcomeVerifier> verifier;
  std::unique_ptr<seek::telemetry::IdentitySigner> robot, revoked;
};

Fleet* fleet = nullptr;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "outcome_sample_fuzzer: %s\n", what.c_str());
  std::abort();
}

void seek_pki(const std::string& arguments) {
  const std::string command =
      std::string(SEEK_SOURCE_DIR) + "/deploy/pki/seek-pki " + arguments + " >/dev/null";
  if (std::system(command.c_str()) != 0) fail("seek-pki " + arguments + " failed");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const std::string pki = "/tmp/seek_outcome_fuzz_" + std::to_string(getpid());
  seek_pki("init " + pki + " --fleet fuzz");
  seek_pki("aggregator " + pki + " aggregator");
  seek_pki("robot " + pki + " robot-0");
  seek_pki("robot " + pki + " robot-9");
  seek_pki("revoke " + pki + " robot-9");
  const auto member = [&](const char* name) {
    return seek::telemetry::FleetCredentials(pki + "/members/" + name);
  };
  fleet = new Fleet{std::make_unique<seek::telemetry::OutcomeVerifier>(member("aggregator")),
                    std::make_unique<seek::telemetry::IdentitySigner>(member("robot-0")),
                    std::make_unique<seek::telemetry::IdentitySigner>(member("robot-9"))};
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int mode = data[0] % 8;
  seek::v1::TrialRecord record;
  std::unique_ptr<seek::telemetry::OutcomeSample> sample;
  try {
    seek::convert::from_json(std::string(reinterpret_cast<const char*>(data) + 1, size - 1),
                             "fuzz.json", &record);
    sample = std::make_unique<seek::telemetry::OutcomeSample>(record);
    if (mode % 4 == 1 || mode % 4 == 2) sample->sign(*fleet->robot);
    if (mode % 4 == 3) sample->sign(*fleet->revoked);
  } catch (const seek::InputError&) {
    return 0;  // not an outcome a robot could publish
  }
  seek_telemetry_TrialOutcome received = sample->sample();
  std::string altered = seek::telemetry::record_bytes(received);
  if (mode % 4 == 2 && !altered.empty()) {
    altered[altered.size() / 2] ^= static_cast<char>(1 + size % 255);
    received.record._buffer = reinterpret_cast<unsigned char*>(altered.data());
  }
  const std::string hostile_key = record.label();
  if (mode >= 4) received.trial_id = const_cast<char*>(hostile_key.c_str());

  try {
    const seek::v1::TrialRecord stored = seek::telemetry::to_record(received);
    if (stored.trial_id() != seek::telemetry::text_of(received.trial_id))
      fail("a record was accepted under another trial's key");
    const Verdict verdict = fleet->verifier->verify(received, stored);
    const bool expected_valid = mode % 4 == 1 && stored.robot_id() == "robot-0";
    if ((verdict == Verdict::kValid) != expected_valid)
      fail(std::string("verdict ") + seek::telemetry::verdict_name(verdict) + " for mode " +
           std::to_string(mode) + ", robot '" + stored.robot_id() + "'");
    if (mode % 4 == 0 && verdict != Verdict::kUnsigned) fail("an unsigned sample was not");
    if (mode % 4 == 3 && verdict != Verdict::kRevoked) fail("a revoked signer was not");
  } catch (const seek::InputError&) {
    // refused as the listener refuses it: counted as rejected, not acknowledged
  }
  return 0;
}
