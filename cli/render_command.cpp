// shadescan render MODEL -o VIEW.png [--view front|side|iso] [--size WxH]
#include <memory>
#include <string>

#include "base/error.hpp"
#include "commands.hpp"
#include "io/model_files.hpp"
#include "io/png_file.hpp"
#include "render/render.hpp"
#include "size_option.hpp"

namespace shadescan::cli {
namespace {

struct RenderArgs {
  std::string model;
  std::string output;
  std::string view = "front";
  std::string size = "640x480";
};

void run(const RenderArgs& args) {
  // Arguments first, so that a typo costs no model read.
  const render::View view = render::parse_view(args.view);
  const cv::Size size = parse_size(args.size, "--size");
  const Model model = read_model(args.model);
  write_png(args.output, render::render_model(model, view, size));
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand(
      "render", "draw a model as a picture (orthographic, z-buffered, vertex colours)");
  cmd->add_option("MODEL", args->model,
                  "model file (.om, .ply; .obj and .stl without colours; not .glb)")
      ->required();
  cmd->add_option("-o,--output", args->output, "picture to write (.png)")->required();
  cmd->add_option("--view", args->view,
                  "front: from the camera; side: from the right, depth across; iso: from above "
                  "right")
      ->capture_default_str();
  cmd->add_option("--size", args->size, "WIDTHxHEIGHT of the picture")->capture_default_str();
  cmd->footer("Exit 2: usage (bad view, size or extension); 3: unreadable model; 5: write failed.");
  cmd->callback([args] { run(*args); });
}

}  // namespace shadescan::cli
