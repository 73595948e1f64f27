#pragma once
// A secure fleet's PKI for one test, made with deploy/pki/seek-pki as an operator would.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/support/process.h"

namespace seek::testing {

// Runs `seek-pki COMMAND PKI_DIR ARGS...`; a failure fails the test with seek-pki's words.
inline void seek_pki(const std::string& command, const std::string& pki,
                     std::vector<std::string> args = {}) {
  args.insert(args.begin(), {std::string(SEEK_SOURCE_DIR) + "/deploy/pki/seek-pki", command, pki});
  const ProcessResult result = run_process(args);
  ASSERT_EQ(result.exit_code, 0) << "seek-pki " << command << ": " << result.err << result.out;
}

}  // namespace seek::testing
