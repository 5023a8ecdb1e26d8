#pragma once
// Stage 1, contour (Section IV-A): where the object is.

#include <opencv2/core.hpp>
#include <vector>

#include "pipeline/params.hpp"

namespace shadescan {

// One object: its outer boundary and the boundaries of its holes, in pixel coordinates
// (x = column, y = row), each a closed ring of boundary pixels of the object.
struct Component {
  std::vector<cv::Point> outer;
  std::vector<std::vector<cv::Point>> holes;
  double area = 0;  // of the outer ring minus the holes, px^2
};

struct Outline {
  cv::Mat mask;                       // CV_8U, 255 = object (the kept components only)
  std::vector<Component> components;  // largest first, at most params.max_objects (0: all)
  // The pixels the depth stages read where they are not `mask`'s: the backdrop outline's colour
  // test, whose edge at_half_coverage moved by up to a pixel for the footprint (the depth
  // stages' constants were chosen on the colour test's edge), on the frame's own pixels less
  // what that edge gave back to the paper (read_within_the_edge). Empty: mask.
  cv::Mat read_mask;
};

// The object's pixels as the depth stages read them.
inline const cv::Mat& pixels_read(const Outline& outline) {
  return outline.read_mask.empty() ? outline.mask : outline.read_mask;
}

// What the record and --json list of each object: its area and its bounding box in the frame.
struct ObjectSummary {
  double area = 0;  // px, holes excluded
  cv::Rect bounds;
};
std::vector<ObjectSummary> summarise_objects(const Outline& outline);

// Canny(canny_low, canny_high) on the grey image, dilate_iterations 3x3 dilations to close gaps,
// external contours filled; then eroded by as much as it was dilated plus the edge pixel, so that
// the outline lies on the object's edge rather than dilate_iterations pixels outside it.
Outline find_outline(const cv::Mat& bgr, const Params& params);

// A user-given mask (non-zero = object) replaces find_outline; holes in it are kept.
// Also the backdrop outline's last step (pipeline/backdrop/). params.max_objects resolved (>= 0).
Outline outline_from_mask(const cv::Mat& mask, const Params& params);

}  // namespace shadescan
