#pragma once
// Stage 1 on a real backdrop (outline = "backdrop", not the paper's): the object is what differs
// from the backdrop in colour, not in brightness alone. A cast shadow, the lamp's fall-off and
// vignetting darken the backdrop but keep its chromaticity, so none of them is taken for object;
// several objects, objects with holes and objects touching the frame's edge are each kept.

#include <opencv2/core.hpp>

#include "pipeline/backdrop/backdrop_model.hpp"
#include "pipeline/paper/outline.hpp"
#include "pipeline/params.hpp"

namespace shadescan {

// 255 where a pixel is object by its colour: its chromaticity is away from the backdrop's by
// more than the paper's texture and the noise explain; 192 where it is object by its level, of
// the backdrop's colour but clearly brighter than the backdrop there (a white object on grey
// paper) or darker than any shadow (a black object); 128 where it is darker than the backdrop
// but of its colour (a shadow, or an object's dark rim); 0 for backdrop (colour_test.hpp's
// classes). CV_8U, bgr's size.
cv::Mat object_pixels(const cv::Mat& bgr, const BackdropModel& backdrop);

// object_pixels cleaned: specks opened away, small gaps closed, holes filled that are smaller
// than a tenth of min_object_area or mostly darker than the backdrop (a highlight, a patch of
// the backdrop's colour painted on the object), and components smaller than min_object_area of
// the frame dropped. A hole showing the lit backdrop is kept. Then the shaded sides of paints
// near the paper's colour (with_shaded_parts) and the objects of the paper's own colour
// (with_neutral_objects) are added.
cv::Mat backdrop_mask(const cv::Mat& bgr, const BackdropModel& backdrop, const Params& params);

// The stage: backdrop_mask's objects (outline_from_mask), their edge then placed where they
// cover half a pixel (at_half_coverage) for the footprint and the mesh; the colour test's pixels
// are kept as read_mask, what the depth stages read.
Outline backdrop_outline(const cv::Mat& bgr, const BackdropModel& backdrop, const Params& params);

// read_mask less the pixels that the placed edge gave back to the paper, for an outline found on
// the frame's own pixels. Beside a strong edge JPEG's subsampled chroma tints a row of paper
// with the object's colour at the paper's brightness; the colour test takes it and the rims'
// test seeds it. On a work frame (work_frame.hpp) that row is averaged into its block and the
// pixels the edge gives back are the rim's own: there the colour test is read whole.
void read_within_the_edge(Outline& outline);

}  // namespace shadescan
