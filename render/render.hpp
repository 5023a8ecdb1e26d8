#pragma once
// A software picture of a model, so that a person can look at it without a 3D viewer: the
// paper's front and side figures. Orthographic, z-buffered, vertex colours times a headlight.

#include <opencv2/core.hpp>
#include <string_view>

#include "io/model.hpp"

namespace shadescan::render {

enum class View {
  front,  // from the camera that took the picture (+z)
  side,   // from the object's right (+x): depth runs across the picture
  iso,    // from above right in front, 35 degrees round and 25 degrees down
};

View parse_view(std::string_view name);  // throws Error(usage)

// The model scaled to fit `size` with a margin, on a light grey ground. Depth keeps its own
// unit (a paper-mode model is as deep as its intensity levels, not as its width). Faces are lit
// from both sides so that a mesh seen from behind is not black. Throws Error(bad_input) for a
// model with no face, or a size with a side below 16 px.
cv::Mat render_model(const Model& model, View view, cv::Size size = {640, 480});

}  // namespace shadescan::render
