#pragma once
// A unary call that returns by its deadline even when the transport never completes it. gRPC's
// own deadline ends a call in every case we can provoke, but a robot that waits forever on a plan
// is stuck with the arm held; grpc/grpc#22004 and #22999 report synchronous calls blocked past
// their deadlines when a peer vanished. So the call is made on the callback API and waited on
// with a clock of our own; past the deadline and a grace it is cancelled, and if even the cancel
// is not answered, abandoned: its state lives on until gRPC completes it, and the caller gets
// DEADLINE_EXCEEDED and may try another replica. The call's state is destroyed on a caller's
// thread, never on gRPC's (see detail::bury).
//
//   v1::SearchPlan reply;
//   grpc::Status s = rpc::bounded_call(10.0, request, &reply,
//       [&](auto* context, auto* req, auto* rep, auto done) {
//         stub->async()->PlanSearch(context, req, rep, std::move(done));
//       });

#include <grpcpp/client_context.h>
#include <grpcpp/support/status.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "services/rpc/client_channel.h"

namespace seek::rpc {

// Beyond the deadline: how long a call may take to report it, and then to honour a cancel.
inline constexpr std::chrono::milliseconds kDeadlineGrace{2000};
inline constexpr std::chrono::milliseconds kCancelGrace{1000};

namespace detail {

struct AbandonedCall {
  virtual ~AbandonedCall() = default;
};

// Where a call abandoned past its deadline is left when gRPC finally completes it, to be
// destroyed by the next bounded_call on a caller's thread. A ClientContext may hold the last
// reference to its channel, and a channel destroyed on gRPC's own callback thread crashes or
// deadlocks (grpc/grpc#37858, #37198; seen here as "ref_counted.h: assertion failed: prior > 0").
inline std::mutex& graveyard_mutex() {
  static std::mutex m;
  return m;
}
inline std::vector<std::unique_ptr<AbandonedCall>>& graveyard() {
  static std::vector<std::unique_ptr<AbandonedCall>> calls;
  return calls;
}
inline void bury(AbandonedCall* call) {
  const std::lock_guard lock(graveyard_mutex());
  graveyard().emplace_back(call);
}
inline void clear_graveyard() {
  std::vector<std::unique_ptr<AbandonedCall>> gone;
  {
    const std::lock_guard lock(graveyard_mutex());
    gone.swap(graveyard());
  }
}  // destroyed here, on the caller's thread

}  // namespace detail

template <class Request, class Reply, class Start>
grpc::Status bounded_call(double seconds, Request request, Reply* reply, Start start) {
  struct Call : detail::AbandonedCall {
    grpc::ClientContext context;
    Request request;
    Reply reply;
    std::mutex mutex;
    std::condition_variable finished_cv;
    bool finished = false, abandoned = false;
    grpc::Status status;
  };
  detail::clear_graveyard();
  // The caller owns the call and destroys it on its own thread; the callback touches it only
  // under the mutex, and takes it over only when the caller has abandoned it.
  auto owned = std::make_unique<Call>();
  Call* call = owned.get();
  call->request = std::move(request);
  set_deadline(call->context, seconds);
  start(&call->context, &call->request, &call->reply,
        std::function<void(grpc::Status)>([call](grpc::Status status) {
          std::unique_lock lock(call->mutex);
          if (call->abandoned) {
            lock.unlock();
            detail::bury(call);
            return;
          }
          call->status = std::move(status);
          call->finished = true;
          call->finished_cv.notify_one();
        }));
  const auto allowed = std::chrono::duration_cast<std::chrono::milliseconds>(
                           std::chrono::duration<double>(seconds)) +
                       kDeadlineGrace;
  const auto is_finished = [call] { return call->finished; };
  std::unique_lock lock(call->mutex);
  if (!call->finished_cv.wait_for(lock, allowed, is_finished)) {
    lock.unlock();
    call->context.TryCancel();
    lock.lock();
    if (!call->finished_cv.wait_for(lock, kCancelGrace, is_finished)) {
      call->abandoned = true;
      static_cast<void>(owned.release());  // the callback buries it when gRPC completes it
      return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                          "the call outlived its deadline and a cancel; abandoned after " +
                              std::to_string(allowed.count() + kCancelGrace.count()) + " ms");
    }
  }
  grpc::Status status = std::move(call->status);
  if (status.ok()) *reply = std::move(call->reply);
  return status;
}

}  // namespace seek::rpc
