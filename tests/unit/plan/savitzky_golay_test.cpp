#include "services/planner/plan/savitzky_golay.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "services/base/error.h"
#include "tests/support/matrix_fixture.h"

namespace seek::plan {
namespace {

// Against scipy.signal.savgol_filter (tests/fixtures/generate/make_savgol_golden.py).
class SavitzkyGolayAgainstScipy : public ::testing::TestWithParam<const char*> {};

TEST_P(SavitzkyGolayAgainstScipy, EveryModeWindowAndOrder) {
  auto f = testing::read_matrix_fixture(std::string("savgol/") + GetParam());
  const Eigen::MatrixXd samples = f.at("samples");
  const std::map<std::string, SmoothingEdge> modes = {{"interp", SmoothingEdge::kInterp},
                                                      {"mirror", SmoothingEdge::kMirror},
                                                      {"nearest", SmoothingEdge::kNearest},
                                                      {"constant", SmoothingEdge::kConstant}};
  int cases = 0;
  for (const auto& [name, expected] : f) {
    if (name == "samples") continue;
    const size_t first = name.find('_'), second = name.rfind('_');
    const SmoothingEdge edge = modes.at(name.substr(0, first));
    const int window = std::stoi(name.substr(first + 1, second - first - 1));
    const int order = std::stoi(name.substr(second + 1));
    const Eigen::MatrixXd actual = savitzky_golay(samples, window, order, edge);
    EXPECT_LT((actual - expected).cwiseAbs().maxCoeff(), 1e-12) << name;
    ++cases;
  }
  EXPECT_EQ(cases, 24);
}

INSTANTIATE_TEST_SUITE_P(Fixtures, SavitzkyGolayAgainstScipy,
                         ::testing::Values("walk2d.txt", "walk3d.txt"));

TEST(SavitzkyGolay, WeightsSumToOneAndPreservePolynomials) {
  const Eigen::VectorXd w = savitzky_golay_weights(7, 3);
  EXPECT_NEAR(w.sum(), 1.0, 1e-14);
  // A cubic is reproduced exactly, also at the ends in interp mode.
  Eigen::MatrixXd cubic(20, 1);
  for (int i = 0; i < 20; ++i) cubic(i, 0) = 0.5 * i * i * i - 2.0 * i + 1;
  EXPECT_LT((savitzky_golay(cubic, 7, 3, SmoothingEdge::kInterp) - cubic).cwiseAbs().maxCoeff(),
            1e-9);
}

TEST(SavitzkyGolay, WindowOneIsTheIdentity) {
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(9, 2);
  EXPECT_EQ(savitzky_golay(x, 1, 0, SmoothingEdge::kInterp), x);
}

TEST(SavitzkyGolay, ValidatesWindowAndOrder) {
  using ::testing::HasSubstr;
  auto error = [](int window, int order, Eigen::Index n) {
    try {
      validate_savitzky_golay(window, order, n, "--window");
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), "--window");
      return e.detail();
    }
    return std::string("no error");
  };
  EXPECT_THAT(error(4, 2, 10), HasSubstr("must be a positive odd number"));
  EXPECT_THAT(error(0, 0, 10), HasSubstr("must be a positive odd number"));
  EXPECT_THAT(error(5, 5, 10), HasSubstr("polynomial order 5 must be in 0..4"));
  EXPECT_THAT(error(5, -1, 10), HasSubstr("polynomial order -1"));
  EXPECT_THAT(error(11, 2, 10), HasSubstr("window 11 is longer than the 10 points"));
  EXPECT_EQ(error(9, 8, 9), "no error");
}

}  // namespace
}  // namespace seek::plan
