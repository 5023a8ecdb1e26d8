// The whole pipeline on the paper's synthetic scenes, against their true depth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "pipeline/modes.hpp"
#include "pipeline/reconstruct.hpp"
#include "synth/scene.hpp"

namespace shadescan {
namespace {

Reconstruction run(const synth::Scene& scene, const std::string& mode) {
  Params p;
  p.mode = mode;
  return reconstruct(scene.image, p, {});
}

std::vector<double> true_depth_at_vertices(const synth::Scene& s, const Reconstruction& r) {
  std::vector<double> out;
  for (const auto& q : r.pixels) out.push_back(s.depth.at<float>(q));
  return out;
}

struct PlateAndTop {
  double plate = 0;  // mean model depth of the vertices on the plate
  double top = 0;    // mean model depth of the vertices near the sphere's apex
};

PlateAndTop plate_and_top(const synth::Scene& s, const Reconstruction& r) {
  const auto truth = true_depth_at_vertices(s, r);
  const double apex = *std::max_element(truth.begin(), truth.end());
  // The plate is the most common true depth: flat, facing the camera.
  const double plate_height = s.depth.at<float>(s.depth.rows / 2, s.depth.cols / 2 - 150);
  PlateAndTop out;
  int plate_n = 0, top_n = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (std::abs(truth[i] - plate_height) < 0.5) {
      out.plate += r.depth[i];
      ++plate_n;
    } else if (truth[i] > apex - 3) {
      out.top += r.depth[i];
      ++top_n;
    }
  }
  EXPECT_GT(plate_n, 100);
  EXPECT_GT(top_n, 3);
  out.plate /= plate_n;
  out.top /= top_n;
  return out;
}

TEST(EndToEnd, Figure2ValueModePutsThePlateAsHighAsTheSphereTop) {
  const auto scene = synth::sphere_plate();
  const auto r = run(scene, "value");
  const auto m = plate_and_top(scene, r);
  EXPECT_NEAR(m.plate, m.top, 2.0);
}

TEST(EndToEnd, Figure2PaperModeLowersThePlate) {
  const auto scene = synth::sphere_plate();
  const auto r = run(scene, "paper");
  const auto m = plate_and_top(scene, r);
  EXPECT_LT(m.plate, m.top - 15) << "plate " << m.plate << " top " << m.top;
}

TEST(EndToEnd, ColorSfsRaisesTheCapAboveThePlateByItsHeightInPx) {
  // The cap is 0.2 u = 96 px high at 640x480; the eikonal solve's depths are in px. Fused with
  // the inflated silhouette (the default, sfs_prior = inflation), the plate's dome takes a sixth
  // of the depth here (shading and silhouette correlate at 0.72): still above the plate, lower.
  const auto scene = synth::sphere_plate();
  Params p;
  p.mode = "color-sfs";
  p.sfs_prior = "none";
  const auto alone = plate_and_top(scene, reconstruct(scene.image, p, {}));
  EXPECT_NEAR(alone.top - alone.plate, 96.0, 10.0)
      << "plate " << alone.plate << " top " << alone.top;
  const auto fused = plate_and_top(scene, run(scene, "color-sfs"));
  EXPECT_GT(fused.top - fused.plate, 0.7 * 96) << "plate " << fused.plate << " top " << fused.top;
  EXPECT_LT(fused.top - fused.plate, alone.top - alone.plate);
}

TEST(EndToEnd, ShapeFromShadingModesGiveFiniteDepthsOnEveryScene) {
  for (const char* mode : {"tsai-shah", "color-sfs"}) {
    for (const auto& name : synth::scene_names()) {
      const auto scene = synth::make_scene(name);
      Params p;
      p.mode = mode;
      p.max_objects = name == "two-objects" ? 2 : 1;
      const auto r = reconstruct(scene.image, p, {});
      ASSERT_EQ(r.depth.size(), r.mesh.points.size());
      const auto [lo, hi] = std::minmax_element(r.depth.begin(), r.depth.end());
      EXPECT_TRUE(std::isfinite(*lo) && std::isfinite(*hi)) << mode << " " << name;
      EXPECT_GT(*hi - *lo, 5.0) << mode << " " << name;
    }
  }
}

// The NRMSE targets (paper 3x better than value here, color-sfs) are asserted with the
// benchmark's own metric in tests/eval/test_mode_ordering.cpp.

TEST(EndToEnd, SilhouetteMatchesTheTrueMask) {
  for (const auto& name : synth::scene_names()) {
    const auto scene = synth::make_scene(name);
    Params p;
    p.max_objects = name == "two-objects" ? 2 : 1;
    const auto r = reconstruct(scene.image, p, {});
    cv::Mat inter, uni;
    cv::bitwise_and(r.outline.mask, scene.mask, inter);
    cv::bitwise_or(r.outline.mask, scene.mask, uni);
    EXPECT_GT(static_cast<double>(cv::countNonZero(inter)) / cv::countNonZero(uni), 0.97) << name;
  }
}

TEST(EndToEnd, Figure4CuttingLowersTheYellowLettersUnderGrey) {
  // Under RGB grey the yellow lettering is the brightest cluster and stands proud of the dome;
  // the cutting step lowers it by a positive delta.
  const auto scene = synth::lettered_dome();
  Params p;
  p.intensity = "gray";
  const auto r = reconstruct(scene.image, p, {});
  EXPECT_GT(r.delta, 1.0);
  ASSERT_EQ(r.clusters.sizes.size(), 3u);
  EXPECT_GT(r.clusters.mean_intensity[2], r.clusters.mean_intensity[1]);
}

TEST(EndToEnd, BlankImageHasNoObject) {
  const cv::Mat blank(480, 640, CV_8UC3, cv::Scalar(255, 255, 255));
  try {
    reconstruct(blank, Params{}, {});
    FAIL() << "a blank image gave a model";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::no_object);
  }
}

