#pragma once
// The backdrop outline's edge, placed where the object covers half a pixel.

#include <opencv2/core.hpp>

namespace shadescan {

// A pixel on the object's edge is partly object and partly what lies behind it (the lens and
// the sensor mix the two; a render antialiases them): its colour c lies between the object's
// just inside, c_in, and the backdrop's just outside, c_out, at the object's share
// a = (c - c_out).(c_in - c_out) / |c_in - c_out|^2. The colour test that made `mask` calls a
// pixel object as soon as some of the object's colour shows in it, and a dark rim backdrop as
// long as it is dark like a shadow; here every pixel within one of the mask's edge, inside or
// out, is object when a >= 1/2, so that the outline runs where a footprint's does. c_in and c_out
// are the means, within 2 px of the pixel, of the mask's pixels off its edge and of the pixels
// at least 2 px from the mask: c_out is read beside the pixel, so an object's edge in its own
// cast shadow is judged against the shadow. They are read that close to the edge, where the
// lens's blur still reaches them, because the kiosk captures' footprints come out best so
// (footprint IoU over the benchmark's kiosk renders 0.980 against 0.976 read a pixel further
// off). Where the two sides differ too little to tell, or one of them is not there (the frame's
// edge), the pixel keeps the mask's value. bgr CV_8UC3, mask CV_8U of its size.
cv::Mat at_half_coverage(const cv::Mat& bgr, const cv::Mat& mask);

}  // namespace shadescan
