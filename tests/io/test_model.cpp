#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "io/model.hpp"
#include "pipeline/reconstruct.hpp"

namespace shadescan {
namespace {

// A flat orange disc on black, with a known mask: every depth is the same level.
Reconstruction flat_disc(const std::string& mode) {
  cv::Mat image(120, 160, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::circle(image, {80, 60}, 45, cv::Scalar(0, 128, 255), cv::FILLED);
  cv::Mat mask = cv::Mat::zeros(image.size(), CV_8U);
  cv::circle(mask, {80, 60}, 45, cv::Scalar(255), cv::FILLED);
  Params p;
  p.mode = mode;
  return reconstruct(image, p, mask);
}

TEST(Model, VerticesCarryPositionColourAndTexcoord) {
  const Reconstruction r = flat_disc("value");
  const Model m = build_model(r);
  ASSERT_EQ(m.n_vertices(), r.mesh.points.size());
  ASSERT_EQ(m.n_faces(), r.mesh.faces.size());
  for (auto v : m.vertices()) {
    const auto& src = r.mesh.points[v.idx()];
    const auto p = m.point(v);
    EXPECT_FLOAT_EQ(p[0], src.x);
    EXPECT_FLOAT_EQ(p[1], 120 - src.y);
    EXPECT_FLOAT_EQ(p[2], 100);  // V of (255, 128, 0) is 1.0, times depth_scale
    EXPECT_EQ(m.color(v), Model::Color(255, 128, 0));
    EXPECT_FLOAT_EQ(m.texcoord2D(v)[0], src.x / 160);
    EXPECT_FLOAT_EQ(m.texcoord2D(v)[1], 1 - src.y / 120);
  }
}

TEST(Model, FacesPointAtTheCamera) {
  const Model m = build_model(flat_disc("value"));
  for (auto f : m.faces()) {
    // Counter-clockwise seen from +z: the face normal of a flat mesh is +z.
    EXPECT_NEAR(m.normal(f)[2], 1.0, 1e-5);
  }
  for (auto v : m.vertices()) {
    EXPECT_NEAR(m.normal(v)[2], 1.0, 1e-5);
    EXPECT_TRUE(m.is_manifold(v));
  }
}

TEST(Model, PaperModeOnAFlatDiscStaysFlat) {
  // One plateau without differing neighbours, one colour: nothing moves.
  const Reconstruction r = flat_disc("paper");
  for (double d : r.depth) EXPECT_DOUBLE_EQ(d, 100);
  EXPECT_DOUBLE_EQ(r.delta, 0);
}

}  // namespace
}  // namespace shadescan
