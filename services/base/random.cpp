#include "services/base/random.h"

#include <cmath>

namespace seek {
namespace {
#include "services/base/ziggurat_tables.inc"
}  // namespace

std::uint64_t Random::below(std::uint64_t n) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t draw;
  do {
    draw = engine_();
  } while (draw >= limit);
  return draw % n;
}

double Random::normal() {
  for (;;) {
    const std::uint64_t draw = engine_();
    const unsigned layer = static_cast<unsigned>(draw & 0xFF);
    // Upper 53 bits -> u uniform in (-1, 1).
    const double u = (static_cast<double>(draw >> 11) + 0.5) * 0x1.0p-52 - 1.0;

    // Inside the layer's rectangle: accept at once (about 98.5 % of draws).
    if (std::fabs(u) < kZigguratRatio[layer]) return u * kZigguratX[layer];

    // Base layer beyond R: sample the tail (Marsaglia 1964).
    if (layer == 0) {
      double x, y;
      do {
        x = std::log(uniform_open()) / kZigguratR;
        y = std::log(uniform_open());
      } while (-2.0 * y < x * x);
      return u < 0 ? x - kZigguratR : kZigguratR - x;
    }

    // In the wedge between the rectangle and the curve: accept under the density.
    const double x = u * kZigguratX[layer];
    const double f0 = std::exp(-0.5 * (kZigguratX[layer] * kZigguratX[layer] - x * x));
    const double f1 = std::exp(-0.5 * (kZigguratX[layer + 1] * kZigguratX[layer + 1] - x * x));
    if (f1 + uniform() * (f0 - f1) < 1.0) return x;
  }
}

}  // namespace seek
