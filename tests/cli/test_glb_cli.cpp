// `shadescan reconstruct -o OUT.glb` read by another program: Open3D (python3-open3d, installed
// by scripts/install-deps) loads the .glb the real CLI wrote with as many vertices and triangles
// as the CLI's --json says, the colours of the same model's .ply and its points by the mapping
// of io/glb_file.hpp. Without python3-open3d the test fails: it is a test dependency.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "io/model_files.hpp"
#include "support/run_command.hpp"
#include "synth/scene.hpp"

namespace shadescan {
namespace {

using test::run_shadescan;
using test::TempDir;
namespace fs = std::filesystem;

// Debian's python, not the first python3 on PATH (a pyenv one lacks Debian's modules).
constexpr const char* python = "/usr/bin/python3";

// Loads argv[1] with Open3D and writes what it read to argv[2] as JSON.
constexpr const char* open3d_script = R"(
import json, sys
import numpy as np
import open3d as o3d
mesh = o3d.io.read_triangle_mesh(sys.argv[1])
json.dump({
    "vertices": len(mesh.vertices),
    "triangles": len(mesh.triangles),
    "has_colors": mesh.has_vertex_colors(),
    "points": np.asarray(mesh.vertices).tolist(),
    "colors": np.asarray(mesh.vertex_colors).tolist(),
}, open(sys.argv[2], "w"))
)";

double srgb_to_linear(int byte) {
  const double c = byte / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

TEST(GlbCli, Open3dReadsTheCountsColoursAndPointsOfTheModel) {
  TempDir dir;
  const fs::path image = dir / "sphere.png";
  ASSERT_TRUE(cv::imwrite(image.string(), synth::sphere_plate().image));
  const fs::path glb = dir / "model.glb", ply = dir / "model.ply";
  const auto r = run_shadescan({"reconstruct", image.string(), "-o", glb.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["outputs"], nlohmann::json::array({glb.string()}));
  // The same image gives the same model: its .ply says what the .glb must hold.
  ASSERT_EQ(run_shadescan({"reconstruct", image.string(), "-o", ply.string()}).exit_code, 0);
  const Model model = read_model(ply);
  ASSERT_EQ(model.n_vertices(), summary["vertices"].get<std::size_t>());
  ASSERT_GT(model.n_faces(), 1000u);

  const fs::path read = dir / "open3d.json";
  const auto o3d = test::run_command({python, "-c", open3d_script, glb.string(), read.string()});
  ASSERT_EQ(o3d.exit_code, 0) << "Open3D could not read the .glb (is python3-open3d installed? "
                                 "scripts/install-deps installs it):\n"
                              << o3d.err;
  const auto got = nlohmann::json::parse(test::read_file(read));
  EXPECT_EQ(got["vertices"].get<std::size_t>(), summary["vertices"].get<std::size_t>());
  EXPECT_EQ(got["triangles"].get<std::size_t>(), summary["faces"].get<std::size_t>());
  ASSERT_TRUE(got["has_colors"].get<bool>());
  ASSERT_EQ(got["colors"].size(), model.n_vertices());
  ASSERT_EQ(got["points"].size(), model.n_vertices());

  float lo[2] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
  float hi[2] = {-lo[0], -lo[1]};
  for (const auto v : model.vertices()) {
    for (int i = 0; i < 2; ++i) {
      lo[i] = std::min(lo[i], model.point(v)[i]);
      hi[i] = std::max(hi[i], model.point(v)[i]);
    }
  }
  const double cx = (lo[0] + hi[0]) / 2.0, cy = (lo[1] + hi[1]) / 2.0;
  int colour_mismatches = 0, point_mismatches = 0, distinct = 0;
  Model::Color previous(0, 0, 0);
  for (const auto v : model.vertices()) {
    const auto i = static_cast<std::size_t>(v.idx());
    const auto& c = model.color(v);
    if (i == 0 || c != previous) ++distinct;
    previous = c;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(got["colors"][i][k].get<double>() - srgb_to_linear(c[k])) > 1e-6)
        ++colour_mismatches;
    }
    const auto& p = model.point(v);
    const double expected[3] = {(p[0] - cx) * 0.001, (p[1] - cy) * 0.001, p[2] * 0.001};
    for (int k = 0; k < 3; ++k) {
      if (std::abs(got["points"][i][k].get<double>() - expected[k]) > 1e-6) ++point_mismatches;
    }
  }
  EXPECT_EQ(colour_mismatches, 0);
  EXPECT_EQ(point_mismatches, 0);
  EXPECT_GT(distinct, 100) << "the sphere's shading gives the vertices many colours";
}

}  // namespace
}  // namespace shadescan
