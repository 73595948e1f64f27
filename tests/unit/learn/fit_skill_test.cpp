#include "services/planner/learn/fit_skill.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "services/base/error.h"
#include "services/base/random.h"
#include "services/demonstration/demonstration_csv.h"
#include "tests/support/example_skill.h"

namespace seek::learn {
namespace {

using ::testing::HasSubstr;

std::vector<Demonstration> example_demonstrations() {
  std::vector<Demonstration> demos;
  const std::filesystem::path folder =
      std::filesystem::path(SEEK_SOURCE_DIR) / "clients/data/demos/peg2d";
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto& path : files) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    demos.push_back(parse_demonstration_csv(text.str(), path.filename().string()));
  }
  return demos;
}

FitOptions planar_options() {
  FitOptions options;
  options.motion = {Channel::kX, Channel::kY};
  options.wrench = {Channel::kFx, Channel::kFy};
  return options;
}

// The shared fixture the benchmarks and several tests read is what a fit of the bundled
// demonstrations gives today, to the last bits that JSON's 17 digits keep.
TEST(FitSkill, TheExampleSkillFixtureIsTheFitOfTheBundledDemonstrations) {
  const Skill fitted = fit_skill(example_demonstrations(), planar_options());
  const Skill& fixture = testing::example_skill();
  ASSERT_EQ(fitted.motion, fixture.motion);
  ASSERT_EQ(fitted.wrench, fixture.wrench);
  const auto same = [](const GaussianMixture& a, const GaussianMixture& b, const char* what) {
    ASSERT_EQ(a.components.size(), b.components.size()) << what;
    for (std::size_t k = 0; k < a.components.size(); ++k) {
      EXPECT_NEAR(a.components[k].weight, b.components[k].weight, 1e-12) << what;
      EXPECT_TRUE(a.components[k].mean.isApprox(b.components[k].mean, 1e-12)) << what;
      EXPECT_TRUE(a.components[k].covariance.isApprox(b.components[k].covariance, 1e-12)) << what;
    }
  };
  same(fitted.exploration.mixture, fixture.exploration.mixture, "exploration");
  same(fitted.dynamics.joint, fixture.dynamics.joint, "dynamics");
  EXPECT_NEAR(fitted.timing.moving_speed_median, fixture.timing.moving_speed_median, 1e-15);
}

// A demonstration moving at constant velocity v with action wrench a = gain * v + noise.
Demonstration linear_dynamics_demo(Random& random, double gain) {
  Demonstration demo;
  demo.name = "linear";
  demo.channels = {Channel::kX, Channel::kY, Channel::kFx, Channel::kFy};
  const int n = 3000;
  demo.t = Eigen::VectorXd::LinSpaced(n, 0, 0.01 * (n - 1));
  demo.values.resize(n, 4);
  Eigen::Vector2d p(0.3, 0.1), v(0, 0);
  for (int i = 0; i < n; ++i) {
    if (i % 50 == 0) v = Eigen::Vector2d(random.normal(), random.normal()) * 0.01;
    demo.values.row(i) << p.x(), p.y(), -(gain * v.x() + 0.01 * random.normal()),
        -(gain * v.y() + 0.01 * random.normal());
    p += v * 0.01;
  }
  return demo;
}

// A teacher's press: 12 N searching the surface, 25 N held once the tool dipped into the
// hole's edge, nothing once it fell in. The fit measures both presses.
TEST(FitSkill, MeasuresThePressOnTheSurfaceAndTheHarderPressOnceDipped) {
  Demonstration demo;
  demo.name = "press";
  demo.channels = {Channel::kX, Channel::kY, Channel::kZ, Channel::kFx, Channel::kFy, Channel::kFz};
  const int n = 400;
  demo.t = Eigen::VectorXd::LinSpaced(n, 0, 0.01 * (n - 1));
  demo.values.resize(n, 6);
  Random random(4);
  Eigen::Vector2d p(0, 0);
  for (int i = 0; i < n; ++i) {
    p += Eigen::Vector2d(random.normal(), random.normal()) * 0.0001;
    const double fx = random.normal(), fy = random.normal();
    if (i < 300) {
      demo.values.row(i) << p.x(), p.y(), 0.00001 * (i % 3), fx, fy, 12.0 + 0.1 * (i % 5);
    } else if (i < 350) {
      demo.values.row(i) << p.x(), p.y(), -0.0005, fx, fy, 25.0;  // felt: held and pressed
    } else {
      demo.values.row(i) << p.x(), p.y(), -0.002 - 0.0002 * (i - 350), fx, fy, 0;  // falling in
    }
  }
  const Skill skill = fit_skill({demo}, planar_options());
  EXPECT_NEAR(skill.press.search, 12.2, 0.11);
  EXPECT_DOUBLE_EQ(skill.press.seat, 25.0);
  EXPECT_EQ(skill.press.seat_samples, 50u);
  // The bundled demonstrations press about 12 N; the example ones never dip.
  const Skill bundled = fit_skill(example_demonstrations(), planar_options());
  EXPECT_NEAR(bundled.press.search, 12, 1.5);
}

