#pragma once
// Height primitives the scenes are built from, each with its exact slope. std::nullopt = the
// point is outside the primitive's footprint.

#include <opencv2/core.hpp>
#include <optional>

#include "synth/surface.hpp"

namespace shadescan::synth {

// z = height * sqrt(1 - (dx/a)^2 - (dy/b)^2): vertical at its rim, so the rim shades to black.
std::optional<Height> half_ellipsoid(cv::Point2d p, cv::Point2d centre, double a, double b,
                                     double height);

// The part of a sphere above a plane: a disc of base_radius on the plane, rising to height at the
// centre (height <= base_radius, so the cap is a height field). It meets the plane at a slant.
std::optional<Height> spherical_cap(cv::Point2d p, cv::Point2d centre, double base_radius,
                                    double height);

}  // namespace shadescan::synth
