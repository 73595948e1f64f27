#include "services/rpc/access_list.h"

#include <fstream>
#include <sstream>

#include "services/base/error.h"

namespace seek::rpc {
namespace {

constexpr CallClass kClasses[] = {CallClass::kPlanning, CallClass::kStatistics, CallClass::kAdmin};

unsigned bit(CallClass call_class) { return 1u << static_cast<unsigned>(call_class); }

}  // namespace

const char* call_class_name(CallClass call_class) {
  switch (call_class) {
    case CallClass::kPlanning:
      return "planning";
    case CallClass::kStatistics:
      return "statistics";
    case CallClass::kAdmin:
      return "admin";
  }
  return "unknown";
}

AccessList AccessList::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot read this access list (--access-list)");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

AccessList AccessList::parse(const std::string& text, const std::string& source) {
  AccessList list;
  list.source_ = source;
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    Rule rule;
    if (!(words >> rule.identity)) continue;
    const std::string at = source + ":" + std::to_string(number);
    rule.prefix = rule.identity.back() == '*';
    if (rule.prefix) rule.identity.pop_back();
    if (rule.identity.find('*') != std::string::npos)
      throw InputError(at + ": identity", "'*' may only end a prefix, as in robot-*");
    std::string word;
    while (words >> word) {
      bool known = false;
      for (CallClass call_class : kClasses) {
        if (word == call_class_name(call_class)) {
          rule.classes |= bit(call_class);
          known = true;
        }
      }
      if (!known) {
        throw InputError(at + ": class",
                         "'" + word + "' is not one of planning, statistics, admin");
      }
    }
    if (rule.classes == 0) {
      throw InputError(at + ": class",
                       "missing: name what '" + rule.identity +
                           "' may call (planning, statistics, admin); delete the line to deny "
                           "it everything");
    }
    list.rules_.push_back(rule);
  }
  return list;
}

grpc::Status AccessList::check(const std::string& identity, CallClass call_class,
                               const char* method) const {
  if (identity.empty()) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                        "this service admits only clients with a certificate its CA signed; "
                        "give the client one (--tls-cert and --tls-key)");
  }
  for (const Rule& rule : rules_) {
    const bool matches = rule.prefix ? identity.compare(0, rule.identity.size(), rule.identity) == 0
                                     : identity == rule.identity;
    if (!matches) continue;
    if (rule.classes & bit(call_class)) return grpc::Status::OK;
    return grpc::Status(grpc::StatusCode::PERMISSION_DENIED,
                        "client '" + identity + "' may not make " + call_class_name(call_class) +
                            " calls (" + method + "); to allow them, add " +
                            call_class_name(call_class) + " to the line for '" + rule.identity +
                            (rule.prefix ? "*" : "") + "' in " + source_);
  }
  return grpc::Status(grpc::StatusCode::PERMISSION_DENIED,
                      "client '" + identity + "' is not on the access list " + source_ +
                          "; add a line '" + identity + " " + call_class_name(call_class) + "'");
}

std::string client_identity(const grpc::ServerContext& context) {
  const auto auth = context.auth_context();
  if (!auth || !auth->IsPeerAuthenticated()) return "";
  const auto names = auth->FindPropertyValues("x509_common_name");
  return names.empty() ? "" : std::string(names.front().data(), names.front().size());
}

}  // namespace seek::rpc
