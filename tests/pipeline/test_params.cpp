#include <gtest/gtest.h>

#include "base/error.hpp"
#include "pipeline/modes.hpp"
#include "pipeline/params.hpp"

namespace shadescan {
namespace {

TEST(Params, DefaultsAreThePapers) {
  const Params p;
  EXPECT_EQ(p.mode, "paper");
  EXPECT_EQ(p.canny_low, 50);
  EXPECT_EQ(p.canny_high, 150);
  EXPECT_EQ(p.grid_step, 10);
  EXPECT_EQ(p.depth_scale, 100);
  EXPECT_EQ(p.kmeans_k, 3);
  EXPECT_EQ(p.median_radius, 15);
}

TEST(Params, SetParsesEveryKind) {
  Params p;
  set_param(p, "grid_step", "8");
  set_param(p, "dp_epsilon", "1.5");
  set_param(p, "intensity", "gray");
  set_param(p, "mode", "value");
  EXPECT_EQ(p.grid_step, 8);
  EXPECT_DOUBLE_EQ(p.dp_epsilon, 1.5);
  EXPECT_EQ(p.intensity, "gray");
  EXPECT_EQ(p.mode, "value");
}

void expect_usage_error_naming(std::string_view key, std::string_view value) {
  Params p;
  try {
    set_param(p, key, value);
    FAIL() << key << "=" << value << " was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage);
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(Params, RejectionsNameTheKey) {
  expect_usage_error_naming("grid_stepp", "10");
  expect_usage_error_naming("grid_step", "ten");
  expect_usage_error_naming("grid_step", "10.5");
  expect_usage_error_naming("grid_step", "0");
  expect_usage_error_naming("median_radius", "-1");
  expect_usage_error_naming("median_radius", "nan");
  expect_usage_error_naming("intensity", "rgb");
  expect_usage_error_naming("kmeans_k", "");
}

TEST(Params, OutlineAndObjectCountResolvePerMode) {
  Params p;
  EXPECT_EQ(p.max_objects, Params::auto_objects);
  EXPECT_EQ(resolve_params(p).outline, "canny");  // the paper's own
  EXPECT_EQ(resolve_params(p).max_objects, 1);
  p.mode = "color-sfs";
  EXPECT_EQ(resolve_params(p).outline, "backdrop");
  EXPECT_EQ(resolve_params(p).max_objects, 0);  // every object
  set_param(p, "outline", "canny");
  EXPECT_EQ(resolve_params(p).max_objects, 1);
  set_param(p, "max_objects", "0");
  EXPECT_EQ(resolve_params(p).max_objects, 0);
  set_param(p, "max_objects", "auto");
  EXPECT_EQ(p.max_objects, Params::auto_objects);
  EXPECT_EQ(describe(p)[5], (std::pair<std::string, std::string>{"max_objects", "auto"}));
  expect_usage_error_naming("outline", "sobel");
  expect_usage_error_naming("max_objects", "-1");
  expect_usage_error_naming("min_object_area", "1.5");
}

TEST(Params, EveryKeyRoundTripsThroughDescribe) {
  const Params defaults;
  Params copy;
  for (const auto& [key, value] : describe(defaults)) set_param(copy, key, value);
  EXPECT_EQ(describe(copy), describe(defaults));
  EXPECT_EQ(describe(defaults).size(), param_keys().size());
}

TEST(Params, HashFollowsEveryValue) {
  const Params a;
  Params b;
  EXPECT_EQ(params_hash(a), params_hash(b));
  EXPECT_EQ(params_hash(a).size(), 16u);
  set_param(b, "median_radius", "14");
  EXPECT_NE(params_hash(a), params_hash(b));
}

}  // namespace
}  // namespace shadescan
