#pragma once
// Errors shared by every seek library.
//
// Three tiers, as in Drake: SEEK_DEBUG_ASSERT (debug builds only), SEEK_CHECK (always-on
// invariants: a failure is a bug in seek and throws InternalError), and InputError (the user's
// input is wrong: it names where and what was expected, and the gRPC layer turns it into
// INVALID_ARGUMENT with `where` as the field path).

#include <cassert>
#include <stdexcept>
#include <string>

namespace seek {

// Bad user input. `where` is a location a person can find: "demo.csv:41: column 1 (t)" or a
// message field path such as "demonstrations[1].samples[40].t".
class InputError : public std::runtime_error {
 public:
  InputError(std::string where, std::string detail)
      : std::runtime_error(where.empty() ? detail : where + ": " + detail),
        where_(std::move(where)),
        detail_(std::move(detail)) {}

  const std::string& where() const { return where_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string where_;
  std::string detail_;
};

// Input beyond a documented limit (too many samples, too many waypoints): the request may be
// fine in itself but asks for more than seek serves. The gRPC layer answers RESOURCE_EXHAUSTED.
class LimitError : public InputError {
 public:
  using InputError::InputError;
};

// A broken invariant inside seek: never the user's fault.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// Work stopped because the caller asked (deadline or cancellation); not a partial result.
class CancelledError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void throw_internal_error(const char* condition, const char* file, int line);

}  // namespace seek

#define SEEK_CHECK(condition)         \
  ((condition) ? static_cast<void>(0) \
               : ::seek::throw_internal_error(#condition, __FILE__, __LINE__))

#ifdef NDEBUG
#define SEEK_DEBUG_ASSERT(condition) static_cast<void>(0)
#else
#define SEEK_DEBUG_ASSERT(condition) assert(condition)
#endif
