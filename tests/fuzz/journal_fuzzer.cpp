// libFuzzer target: an agent journal as seek-agent, its telemetry publisher and seekctl stats
// read it back (JSON lines, perhaps torn by a crash). Any bytes read as entries or throw
// std::runtime_error; an outcome that reads survives the DDS sample conversion unchanged (unset
// and default fields alike), or is refused with an InputError (a NUL inside a string).

#include <google/protobuf/util/message_differencer.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include "services/base/error.h"
#include "services/records/journal.h"
#include "services/telemetry/outcome.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/seek_journal_fuzz_" + std::to_string(getpid()) + ".journal";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    for (const seek::v1::JournalEntry& entry : seek::records::read_journal(path)) {
      if (!entry.has_outcome()) continue;
      std::unique_ptr<seek::telemetry::OutcomeSample> sample;
      try {
        sample = std::make_unique<seek::telemetry::OutcomeSample>(entry.outcome());
      } catch (const seek::InputError&) {
        continue;
      }
      const seek::v1::TrialRecord back = seek::telemetry::to_record(sample->sample());
      std::string diff;
      google::protobuf::util::MessageDifferencer differ;
      differ.set_message_field_comparison(google::protobuf::util::MessageDifferencer::EQUIVALENT);
      differ.ReportDifferencesToString(&diff);
      if (!differ.Compare(entry.outcome(), back)) {
        std::fprintf(stderr, "the DDS sample changed the outcome:\n%s", diff.c_str());
        std::abort();
      }
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
