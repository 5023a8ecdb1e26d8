#pragma once
// Objects the colour test cannot see. A white, grey or black-and-white object on paper of its own
// chromaticity (plaster, stone, steel on grey paper) is, pixel by pixel, a shadow: darker than
// the paper and of its colour, its lit top perhaps the paper's brightness. A shadow of an object
// the mask holds lies against that object; a dim region standing free of every object is either
// the shadow of something outside the frame (an operator's arm: soft-edged, from so far) or such
// an object, whose outline is a sharp step wherever it meets paper brighter than its rim (its
// lit side at least; its far side may meet its own cast shadow, as dark).

#include <opencv2/core.hpp>

#include "pipeline/backdrop/backdrop_model.hpp"
#include "pipeline/params.hpp"

namespace shadescan {

// mask (CV_8U, 255 object) with the neutral objects added: in each region of at least min_area
// px that the colour test calls dim or object (`pixels`, its classes, colour_test.hpp; the mask's
// own objects of the paper's colour included, found by their level alone), more than 3 px
// from every coloured object of the mask, the parts the paper's outline (find_outline, params'
// Canny) closes within it, of at least min_area px, at least a fifth of whose outline is a sharp
// step (sharp_step.hpp, onto paper of any brightness). bgr is the frame (CV_8UC3), backdrop its
// model.
cv::Mat with_neutral_objects(const cv::Mat& mask, const cv::Mat& pixels, const cv::Mat& bgr,
                             const BackdropModel& backdrop, const Params& params, double min_area);

}  // namespace shadescan
