#pragma once
// Which client identities may make which calls: the allow-list every seek gRPC service checks
// in handle_call, before the call's work. An identity is the common name of the client's
// certificate (mTLS), so the list is only meaningful with --tls-client-ca.
//
// The file, one client per line ('#' starts a comment):
//   IDENTITY  CLASS [CLASS...]
// IDENTITY is a certificate CN, or a prefix ending in '*' (robot-* matches robot-7); the first
// matching line decides. CLASS is one of
//   planning    seek.v1.Planner: FitSkill, UploadDemonstrations, PlanSearch, ScorePlan, RefineSkill
//   statistics  the aggregator's reads: GetStats, ListTrials, ListRobots, ListSkills, GetSkill
//   admin       what changes the fleet: PublishSkill
// Health checking and reflection stay open to every client the TLS handshake admitted.

#include <grpcpp/server_context.h>
#include <grpcpp/support/status.h>

#include <string>
#include <vector>

namespace seek::rpc {

enum class CallClass { kPlanning, kStatistics, kAdmin };
const char* call_class_name(CallClass call_class);  // "planning", "statistics", "admin"

class AccessList {
 public:
  // Throws InputError naming the file, the line and the field.
  static AccessList load(const std::string& path);
  static AccessList parse(const std::string& text, const std::string& source);

  // OK, UNAUTHENTICATED (no client certificate) or PERMISSION_DENIED, with what to do next.
  grpc::Status check(const std::string& identity, CallClass call_class, const char* method) const;

 private:
  struct Rule {
    std::string identity;  // without the trailing '*' when `prefix`
    bool prefix = false;
    unsigned classes = 0;  // bit per CallClass
  };
  std::string source_;
  std::vector<Rule> rules_;
};

// The common name of the certificate the client presented, or "" (plaintext, TLS without one).
std::string client_identity(const grpc::ServerContext& context);

}  // namespace seek::rpc
