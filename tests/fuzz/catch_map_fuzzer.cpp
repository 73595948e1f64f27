// libFuzzer target: a catch-map CSV as seek-agent reads it for Bayesian continuations
// (DetectionModel::from_catch_map). Any input gives a model or throws InputError; a model
// answers every query with a probability in [0, 1].

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "services/base/error.h"
#include "services/planner/plan/continuation.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const seek::plan::DetectionModel model =
        seek::plan::DetectionModel::from_catch_map(text, "fuzz.csv", 10, 300, true);
    for (double b : {0.0, 1e-4, 1e-3, 1.0}) {
      for (double v : {0.0, 0.005, 1.0}) {
        const double p = model.probability(b, v);
        if (!(p >= 0 && p <= 1)) std::abort();
      }
    }
  } catch (const seek::InputError&) {
  }
  return 0;
}
