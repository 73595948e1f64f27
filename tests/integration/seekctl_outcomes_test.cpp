// seekctl outcomes: every journalled outcome with its advice, and the README's operator page
// holds exactly that table (so a new stop reason cannot go undocumented).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/process.h"

namespace seek {
namespace {

using ::testing::HasSubstr;

TEST(SeekctlOutcomes, TheReadmesOperatorPageHoldsTheTableSeekctlPrints) {
  const auto printed = testing::run_process({testing::binary("seekctl"), "outcomes"});
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  EXPECT_THAT(printed.out, HasSubstr("| sensor fault | ended |"));
  EXPECT_THAT(printed.out, HasSubstr("| plan exhausted | failure |"));
  const std::string readme = testing::read_file(std::string(SEEK_SOURCE_DIR) + "/README.md");
  const std::string open = "<!-- seekctl outcomes -->\n", close = "<!-- end seekctl outcomes -->";
  const std::size_t begin = readme.find(open), end = readme.find(close);
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(readme.substr(begin + open.size(), end - begin - open.size()), printed.out)
      << "README.md's table is stale: replace it with the output of `seekctl outcomes`";
}

}  // namespace
}  // namespace seek
