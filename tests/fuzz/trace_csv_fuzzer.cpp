// libFuzzer target: the trace CSV reader behind seekctl plot trace. Any input either parses or
// throws InputError; nothing else may happen, and what parses is finite and in time order.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "services/base/error.h"
#include "services/records/trace_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  seek::records::Trace trace;
  try {
    trace = seek::records::parse_trace_csv(text, "fuzz.csv");
  } catch (const seek::InputError&) {
    return 0;
  }
  if (trace.t.size() < 2 || !trace.pose.allFinite() || !trace.wrench.allFinite()) std::abort();
  for (Eigen::Index i = 1; i < trace.t.size(); ++i) {
    if (!(trace.t[i] > trace.t[i - 1])) std::abort();
  }
  return 0;
}
