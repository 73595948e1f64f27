#pragma once
// A unary call that returns by its deadline even when the transport never completes it. gRPC's
// own deadline ends a call in every case we can provoke, but a robot that waits forever on a plan
// is stuck with the arm held; grpc/grpc#22004 and #22999 report synchronous calls blocked past
// their deadlines when a peer vanished. So the call is made on the callback API and waited on
// with a clock of our own; past the deadline and a grace it is cancelled, and if even the cancel
// is not answered, abandoned: its state lives on with the callback, and the caller gets
// DEADLINE_EXCEEDED and may try another replica.
//
//   v1::SearchPlan reply;
//   grpc::Status s = rpc::bounded_call(10.0, request, &reply,
//       [&](auto* context, auto* req, auto* rep, auto done) {
//         stub->async()->PlanSearch(context, req, rep, std::move(done));
//       });

#include <grpcpp/client_context.h>
#include <grpcpp/support/status.h>

#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <string>
#include <utility>

#include "services/rpc/client_channel.h"

namespace seek::rpc {

// Beyond the deadline: how long a call may take to report it, and then to honour a cancel.
inline constexpr std::chrono::milliseconds kDeadlineGrace{2000};
inline constexpr std::chrono::milliseconds kCancelGrace{1000};

template <class Request, class Reply, class Start>
grpc::Status bounded_call(double seconds, Request request, Reply* reply, Start start) {
  struct Call {
    grpc::ClientContext context;
    Request request;
    Reply reply;
    std::promise<grpc::Status> done;
  };
  auto call = std::make_shared<Call>();
  call->request = std::move(request);
  set_deadline(call->context, seconds);
  std::future<grpc::Status> finished = call->done.get_future();
  start(&call->context, &call->request, &call->reply,
        std::function<void(grpc::Status)>(
            [call](grpc::Status status) { call->done.set_value(std::move(status)); }));
  const auto allowed = std::chrono::duration_cast<std::chrono::milliseconds>(
                           std::chrono::duration<double>(seconds)) +
                       kDeadlineGrace;
  if (finished.wait_for(allowed) != std::future_status::ready) {
    call->context.TryCancel();
    if (finished.wait_for(kCancelGrace) != std::future_status::ready) {
      return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                          "the call outlived its deadline and a cancel; abandoned after " +
                              std::to_string(allowed.count() + kCancelGrace.count()) + " ms");
    }
  }
  grpc::Status status = finished.get();
  if (status.ok()) *reply = std::move(call->reply);
  return status;
}

}  // namespace seek::rpc
