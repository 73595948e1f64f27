#pragma once
// One gRPC call as seek's services run it: the caller checked against the access list, seek's
// exceptions mapped to status codes one to one, a log line, and the call counted in the metrics.
//
//   not on the access list -> PERMISSION_DENIED (no client certificate: UNAUTHENTICATED)
//   InputError -> INVALID_ARGUMENT     LimitError -> RESOURCE_EXHAUSTED
//   CancelledError -> DEADLINE_EXCEEDED (past the deadline) or CANCELLED
//   UnavailableError -> UNAVAILABLE     NotFoundError -> NOT_FOUND
//   anything else -> INTERNAL (a bug in seek)

#include <grpcpp/server_context.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <stdexcept>
#include <string>

#include "services/base/error.h"
#include "services/rpc/access_list.h"
#include "services/rpc/call_metrics.h"

namespace seek::rpc {

// A dependency of the service (its store) cannot serve now; the client may retry.
class UnavailableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What the call asks for does not exist (NOT_FOUND).
class NotFoundError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What handle_call needs of a service: where its calls are counted, and who may make them.
struct CallShell {
  CallMetrics* metrics;
  const AccessList* access = nullptr;  // null: every client the listener admits may call all
};

// What one call's log line says besides its method, status and duration.
struct CallRecord {
  CallRecord(const char* name, CallClass of_class, std::size_t bytes = 0)
      : method(name), call_class(of_class), request_bytes(bytes) {}
  const char* method;
  CallClass call_class;
  std::size_t request_bytes;
  std::size_t reply_bytes = 0;
  std::string details;  // " key=value ..." of the service's choosing
};

inline bool past_deadline(const grpc::ServerContext* context) {
  return std::chrono::system_clock::now() >= context->deadline();
}

template <class Body>
grpc::Status handle_call(const CallShell& shell, grpc::ServerContext* context, CallRecord record,
                         Body&& body) {
  const auto start = std::chrono::steady_clock::now();
  shell.metrics->record_start(record.method);
  const std::string client = client_identity(*context);
  grpc::Status status = shell.access ? shell.access->check(client, record.call_class, record.method)
                                     : grpc::Status::OK;
  if (status.ok()) {
    try {
      body(record);
    } catch (const LimitError& e) {
      status = grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, e.what());
    } catch (const InputError& e) {
      status = grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, e.what());
    } catch (const CancelledError&) {
      status =
          past_deadline(context)
              ? grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                             "the deadline passed while working; no partial result is returned")
              : grpc::Status(grpc::StatusCode::CANCELLED, "the call was cancelled");
    } catch (const UnavailableError& e) {
      status = grpc::Status(grpc::StatusCode::UNAVAILABLE, e.what());
    } catch (const NotFoundError& e) {
      status = grpc::Status(grpc::StatusCode::NOT_FOUND, e.what());
    } catch (const std::exception& e) {
      status = grpc::Status(grpc::StatusCode::INTERNAL,
                            std::string("internal error (a bug in seek): ") + e.what());
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  shell.metrics->record(record.method, status.error_code(), seconds);
  if (!status.ok()) record.reply_bytes = 0;
  spdlog::info("method={} status={} ms={:.3f} request_bytes={} reply_bytes={}{}{}{}{}",
               record.method, status_code_name(status.error_code()), seconds * 1000,
               record.request_bytes, record.reply_bytes, client.empty() ? "" : " client=", client,
               record.details, status.ok() ? "" : " error=", status.error_message());
  return status;
}

}  // namespace seek::rpc
