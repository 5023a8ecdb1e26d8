#pragma once
// Straight walls in an outline that is otherwise an occluding rim: the flat end of a can, a bottle
// or a vase lying on the backdrop, seen edge-on from above. There the surface stands at its full
// height right up to the outline, where everywhere else round the object it turns away from the
// camera. The silhouette prior takes every outline pixel for the object's lowest and would pull
// such an end down to the backdrop; the march, seeded at the rims alone, already does not.

#include <opencv2/core.hpp>

namespace shadescan {

// CV_8U, 255 on the border pixels of `mask` (inside, with a 4-neighbour outside) that lie on a
// wall: a run of an object's outer outline beside which the rims' test seeded nothing (`seeds`,
// rim_seeds()), at least a tenth of that outline long, and straight (no pixel of it further from
// its chord than 3 % of its length), on an outline that is at least half rim. A run along the
// frame's edge is none: the object goes on past the frame.
cv::Mat straight_walls(const cv::Mat& mask, const cv::Mat& seeds);

// CV_32F: each mask pixel's distance to the outline but its walls (to the nearest pixel outside
// the mask beside a border pixel that is no wall), 0 outside. Without walls it is `inside_by`,
// the distance to the outline (distance_inside(mask)), which is returned as it is.
cv::Mat distance_past_walls(const cv::Mat& mask, const cv::Mat& walls, const cv::Mat& inside_by);

}  // namespace shadescan
