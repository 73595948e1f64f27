// seek-agent's option table: every row names a field of seek.v1.AgentConfig of its kind, every
// configuration key has a row, flags set their keys, and unset numbers take the table's default.

#include "robot_agent/agent/options.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "robot_agent/agent/config.h"
#include "services/base/error.h"

namespace seek::agent {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using ::testing::HasSubstr;

const FieldDescriptor* field_named(const std::string& key) {
  const Descriptor* message = v1::AgentConfig::descriptor();
  for (std::size_t start = 0;;) {
    const std::size_t dot = key.find('.', start);
    const FieldDescriptor* field = message->FindFieldByName(key.substr(start, dot - start));
    if (!field || dot == std::string::npos) return field;
    message = field->message_type();
    if (!message) return nullptr;
    start = dot + 1;
  }
}

// The configuration's keys: its scalars, and those of its sub-messages but the plan's (whose
// options are the planner's own table).
void collect_keys(const Descriptor* message, const std::string& prefix,
                  std::set<std::string>* out) {
  for (int i = 0; i < message->field_count(); ++i) {
    const FieldDescriptor* field = message->field(i);
    const std::string key = prefix + field->name();
    if (field->message_type() == nullptr) {
      out->insert(key);
    } else if (field->message_type() != v1::PlanOptions::descriptor()) {
      collect_keys(field->message_type(), key + ".", out);
    }
  }
}

TEST(AgentOptions, EveryRowNamesAFieldOfItsKind) {
  std::set<std::string> flags, keys;
  for (const AgentOption& o : agent_options()) {
    SCOPED_TRACE(o.key);
    const FieldDescriptor* field = field_named(o.key);
    ASSERT_NE(field, nullptr) << "not a field of seek.v1.AgentConfig";
    EXPECT_TRUE(keys.insert(o.key).second) << "two rows";
    EXPECT_TRUE(o.flag.empty() || flags.insert(o.flag).second) << o.flag << " twice";
    EXPECT_FALSE(o.help.empty());
    const bool text = field->cpp_type() == FieldDescriptor::CPPTYPE_STRING;
    const bool toggle = field->cpp_type() == FieldDescriptor::CPPTYPE_BOOL;
    EXPECT_TRUE(text || (o.text_fallback.empty() && o.choices.empty()));
    EXPECT_TRUE(!(text || toggle) || !o.ranged());
    if (o.ranged() && !std::isnan(o.fallback)) {
      EXPECT_GE(o.fallback, o.low);
      EXPECT_LE(o.fallback, o.high);
    }
    EXPECT_EQ(std::isnan(o.fallback), !o.derived.empty()) << "a derived default says how";
  }
}

TEST(AgentOptions, EveryConfigurationKeyHasARow) {
  std::set<std::string> keys;
  collect_keys(v1::AgentConfig::descriptor(), "", &keys);
  for (const std::string& key : keys) {
    EXPECT_NO_THROW(agent_option(key)) << key << " has no row in robot_agent/agent/options.cpp";
  }
}

v1::AgentConfig parsed(std::vector<std::string> args) {
  CLI::App app;
  OptionFlags flags;
  flags.add_to(app);
  args.insert(args.begin(), "seek-agent");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  v1::AgentConfig config;
  flags.apply(config);
  return config;
}

TEST(AgentOptions, AFlagSetsItsKeyAndNothingElse) {
  const v1::AgentConfig c =
      parsed({"--force-limit", "30", "--no-reflex", "--constant-stiffness", "--max-continuations",
              "0", "--continuation", "bayes", "--seed", "18446744073709551615"});
  EXPECT_EQ(c.trial().force_limit(), 30);
  EXPECT_TRUE(c.reflex().disabled());
  ASSERT_TRUE(c.controller().has_motion_aligned_stiffness());
  EXPECT_FALSE(c.controller().motion_aligned_stiffness());
  ASSERT_TRUE(c.trial().has_max_continuations());  // 0 meant, not "unset"
  EXPECT_EQ(c.trial().max_continuations(), 0u);
  EXPECT_EQ(c.continuation(), "bayes");
  EXPECT_EQ(c.seed(), 18446744073709551615ull);
  EXPECT_EQ(c.trial().success_depth(), 0);  // not given: the file's, until settled
}

TEST(AgentOptions, AFlagOutsideItsRangeIsRefusedByName) {
  EXPECT_THROW(parsed({"--force-limit", "500"}), CLI::ValidationError);
  EXPECT_THROW(parsed({"--max-continuations", "1.5"}), CLI::ValidationError);
  EXPECT_THROW(parsed({"--continuation", "guess"}), CLI::ValidationError);
}

TEST(AgentOptions, UnsetNumbersTakeTheTablesDefaultAndSetOnesAreChecked) {
  v1::AgentConfig c;
  fill_defaults_and_check(c);
  EXPECT_EQ(c.trial().force_limit(), agent_option("trial.force_limit").fallback);
  EXPECT_EQ(c.telemetry().ack_wait(), agent_option("telemetry.ack_wait").fallback);
  EXPECT_EQ(c.journal(), "seek-agent.journal");
  EXPECT_EQ(c.controller().pressing_force(), 0);  // derived later, from the skill
  EXPECT_FALSE(c.has_fri_cpu());                  // unpinned

  c.mutable_trial()->set_touch_speed(0.5);
  try {
    fill_defaults_and_check(c);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "trial.touch_speed");
    EXPECT_THAT(e.detail(), HasSubstr("0.0001 to 0.05 m/s, got 0.5"));
  }
}

TEST(AgentOptions, HelpNamesEveryKeyWithItsDefault) {
  CLI::App app;
  OptionFlags flags;
  flags.add_to(app);
  const std::string help = app.help();
  for (const AgentOption& o : agent_options()) {
    if (o.flag.empty()) continue;
    EXPECT_THAT(help, HasSubstr("config " + o.key + ")"));
  }
  EXPECT_THAT(help, HasSubstr("default 80 N; 1 to 150 N; config trial.force_limit"));
}

}  // namespace
}  // namespace seek::agent