TEST(FitSkill, FitsTheBundledExampleDemonstrations) {
  const std::vector<Demonstration> demos = example_demonstrations();
  ASSERT_EQ(demos.size(), 3u);
  const Skill skill = fit_skill(demos, planar_options());
  ASSERT_EQ(skill.exploration.mixture.components.size(), 1u);
  const GaussianComponent& c = skill.exploration.mixture.components[0];
  EXPECT_TRUE(c.mean.allFinite());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(c.covariance).eigenvalues()[0], 0);
  // A search area of centimetres around the starts.
  EXPECT_LT(c.mean.norm(), 0.03);
  EXPECT_GT(std::sqrt(c.covariance(0, 0)), 0.003);
  EXPECT_LT(std::sqrt(c.covariance(0, 0)), 0.03);
  // Friction: the action wrench points along the motion.
  const GaussianMixtureRegression dynamics(skill.dynamics.joint, 2);
  const Eigen::VectorXd a = dynamics.mean(Eigen::Vector2d(0.012, 0));
  EXPECT_GT(a[0], 0.5);
  EXPECT_LT(std::fabs(a[1]), 0.5);
  EXPECT_NEAR(skill.timing.sample_period, 0.01, 1e-9);
  EXPECT_GT(skill.timing.moving_speed_median, 0.005);
  EXPECT_LT(skill.timing.moving_speed_median, 0.03);
  ASSERT_EQ(skill.demonstrations.size(), 3u);
  EXPECT_FALSE(skill.demonstrations[0].resampled);
  EXPECT_TRUE(skill.demonstrations[2].resampled);  // teacher_c has irregular timestamps
}

TEST(FitSkill, BicPicksOneComponentOnDemonstrationData) {
  FitOptions options = planar_options();
  options.settings.components = ComponentCount::parse("auto", "--components");
  const Skill skill = fit_skill(example_demonstrations(), options);
  EXPECT_TRUE(skill.exploration.selected_by_bic);
  EXPECT_EQ(skill.exploration.mixture.components.size(), 1u);
  EXPECT_EQ(skill.exploration.bic.size(), 5u);
  // The time series is worth far fewer independent samples than it has rows.
  EXPECT_LT(skill.exploration.effective_samples, 500);
}

TEST(FitSkill, LearnsALinearDynamicsModel) {
  Random random(3);
  const Skill skill = fit_skill({linear_dynamics_demo(random, 300.0)}, planar_options());
  const GaussianConditional conditional(skill.dynamics.joint.components[0], 2);
  EXPECT_NEAR(conditional.gain()(0, 0), 300.0, 3.0);
  EXPECT_NEAR(conditional.gain()(1, 1), 300.0, 3.0);
  EXPECT_NEAR(conditional.gain()(0, 1), 0.0, 3.0);
}

TEST(FitSkill, ACoordinateNeverMovedStaysDegenerate) {
  Random random(4);
  Demonstration demo = linear_dynamics_demo(random, 100.0);
  demo.values.col(1).setConstant(0.1);  // y never moved
  const Skill skill = fit_skill({demo}, planar_options());
  EXPECT_EQ(skill.exploration.degenerate, (std::vector<Channel>{Channel::kY}));
  const GaussianComponent& c = skill.exploration.mixture.components[0];
  EXPECT_EQ(c.mean[1], 0.0);
  EXPECT_TRUE(c.covariance.row(1).isZero(0.0));
  // The dynamics treat its velocity as degenerate too: no gain from a y velocity.
  const GaussianConditional conditional(skill.dynamics.joint.components[0], 2);
  EXPECT_EQ(conditional.gain()(0, 1), 0.0);
  EXPECT_EQ(conditional.gain()(1, 1), 0.0);
}

TEST(FitSkill, WithoutWrenchThereIsNoDynamicsModel) {
  FitOptions options = planar_options();
  options.wrench.clear();
  const Skill skill = fit_skill(example_demonstrations(), options);
  EXPECT_TRUE(skill.dynamics.empty());
}

TEST(FitSkill, IsDeterministic) {
  FitOptions options = planar_options();
  options.settings.components.count = 2;
  const Skill a = fit_skill(example_demonstrations(), options);
  const Skill b = fit_skill(example_demonstrations(), options);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(a.exploration.mixture.components[k].mean, b.exploration.mixture.components[k].mean);
    EXPECT_EQ(a.exploration.mixture.components[k].covariance,
              b.exploration.mixture.components[k].covariance);
  }
}

TEST(FitSkill, RejectsAMissingCoordinateNamingTheFile) {
  FitOptions options = planar_options();
  options.motion.push_back(Channel::kRz);
  try {
    fit_skill(example_demonstrations(), options);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "teacher_a_north.csv:1");
    EXPECT_THAT(e.detail(), HasSubstr("no channel 'rz' (requested as a motion coordinate)"));
  }
}

TEST(FitSkill, RejectsBadOptions) {
  const std::vector<Demonstration> demos = example_demonstrations();
  FitOptions no_motion = planar_options();
  no_motion.motion.clear();
  EXPECT_THROW(fit_skill(demos, no_motion), InputError);
  FitOptions bad_scale = planar_options();
  bad_scale.rotation_length_scale = 0;
  EXPECT_THROW(fit_skill(demos, bad_scale), InputError);
  FitOptions bad_period = planar_options();
  bad_period.settings.resample_period = -0.01;
  EXPECT_THROW(fit_skill(demos, bad_period), InputError);
  EXPECT_THROW(fit_skill({}, planar_options()), InputError);
}

}  // namespace
}  // namespace seek::learn
