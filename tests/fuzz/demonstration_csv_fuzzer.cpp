// libFuzzer target: the demonstration CSV reader. Any input either parses or throws InputError;
// nothing else may happen (no crash, no other exception, no sanitizer report), and whatever
// parses writes back to a CSV that parses to the same numbers.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "services/base/error.h"
#include "services/demonstration/demonstration_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  seek::Demonstration demo;
  try {
    demo = seek::parse_demonstration_csv(text, "fuzz.csv");
  } catch (const seek::InputError&) {
    return 0;
  }
  const seek::Demonstration again =
      seek::parse_demonstration_csv(seek::format_demonstration_csv(demo), "again.csv");
  if (again.t != demo.t || again.values != demo.values || again.channels != demo.channels)
    std::abort();
  return 0;
}
