#pragma once
// Cooperative cancellation of long planning: the gRPC layer wires it to the call's deadline.

#include <functional>

#include "services/base/error.h"

namespace seek::plan {

// Returns true when the work should stop. Empty: never.
using CancellationCheck = std::function<bool()>;

inline void throw_if_cancelled(const CancellationCheck& cancelled) {
  if (cancelled && cancelled()) throw CancelledError("planning was cancelled (deadline or client)");
}

}  // namespace seek::plan
