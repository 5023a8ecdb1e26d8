// shadescan, the executable: finds the subcommand and loads its module. Each subcommand lives in
// a module of its own (cli/CMakeLists.txt) linking only what it needs, so that `--version`
// costs the C++ runtime alone, `reconstruct` the pipeline and codecs (not libcamera, not
// OpenCV's imgcodecs with its 139 libraries), and `devices` libcamera.
#include <CLI/CLI.hpp>
#include <cstring>
#include <iostream>
#include <string>

#include "base/module.hpp"

namespace {

struct Command {
  const char* name;
  const char* summary;  // as the module's own --help says it
};

constexpr Command commands[] = {
    {"reconstruct", "build a 3D model from one image"},
    {"synth", "render a ground-truth Lambertian scene"},
    {"eval", "run every mode on every ground-truth scene and score it against the true depth"},
    {"render", "draw a model as a picture (orthographic, z-buffered, vertex colours)"},
    {"devices", "list V4L2 capture devices (formats, sizes) and libcamera cameras"},
    {"grab", "save one frame of the configured source (or a V4L2 device) as a PNG"},
};

using CommandMain = int (*)(int, char**);

int run_module(const char* name, int argc, char** argv) {
  const std::string file = std::string("shadescan_") + name + ".so";
  try {
    const auto command_main = reinterpret_cast<CommandMain>(shadescan::module_symbol(
        shadescan::module_path(file, SHADESCAN_BUILD_DIR, SHADESCAN_MODULE_BUILD_DIR),
        "shadescan_command_main"));
    return command_main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "shadescan: " << name << ": " << e.what() << '\n';
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // The first argument that is not an option names the subcommand (no top-level option takes a
  // value), so `shadescan reconstruct --help` is answered by the module that knows its options.
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] == '-') continue;
    for (const Command& c : commands) {
      if (std::strcmp(argv[i], c.name) == 0) return run_module(c.name, argc, argv);
    }
    break;
  }
  CLI::App app{"shadescan: 3D models from single images (Sintunata & Aoki 2015)"};
  app.set_version_flag("--version", std::string("shadescan ") + SHADESCAN_VERSION);
  app.require_subcommand(1);
  for (const Command& c : commands) app.add_subcommand(c.name, c.summary);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return 0;  // not reached: a known subcommand was run above
}
