#include "services/planner/convert/skill_convert.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "services/base/error.h"
#include "services/base/random.h"
#include "services/planner/convert/json.h"
#include "services/planner/learn/fit_skill.h"

namespace seek::convert {
namespace {

using ::testing::HasSubstr;

Demonstration random_walk_demo(std::uint64_t seed, int samples = 400) {
  Random random(seed);
  Demonstration demo;
  demo.name = "walk" + std::to_string(seed);
  demo.channels = {Channel::kX, Channel::kY, Channel::kFx, Channel::kFy};
  demo.t = Eigen::VectorXd::LinSpaced(samples, 0, 0.01 * (samples - 1));
  demo.values.resize(samples, 4);
  Eigen::Vector2d p(0, 0);
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector2d step(random.normal() * 1e-4, random.normal() * 1e-4);
    p += step;
    demo.values.row(i) << p.x(), p.y(), -3000 * step.x() + random.normal() * 0.1, -3000 * step.y();
  }
  return demo;
}

v1::Skill fitted_skill_message() {
  learn::FitOptions options;
  options.motion = {Channel::kX, Channel::kY};
  options.wrench = {Channel::kFx, Channel::kFy};
  return to_proto(learn::fit_skill({random_walk_demo(1), random_walk_demo(2)}, options));
}

InputError skill_error(const v1::Skill& message) {
  try {
    from_proto(message, "skill");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError";
  return InputError("", "");
}

TEST(SkillConvert, RoundTripsToTheSameBytesAndId) {
  const v1::Skill message = fitted_skill_message();
  EXPECT_EQ(message.id().size(), 16u);
  const learn::Skill skill = from_proto(message, "skill");
  EXPECT_EQ(skill.id, message.id());
  const v1::Skill again = to_proto(skill);
  EXPECT_EQ(again.SerializeAsString(), message.SerializeAsString());

  v1::Skill from_text;
  from_json(to_json(message), "skill.json", &from_text);
  EXPECT_EQ(from_text.SerializeAsString(), message.SerializeAsString());
}

TEST(SkillConvert, TheSameDemonstrationsGiveTheSameId) {
  EXPECT_EQ(fitted_skill_message().id(), fitted_skill_message().id());
}

TEST(SkillConvert, AnEditedSkillIsRejectedUnlessItsIdIsCleared) {
  v1::Skill message = fitted_skill_message();
  message.set_rotation_length_scale(0.02);
  const InputError e = skill_error(message);
  EXPECT_EQ(e.where(), "skill.id");
  EXPECT_THAT(e.detail(), HasSubstr("does not match the content hash"));
  EXPECT_THAT(e.detail(), HasSubstr("Clear the id"));
  message.clear_id();
  const learn::Skill skill = from_proto(message, "skill");
  EXPECT_EQ(skill.id, skill_content_id(message));
}

TEST(SkillConvert, ValidationNamesTheField) {
  struct Case {
    std::function<void(v1::Skill&)> edit;
    std::string where;
    std::string detail;
  };
  const std::vector<Case> cases = {
      {[](v1::Skill& s) { s.set_motion(1, "q"); }, "skill.motion[1]",
       "'q' is not a pose coordinate"},
      {[](v1::Skill& s) { s.set_motion_units(0, "mm"); }, "skill.motion_units[0]",
       "'mm' is not the unit of x"},
      {[](v1::Skill& s) { s.clear_motion_units(); }, "skill.motion_units",
       "expected 2, one per coordinate"},
      {[](v1::Skill& s) { s.set_rotation_length_scale(-1); }, "skill.rotation_length_scale",
       "must be positive"},
      {[](v1::Skill& s) { s.clear_exploration(); }, "skill.exploration", "is missing"},
      {[](v1::Skill& s) {
         s.mutable_exploration()->mutable_mixture()->mutable_components(0)->add_mean(1);
       },
       "skill.exploration.mixture.components[0].mean", "has 3 values; expected 2"},
      {[](v1::Skill& s) {
         s.mutable_exploration()->mutable_mixture()->mutable_components(0)->set_covariance(1, 5);
       },
       "skill.exploration.mixture.components[0].covariance", "is not symmetric"},
      {[](v1::Skill& s) {
         auto* c = s.mutable_exploration()->mutable_mixture()->mutable_components(0);
         c->set_covariance(1, 1);
         c->set_covariance(2, 1);
       },
       "skill.exploration.mixture.components[0].covariance", "is not positive semi-definite"},
      {[](v1::Skill& s) {
         s.mutable_exploration()->mutable_mixture()->mutable_components(0)->set_weight(0.5);
       },
       "skill.exploration.mixture.components", "weights sum to 0.5"},
      {[](v1::Skill& s) {
         s.mutable_exploration()->mutable_mixture()->mutable_components(0)->set_mean(0,
                                                                                     std::nan(""));
       },
       "skill.exploration.mixture.components[0].mean[0]", "must be a finite number"},
      {[](v1::Skill& s) { s.mutable_exploration()->add_degenerate("z"); },
       "skill.exploration.degenerate[0]", "is not a motion coordinate"},
      {[](v1::Skill& s) { s.mutable_exploration()->add_degenerate("x"); },
       "skill.exploration.degenerate[0]", "must have mean 0 and zero covariance"},
      {[](v1::Skill& s) {
         s.mutable_dynamics()->mutable_joint()->mutable_components(0)->clear_covariance();
       },
       "skill.dynamics.joint.components[0].covariance", "has 0 values; expected 4 x 4"},
      {[](v1::Skill& s) { s.mutable_timing()->set_sample_period(0); }, "skill.timing.sample_period",
       "must be positive"},
  };
  for (const Case& c : cases) {
    v1::Skill message = fitted_skill_message();
    message.clear_id();
    c.edit(message);
    const InputError e = skill_error(message);
    EXPECT_EQ(e.where(), c.where) << e.what();
    EXPECT_THAT(e.detail(), HasSubstr(c.detail)) << e.what();
  }
}

TEST(DemonstrationConvert, RoundTripsAndNamesBadSamplesByPath) {
  const Demonstration demo = random_walk_demo(3, 50);
  v1::Demonstration message = to_proto(demo);
  const Demonstration back = from_proto(message, "demonstrations[1]");
  EXPECT_EQ(back.t, demo.t);
  EXPECT_EQ(back.values, demo.values);

  message.mutable_samples(40)->set_t(message.samples(39).t());
  try {
    from_proto(message, "demonstrations[1]");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "demonstrations[1].samples[40].t");
    EXPECT_THAT(e.detail(), HasSubstr("duplicate timestamp"));
  }
  message = to_proto(demo);
  message.mutable_samples(7)->add_values(1);
  try {
    from_proto(message, "demonstrations[0]");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "demonstrations[0].samples[7].values");
    EXPECT_EQ(e.detail(), "has 5 values; expected 4, one per channel");
  }
  message = to_proto(demo);
  message.set_channels(2, "force");
  EXPECT_THROW(from_proto(message, "demonstrations[0]"), InputError);
}

TEST(Json, RejectsMalformedTextNamingTheFile) {
  v1::Skill message;
  try {
    from_json("{\"motion\": [1, 2", "skill.json", &message);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "skill.json");
    EXPECT_THAT(e.detail(), HasSubstr("is not a valid Skill in JSON"));
  }
  EXPECT_THROW(from_json("{\"no_such_field\": 1}", "skill.json", &message), InputError);
}

}  // namespace
}  // namespace seek::convert
