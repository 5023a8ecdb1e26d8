// The benchmark's writers on hand-made rows, failures included.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/chart.hpp"
#include "eval/report.hpp"

namespace shadescan::eval {
namespace {

std::vector<EvalRow> rows() {
  std::vector<EvalRow> r(4);
  r[0] = {"vase", "value", {0.150, 0.80, 900}, 2.0, 900, ""};
  r[1] = {"vase", "color-sfs", {0.030, 0.99, 900}, 10.0, 900, ""};
  r[2] = {"sphere-plate", "value", {0.310, -0.37, 1200}, 4.0, 1200, ""};
  r[3] = {"sphere-plate", "color-sfs", {NAN, NAN, 0}, 0, 0, "no object found: \"x\", y"};
  return r;
}

TEST(Report, MarkdownHasACellPerSceneAndModeAndTheMeans) {
  const std::string md = markdown_table(rows());
  EXPECT_NE(md.find("| scene | value | color-sfs |"), std::string::npos) << md;
  EXPECT_NE(md.find("| vase | 0.150 (0.800) | 0.030 (0.990) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| sphere-plate | 0.310 (-0.370) | failed |"), std::string::npos) << md;
  // A mean over a failed run is not a number that looks like a result.
  EXPECT_NE(md.find("| **mean, analytic scenes** | 0.230 | n/a |"), std::string::npos) << md;
  EXPECT_NE(md.find("| ms per frame (mean) | 3.0 | 10.0 |"), std::string::npos) << md;
}

TEST(Report, CsvQuotesWhatNeedsQuoting) {
  const std::string csv = csv_table(rows());
  EXPECT_EQ(
      csv.rfind("scene,mode,nrmse,correlation,vertices,ms,error,capture,iou,lamp_error_deg\n", 0),
      0u);
  EXPECT_NE(csv.find("vase,color-sfs,0.030000,0.990000,900,10.000,,clean,n/a,n/a\n"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("sphere-plate,color-sfs,n/a,n/a,0,0.000,\"no object found: \"\"x\"\", "
                     "y\",clean,n/a,n/a\n"),
            std::string::npos)
      << csv;
}

TEST(Report, MeanNrmseIsOverTheNamedScenes) {
  EXPECT_DOUBLE_EQ(mean_nrmse(rows(), "value", {"vase", "sphere-plate"}), 0.23);
  EXPECT_TRUE(std::isnan(mean_nrmse(rows(), "color-sfs", {"vase", "sphere-plate"})));
  EXPECT_TRUE(std::isnan(mean_nrmse(rows(), "value", {"teapot"})));
}

TEST(Chart, HasABarPerRunAndAGroupPerScene) {
  const cv::Mat one = bar_chart({rows()[0]});
  const cv::Mat all = bar_chart(rows());
  ASSERT_FALSE(one.empty());
  EXPECT_EQ(all.type(), CV_8UC3);
  EXPECT_GT(all.cols, one.cols);  // two scene groups are wider than one
  EXPECT_EQ(all.rows, one.rows);
}

}  // namespace
}  // namespace shadescan::eval
