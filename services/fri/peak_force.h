#pragma once
// The peak contact force both ends of the FRI link report for a trial: the norm of the measured
// force (estimatedExternalWrench, N) low-passed at 30 Hz (first order), the highest value
// reached. One quantity, so seek-sim's ground truth and seek-agent's journal can be compared:
// a 1 ms sample of an impact shows how stiff the contact solver is, not what the part bore.
// Real-time safe.

#include <algorithm>
#include <numbers>

namespace seek::fri {

class PeakForce {
 public:
  static constexpr double kCutoffHz = 30;

  void reset() { filtered_ = peak_ = 0; }
  // One sample, `dt` s after the last.
  void add(double force, double dt) {
    filtered_ += alpha(dt) * (force - filtered_);
    peak_ = std::max(peak_, filtered_);
  }
  double filtered() const { return filtered_; }
  // How far one sample `dt` after the last moves the filtered force, per newton between them.
  static double alpha(double dt) { return dt / (dt + 1.0 / (2 * std::numbers::pi * kCutoffHz)); }
  double peak() const { return peak_; }

 private:
  double filtered_ = 0;
  double peak_ = 0;
};

}  // namespace seek::fri
