// `shadescan synth`: renders a ground-truth scene (synth/scene.hpp) to picture files.
#include <charconv>
#include <iostream>
#include <memory>
#include <string>

#include "base/error.hpp"
#include "base/text.hpp"
#include "commands.hpp"
#include "synth/capture.hpp"
#include "synth/scene.hpp"
#include "synth/scene_files.hpp"

namespace shadescan::cli {

namespace {

struct SynthArgs {
  std::string scene;
  std::string image;
  std::string depth;
  std::string mask;
  std::string size = "640x480";
  std::string offset = "0,0";
  double noise = 0;
  std::string capture = "clean";
  bool list = false;
};

// Parses "A<sep>B" as two numbers of type T, the whole text and nothing else.
template <typename T>
bool parse_pair(const std::string& text, char sep, T& a, T& b) {
  const auto at = text.find(sep);
  if (at == std::string::npos) return false;
  const char* end = text.data() + text.size();
  auto first = std::from_chars(text.data(), text.data() + at, a);
  auto second = std::from_chars(text.data() + at + 1, end, b);
  return first.ec == std::errc{} && first.ptr == text.data() + at && second.ec == std::errc{} &&
         second.ptr == end;
}

void run(const SynthArgs& args) {
  if (args.list) {
    for (const std::string& name : synth::scene_names()) std::cout << name << '\n';
    return;
  }
  if (args.scene.empty()) throw Error(ErrorKind::usage, "synth: a SCENE is required (see --list)");
  if (args.image.empty()) throw Error(ErrorKind::usage, "synth: -o IMAGE is required");

  synth::SceneOptions options;
  if (!parse_pair(args.size, 'x', options.size.width, options.size.height)) {
    throw Error(ErrorKind::usage, "synth: --size '" + args.size + "' is not WIDTHxHEIGHT");
  }
  if (!parse_pair(args.offset, ',', options.offset.x, options.offset.y)) {
    throw Error(ErrorKind::usage, "synth: --offset '" + args.offset + "' is not DX,DY");
  }
  options.noise_sigma = args.noise;
  if (args.capture != "clean" && args.capture != "kiosk")
    throw Error(ErrorKind::usage,
                "synth: --capture takes clean or kiosk, got '" + args.capture + "'");
  synth::Scene scene = synth::make_scene(args.scene, options);
  // The kiosk of the benchmark: `shadescan eval --capture kiosk` scores this very picture.
  if (args.capture == "kiosk") scene = synth::kiosk_capture(scene, synth::kiosk_for(args.scene));
  synth::write_scene_files(scene, {args.image, args.depth, args.mask});
}

}  // namespace

void add_synth_command(CLI::App& app) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand(
      "synth",
      "Render a ground-truth Lambertian scene (orthographic, light at the camera, white backdrop)\n"
      "with its true depth and mask. Depth is in px above the backdrop, 0 on the backdrop.");
  cmd->add_option("SCENE", args->scene, "scene: " + join(synth::scene_names()));
  cmd->add_option("-o,--output", args->image, "picture, 8-bit BGR (.png)");
  cmd->add_option("--depth", args->depth,
                  "true depth: .tiff = 32-bit float TIFF (exact, px); .exr = 32-bit float "
                  "OpenEXR; .png16 or .png = 16-bit PNG of depth x 100 (1/100 px)");
  cmd->add_option("--mask", args->mask, "object mask, 8-bit, 255 = object (.png)");
  cmd->add_option("--size", args->size, "WIDTHxHEIGHT, each side 32..4096")->capture_default_str();
  cmd->add_option("--offset", args->offset, "DX,DY: move the object(s) by this many px")
      ->capture_default_str();
  cmd->add_option("--noise", args->noise, "Gaussian noise on the picture, sigma in grey levels")
      ->capture_default_str();
  cmd->add_option("--capture", args->capture,
                  "clean, or kiosk: as a kiosk camera delivers it (paper backdrop, lamp off the "
                  "axis with its cast shadow, fall-off, vignetting, noise, JPEG), as eval's kiosk")
      ->capture_default_str();
  cmd->add_flag("--list", args->list, "print the scene names and exit");
  cmd->footer(
      "Outputs are written to temporary files and renamed into place only when all of them\n"
      "succeeded: on failure nothing is left at any output path. Exit 2: usage (unknown scene,\n"
      "bad size or extension); 5: a file could not be written.");
  cmd->callback([args] { run(*args); });
}

}  // namespace shadescan::cli
