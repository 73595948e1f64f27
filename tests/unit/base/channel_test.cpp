#include "services/base/channel.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "services/base/error.h"

namespace seek {
namespace {

using ::testing::HasSubstr;

TEST(Channel, NamesAndUnitsRoundTrip) {
  for (Channel c : kAllChannels) EXPECT_EQ(parse_channel(channel_name(c)), c);
  EXPECT_EQ(channel_unit(Channel::kX), "m");
  EXPECT_EQ(channel_unit(Channel::kRz), "rad");
  EXPECT_EQ(channel_unit(Channel::kFy), "N");
  EXPECT_EQ(channel_unit(Channel::kTz), "Nm");
  EXPECT_FALSE(parse_channel("q"));
}

TEST(Channel, ParsesLists) {
  EXPECT_EQ(parse_channel_list("x,y,rz", true, "--motion"),
            (std::vector<Channel>{Channel::kX, Channel::kY, Channel::kRz}));
  EXPECT_TRUE(parse_channel_list("", false, "--wrench").empty());
}

TEST(Channel, RejectsBadListsNamingTheOption) {
  try {
    parse_channel_list("x,fx", true, "--motion");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "--motion[1]");
    EXPECT_THAT(e.detail(), HasSubstr("'fx' is not a pose coordinate"));
  }
  EXPECT_THROW(parse_channel_list("x,x", true, "--motion"), InputError);
  EXPECT_THROW(parse_channel_list("x,,y", true, "--motion"), InputError);
}

}  // namespace
}  // namespace seek