// A black frame (a lens cap, the lamp off, a camera's black frames at start) is no_object in
// every mode, and says it is black: the backdrop outline once took an all-zero frame for one
// object, "darker than any shadow" of a backdrop that read black, and modelled the whole frame.
TEST(EndToEnd, ABlackFrameIsNoObjectInEveryModeAndSaysSo) {
  cv::Mat noisy(480, 640, CV_8UC3);
  cv::randu(noisy, cv::Scalar::all(0), cv::Scalar::all(6));
  for (const cv::Mat& frame : {cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0)), noisy}) {
    for (const std::string& mode : mode_names()) {
      Params p;
      p.mode = mode;
      try {
        reconstruct(frame, p, {});
        ADD_FAILURE() << mode << ": a black frame gave a model";
      } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::no_object) << mode << ": " << e.what();
        EXPECT_NE(std::string(e.what()).find("the frame is black"), std::string::npos) << e.what();
      }
    }
  }
  // A dim frame that is lit (backdrop at 12 of 255, an object darker and bluer) is no black
  // frame: the backdrop outline still finds its object.
  cv::Mat dim(480, 640, CV_8UC3, cv::Scalar::all(12));
  cv::circle(dim, {320, 240}, 100, cv::Scalar(20, 9, 4), cv::FILLED);
  Params p;
  p.mode = "color-sfs";
  const Reconstruction r = reconstruct(dim, p, {});
  ASSERT_EQ(r.outline.components.size(), 1u);
  EXPECT_NEAR(cv::countNonZero(r.outline.mask), CV_PI * 100 * 100, 0.05 * CV_PI * 100 * 100);
}

// Dust on an empty backdrop: specks of 1 to 8 px and thin scratches, in every mode, end as
// no_object (or a model), never as a crash. A 5x5 speck once gave a flat triangulation whose
// domain walk dereferenced NULL.
TEST(EndToEnd, DustOnTheBackdropIsNoObjectOrAModelNeverACrash) {
  std::vector<cv::Mat> frames;
  for (int size = 1; size <= 8; ++size) {
    cv::Mat f(480, 640, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::rectangle(f, cv::Rect(300, 200, size, size), cv::Scalar(20, 20, 20), cv::FILLED);
    frames.push_back(f);
  }
  for (const cv::Rect line :
       {cv::Rect(100, 240, 400, 1), cv::Rect(320, 50, 1, 300), cv::Rect(100, 240, 400, 2)}) {
    cv::Mat f(480, 640, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::rectangle(f, line, cv::Scalar(0, 0, 0), cv::FILLED);
    frames.push_back(f);
  }
  int no_object = 0;
  for (const std::string& mode : mode_names()) {
    Params p;
    p.mode = mode;
    for (const cv::Mat& f : frames) {
      try {
        const Reconstruction r = reconstruct(f, p, {});
        EXPECT_FALSE(r.mesh.faces.empty());
      } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::no_object) << mode << ": " << e.what();
        ++no_object;
      }
    }
  }
  EXPECT_GT(no_object, 0);  // the smallest specks hold no triangle at all
}

}  // namespace
}  // namespace shadescan
