#pragma once
// Preparing demonstrations for learning: continuous rotations, the search frame, a uniform
// sample period.

#include "services/demonstration/demonstration.h"

namespace seek::learn {

// Rotation channels made continuous: jumps of more than pi between samples are unwrapped.
Demonstration unwrap_rotations(Demonstration demo);

// The demonstration re-expressed relative to its own first pose, so that it starts at the
// origin: p' = Rz(-rz0) (p - p0) for the translations and r' = r - r0 for the rotations
// (rotations about x and y are treated as small angles). If there is no rz channel the frame
// is only translated. Wrench channels are rotated into the same frame (forces and torques
// about z keep their meaning as a vector; tz is unchanged).
Demonstration to_search_frame(const Demonstration& demo);

// Median of the sample periods t[i+1] - t[i].
double median_period(const Demonstration& demo);

// True when some sample period differs from the median by more than `tolerance` (relative).
bool has_irregular_period(const Demonstration& demo, double tolerance = 0.05);

// Linear interpolation of every channel at t0, t0 + period, ... up to the last timestamp.
Demonstration resample_uniform(const Demonstration& demo, double period);

}  // namespace seek::learn
