#include "tests/support/tls_certificates.h"

#include "tests/support/process.h"

namespace seek::testing {

std::string make_tls_certificates(const std::string& dir) {
  const std::string script = "set -e; mkdir -p '" + dir + "'; cd '" + dir +
                             "';"
                             "openssl req -x509 -newkey rsa:2048 -nodes -keyout ca.key -out ca.pem "
                             "-days 1 -subj /CN=seek-test-ca 2>/dev/null;"
                             "for who in server client; do "
                             "  openssl req -newkey rsa:2048 -nodes -keyout $who.key -out $who.csr "
                             "-subj /CN=$who 2>/dev/null;"
                             "  printf 'subjectAltName=IP:127.0.0.1,DNS:localhost' > $who.ext;"
                             "  openssl x509 -req -in $who.csr -CA ca.pem -CAkey ca.key "
                             "-CAcreateserial -out $who.pem -days 1 "
                             "    -extfile $who.ext 2>/dev/null;"
                             "done";
  const ProcessResult result = run_process({"/bin/sh", "-c", script});
  return result.exit_code == 0
             ? ""
             : "openssl failed (" + std::to_string(result.exit_code) + "): " + result.err;
}

}  // namespace seek::testing
