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
