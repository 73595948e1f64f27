#pragma once
// Savitzky-Golay smoothing of a sequence of points, per coordinate, as
// scipy.signal.savgol_filter(x, window_length, polyorder, axis=0, mode=...) computes it.
//
// Inside, each output is the value at the window's centre of the least-squares polynomial of
// degree `order` through the `window` samples around it (a fixed convolution). At the ends,
// kInterp fits one polynomial to the first (last) `window` samples and evaluates it there;
// kMirror, kNearest and kConstant pad as scipy.ndimage does ('mirror' reflects without
// repeating the end sample, 'nearest' repeats it, 'constant' pads zeros). A wrapping mode is
// deliberately absent: it would join the end of an open path to its start.

#include <Eigen/Core>

#include "services/planner/plan/search_plan.h"

namespace seek::plan {

// Throws InputError (naming `what`, e.g. "--window") unless window is odd and positive,
// 0 <= order < window (any order when window is 1: no smoothing), and window <= samples.
void validate_savitzky_golay(int window, int order, Eigen::Index samples, const std::string& what);

// The convolution weights of the centred window (sum to 1).
Eigen::VectorXd savitzky_golay_weights(int window, int order);

// Smooths every column of `samples` (one sample per row).
Eigen::MatrixXd savitzky_golay(const Eigen::MatrixXd& samples, int window, int order,
                               SmoothingEdge edge);

}  // namespace seek::plan
