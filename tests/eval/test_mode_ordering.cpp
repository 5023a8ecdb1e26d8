// The benchmark on a reduced scene set: the ORDER of the modes (issue 5's targets), not timings.
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.hpp"
#include "eval/report.hpp"
#include "eval/runner.hpp"

namespace shadescan::eval {
namespace {

class ModeOrdering : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    EvalOptions options;
    options.scenes = {"sphere-plate", "lettered-dome", "vase", "patches"};
    options.modes = {"value", "paper", "color-sfs"};
    rows_ = new std::vector<EvalRow>(run_eval(options));
  }
  static void TearDownTestSuite() { delete rows_; }
  static double nrmse(const std::string& scene, const std::string& mode) {
    for (const auto& r : *rows_) {
      if (r.scene == scene && r.mode == mode) return r.agreement.nrmse;
    }
    ADD_FAILURE() << "no row for " << scene << " / " << mode;
    return NAN;
  }
  static std::vector<EvalRow>* rows_;
};
std::vector<EvalRow>* ModeOrdering::rows_ = nullptr;

TEST_F(ModeOrdering, EveryRunSucceeds) {
  ASSERT_EQ(rows_->size(), 12u);
  for (const auto& r : *rows_) {
    EXPECT_TRUE(r.error.empty()) << r.scene << " / " << r.mode << ": " << r.error;
    EXPECT_GT(r.vertices, 500u) << r.scene << " / " << r.mode;
  }
}

TEST_F(ModeOrdering, PaperIsThreeTimesCloserThanValueOnTheSphereOnAPlate) {
  // The paper's Fig. 2 argument, measured.
  EXPECT_LT(nrmse("sphere-plate", "paper") * 3, nrmse("sphere-plate", "value"));
}

TEST_F(ModeOrdering, ColorSfsMeetsTheTargetOnTheAnalyticScenes) {
  EXPECT_LE(mean_nrmse(*rows_, "color-sfs", analytic_scenes()), 0.05);
}

TEST_F(ModeOrdering, ColorSfsIsNeverWorseThanValue) {
  for (const auto& scene : scenes_of(*rows_)) {
    EXPECT_LT(nrmse(scene, "color-sfs"), nrmse(scene, "value")) << scene;
  }
}

TEST_F(ModeOrdering, ColorSfsBeatsThePaperWhereAlbedoVaries) {
  // Patches of paint are light levels to the paper's V; colour-sfs divides them out.
  EXPECT_LT(nrmse("patches", "color-sfs") * 2, nrmse("patches", "paper"));
}

// Issue 9, part 4: the Fig. 2 fix survives a real sensor (noise sigma 2.5, then JPEG q85), and
// the readings that make it survive leave the clean picture's result within 0.005.
TEST(PaperThroughNoise, StillThreeTimesCloserThanValueOnTheSphereOnAPlate) {
  EvalOptions options;
  options.scenes = {"sphere-plate"};
  options.modes = {"value", "paper"};
  options.noise_sigma = 2.5;
  options.jpeg_quality = 85;
  const auto rows = run_eval(options);
  ASSERT_EQ(rows.size(), 2u);
  const double value = rows[0].agreement.nrmse, paper = rows[1].agreement.nrmse;
  EXPECT_LT(3 * paper, value) << "paper " << paper << ", value " << value;
  // The paper to the letter loses the fix there.
  options.modes = {"paper"};
  options.params.level_patch = 0;
  options.params.plateau_fringe = 0;
  EXPECT_GT(run_eval(options)[0].agreement.nrmse, value / 2);
}

TEST(PaperThroughNoise, TheCleanSphereOnAPlateMovesByAtMost0005) {
  EvalOptions options;
  options.scenes = {"sphere-plate"};
  options.modes = {"paper"};
  const double robust = run_eval(options)[0].agreement.nrmse;
  options.params.level_patch = 0;
  options.params.plateau_fringe = 0;
  const double letter = run_eval(options)[0].agreement.nrmse;
  EXPECT_NEAR(robust, letter, 0.005);
  EXPECT_LT(robust, 0.03);
}

TEST(Eval, UnknownNamesAreUsageErrors) {
  EvalOptions options;
  options.scenes = {"teapot"};
  EXPECT_THROW(run_eval(options), Error);
  options.scenes = {"vase"};
  options.modes = {"magic"};
  EXPECT_THROW(run_eval(options), Error);
}

}  // namespace
}  // namespace shadescan::eval
