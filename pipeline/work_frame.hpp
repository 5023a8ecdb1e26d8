#pragma once
// The frame the backdrop outline works on when `work_pixels` caps it: the camera's frame reduced
// by a whole factor, an area average (which also averages the sensor's noise away), and the
// outline found there refined back onto the frame's own pixels, so that a 1080p frame costs
// about what a 640x480 one does and its footprint keeps the frame's precision.

#include <cstdint>
#include <opencv2/core.hpp>

#include "pipeline/paper/outline.hpp"
#include "pipeline/params.hpp"

namespace shadescan {

// The least whole factor f for which (width / f) x (height / f) holds at most work_pixels
// pixels; 1 when the frame already does or work_pixels is 0 (no cap).
int work_factor(cv::Size frame, std::int64_t work_pixels);

// The frame (8-bit, any channels) reduced f times in each direction: each work pixel is the mean
// of the f x f frame pixels it covers, rounded to the nearest; the frame's last (width % f)
// columns and (height % f) rows are left out.
cv::Mat reduce_frame(const cv::Mat& image, int f);

// An outline found on the frame reduced f times, on the frame's pixels: each work pixel's mask
// value given to its f x f block (and the left-out columns and rows the nearest block's), then
// the edge placed where the object covers half a frame pixel (half_coverage.hpp, one pass), the
// components found again from that mask. read_mask, what the depth stages read, is the work
// frame's colour test block for block (the depth stages' constants were chosen on that test's
// edge; the placed edge instead: kiosk mean NRMSE 0.157 -> 0.160 at 1920x1080).
Outline outline_on_frame(const Outline& work, const cv::Mat& bgr, int f, const Params& params);

// The params the stages after the outline run with on a frame of factor f: the mesh's interior
// grid and the solve's grid f times coarser, so that their cost is the work frame's.
Params on_work_grid(const Params& params, int f);

}  // namespace shadescan
