#pragma once
// seekctl's reader of seek-aggregator's dashboard JSON (--http): the same replies as the gRPC
// calls (protobuf's JSON mapping), for where only the dashboard's HTTP port is reachable.

#include <google/protobuf/message.h>

#include <string>

#include "clients/seekctl/remote.h"
#include "seek/v1/aggregator.pb.h"

namespace seek::cli {

// GET `path`?`query` from the dashboard at options.dashboard into `reply`: over HTTPS with
// options' TLS files when tls_ca is set, else plain HTTP; within options.timeout. Throws
// RemoteError for a connection or HTTP failure (with the server's error message), InputError for
// a reply that is not the message.
void read_dashboard(const RemoteOptions& options, const std::string& path, const std::string& query,
                    google::protobuf::Message* reply);

// The dashboard's query parameters for a filter (dashboard.h), URL-encoded, joined with '&'.
std::string filter_query(const v1::TrialFilter& filter);

}  // namespace seek::cli
