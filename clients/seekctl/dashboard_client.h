#pragma once
// seekctl's reader of seek-aggregator's dashboard JSON (--http): the same replies as the gRPC
// calls (protobuf's JSON mapping), for where only the dashboard's HTTP port is reachable.

#include <google/protobuf/message.h>

#include <string>

#include "seek/v1/aggregator.pb.h"

namespace seek::cli {

// GET http://`address``path`?`query` into `reply`. Throws RemoteError for a connection or HTTP
// failure (with the server's error message), InputError for a reply that is not the message.
void read_dashboard(const std::string& address, const std::string& path, const std::string& query,
                    double timeout, google::protobuf::Message* reply);

// The dashboard's query parameters for a filter (dashboard.h), URL-encoded, joined with '&'.
std::string filter_query(const v1::TrialFilter& filter);

}  // namespace seek::cli
