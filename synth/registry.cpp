#include <string>
#include <utility>

#include "base/error.hpp"
#include "base/text.hpp"
#include "synth/scene.hpp"

namespace shadescan::synth {

namespace {

using SceneFunction = Scene (*)(const SceneOptions&);

const std::vector<std::pair<std::string, SceneFunction>>& registry() {
  static const std::vector<std::pair<std::string, SceneFunction>> scenes{
      {"sphere-plate", &sphere_plate},
      {"lettered-dome", &lettered_dome},
      {"vase", &vase},
      {"patches", &patches},
      {"concave", &concave},
      {"two-objects", &two_objects},
      {"two-colour-dome", &two_colour_dome},
  };
  return scenes;
}

}  // namespace

const std::vector<std::string>& scene_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [name, function] : registry()) out.push_back(name);
    return out;
  }();
  return names;
}

Scene make_scene(std::string_view name, const SceneOptions& options) {
  for (const auto& [known, function] : registry()) {
    if (known == name) {
      return function(options);
    }
  }
  throw Error(ErrorKind::usage,
              "unknown scene '" + std::string(name) + "' (scenes: " + join(scene_names()) + ")");
}

Scene make_scene(std::string_view name, cv::Size size) {
  SceneOptions options;
  options.size = size;
  return make_scene(name, options);
}

}  // namespace shadescan::synth
