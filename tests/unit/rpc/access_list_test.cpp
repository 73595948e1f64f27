#include "services/rpc/access_list.h"

#include <gtest/gtest.h>

#include "services/base/error.h"

namespace seek::rpc {
namespace {

std::string parse_error(const std::string& text) {
  try {
    AccessList::parse(text, "access.list");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(AccessList, TheFirstMatchingLineDecides) {
  const AccessList list = AccessList::parse(
      "robot-9 statistics\nrobot-* planning statistics\n# a comment\n\n", "access.list");
  EXPECT_TRUE(list.check("robot-1", CallClass::kPlanning, "PlanSearch").ok());
  EXPECT_EQ(list.check("robot-9", CallClass::kPlanning, "PlanSearch").error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(list.check("robot-1", CallClass::kAdmin, "PublishSkill").error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(list.check("robo", CallClass::kStatistics, "GetStats").error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
}

TEST(AccessList, AClientWithoutACertificateIsUnauthenticated) {
  const AccessList list = AccessList::parse("* planning statistics admin\n", "access.list");
  EXPECT_TRUE(list.check("anyone", CallClass::kAdmin, "PublishSkill").ok());
  EXPECT_EQ(list.check("", CallClass::kPlanning, "PlanSearch").error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
}

TEST(AccessList, BadLinesNameTheLineAndTheField) {
  EXPECT_EQ(parse_error("a planning\nb plan\n"),
            "access.list:2: class: 'plan' is not one of planning, statistics, admin");
  EXPECT_EQ(parse_error("viewer # no classes\n").rfind("access.list:1: class: missing", 0), 0u);
  EXPECT_EQ(parse_error("ro*bot planning\n"),
            "access.list:1: identity: '*' may only end a prefix, as in robot-*");
  EXPECT_EQ(parse_error("**  planning\n"),
            "access.list:1: identity: '*' may only end a prefix, as in robot-*");
}

TEST(AccessList, AnUnreadableFileIsNamed) {
  try {
    AccessList::load("/nonexistent/access.list");
    FAIL() << "loaded a file that does not exist";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "/nonexistent/access.list");
  }
}

}  // namespace
}  // namespace seek::rpc
