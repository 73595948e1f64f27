#pragma once
// A throw-away PKI for TLS tests: a CA, and a server and a client certificate it signed, valid
// for 127.0.0.1 and localhost, made with openssl into `dir` (ca.pem, server.pem/.key,
// client.pem/.key; made if missing). Returns openssl's stderr on failure, empty on success.

#include <string>

namespace seek::testing {

std::string make_tls_certificates(const std::string& dir);

}  // namespace seek::testing
