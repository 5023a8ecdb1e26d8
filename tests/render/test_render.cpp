// The software renderer on models whose picture is known.
#include <gtest/gtest.h>

#include "base/error.hpp"
#include "io/model.hpp"
#include "render/render.hpp"

namespace shadescan::render {
namespace {

// A square of two triangles at height z, coloured rgb, spanning [x0, x0 + side] x [0, side].
void add_square(Model& m, float x0, float side, float z, Model::Color rgb) {
  Model::VertexHandle v[4] = {m.add_vertex({x0, 0, z}), m.add_vertex({x0 + side, 0, z}),
                              m.add_vertex({x0 + side, side, z}), m.add_vertex({x0, side, z})};
  for (auto h : v) m.set_color(h, rgb);
  m.add_face(v[0], v[1], v[2]);
  m.add_face(v[0], v[2], v[3]);
}

Model coloured() {
  Model m;
  m.request_vertex_colors();
  return m;
}

int count_colour(const cv::Mat& img, cv::Vec3b bgr) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) n += img.at<cv::Vec3b>(y, x) == bgr;
  }
  return n;
}

TEST(Render, FrontViewShowsTheVertexColourLitHeadOn) {
  Model m = coloured();
  add_square(m, 0, 100, 5, {200, 100, 50});
  const cv::Mat img = render_model(m, View::front, {200, 200});
  ASSERT_EQ(img.size(), cv::Size(200, 200));
  // Facing the viewer the light is 1: the colour itself, as BGR.
  EXPECT_EQ(img.at<cv::Vec3b>(100, 100), cv::Vec3b(50, 100, 200));
  EXPECT_EQ(img.at<cv::Vec3b>(2, 2), cv::Vec3b(235, 235, 235));  // the margin is ground
  EXPECT_GT(count_colour(img, {50, 100, 200}), 150 * 150);
}

TEST(Render, TheNearerSurfaceHidesTheFarther) {
  Model m = coloured();
  add_square(m, 0, 100, 0, {255, 0, 0});    // red, far
  add_square(m, 50, 100, 20, {0, 0, 255});  // blue, near, overlapping the right half of red
  const cv::Mat img = render_model(m, View::front, {300, 200});
  // The overlap [50, 100] is blue; red shows only left of it.
  const int blue = count_colour(img, {255, 0, 0});
  const int red = count_colour(img, {0, 0, 255});
  EXPECT_GT(blue, red * 1.6);
  EXPECT_GT(red, 0);
}

TEST(Render, SideViewOfAFlatModelIsAThinLine) {
  // A flat square seen edge-on from the side covers almost nothing; with depth it covers more.
  Model flat = coloured();
  add_square(flat, 0, 100, 0, {0, 200, 0});
  Model slanted = coloured();
  auto a = slanted.add_vertex({0, 0, 0}), b = slanted.add_vertex({100, 0, 100}),
       c = slanted.add_vertex({100, 100, 100}), d = slanted.add_vertex({0, 100, 0});
  for (auto h : {a, b, c, d}) slanted.set_color(h, {0, 200, 0});
  slanted.add_face(a, b, c);
  slanted.add_face(a, c, d);
  const cv::Size size{200, 200};
  const cv::Mat ground(size, CV_8UC3, cv::Scalar(235, 235, 235));
  auto covered = [&](const cv::Mat& img) {
    cv::Mat diff;
    cv::absdiff(img, ground, diff);
    return cv::countNonZero(diff.reshape(1));
  };
  EXPECT_LT(covered(render_model(flat, View::side, size)), 3 * 200 * 3);
  EXPECT_GT(covered(render_model(slanted, View::side, size)), 100 * 100);
  EXPECT_GT(covered(render_model(slanted, View::iso, size)), 50 * 50);
}

TEST(Render, BadInputsAreErrorsNotCrashes) {
  EXPECT_THROW(parse_view("top"), Error);
  EXPECT_EQ(parse_view("iso"), View::iso);
  EXPECT_THROW(render_model(Model{}, View::front), Error);
  Model m = coloured();
  add_square(m, 0, 10, 0, {1, 2, 3});
  EXPECT_THROW(render_model(m, View::front, {4, 4}), Error);
  m.set_point(Model::VertexHandle(0), {NAN, 0, 0});
  EXPECT_THROW(render_model(m, View::front), Error);
}

}  // namespace
}  // namespace shadescan::render
