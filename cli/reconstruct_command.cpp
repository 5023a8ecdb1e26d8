// shadescan reconstruct IMAGE -o OUT.{om,ply,obj,stl,glb} [--mode M] [--mask MASK] [--set K=V]...
// [--json]

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <system_error>
#include <vector>

#include "base/error.hpp"
#include "base/files.hpp"
#include "base/frame_memory.hpp"
#include "commands.hpp"
#include "io/image_decode.hpp"
#include "io/model_files.hpp"
#include "pipeline/modes.hpp"
#include "pipeline/reconstruct.hpp"

namespace shadescan::cli {
namespace {

namespace fs = std::filesystem;

struct ReconstructArgs {
  std::string image;
  std::string output;
  std::string mode;
  std::string mask;
  std::vector<std::string> sets;
  bool json = false;
};

Params params_from(const ReconstructArgs& args) {
  Params params;
  if (!args.mode.empty()) set_param(params, "mode", args.mode);
  for (const auto& kv : args.sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw Error(ErrorKind::usage, "--set takes KEY=VALUE, got '" + kv + "'");
    }
    set_param(params, kv.substr(0, eq), kv.substr(eq + 1));
  }
  find_mode(params.mode);  // an unknown mode is a usage error before any input is read
  return params;
}

// `prepare` sees the final paths after the files are written and before any is renamed into
// place: what may still fail (the --json summary) fails before OUT exists.
void publish(const Model& model, const fs::path& out, const cv::Mat& texture,
             const std::function<void(const std::vector<fs::path>&)>& prepare) {
  const std::string format = format_of(out);
  fs::path parent = out.parent_path();
  if (parent.empty()) parent = ".";
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) {
    throw Error(ErrorKind::io, "cannot create '" + parent.string() + "': " + ec.message());
  }
  // Written beside OUT in a staging directory and renamed into place, so that a failure (or a
  // reader looking at OUT meanwhile) never sees a partial model.
  const TempDirectory staging(parent);
  // Atomic (a reader never sees half a model) but not fsynced: a command-line run promises what
  // cp does. The daemon's spool is the durable path.
  const auto written =
      write_model(model, staging.path(), out.stem().string(), format, texture, /*durable=*/false);
  std::vector<fs::path> targets;
  for (const fs::path& f : written) targets.push_back(parent / f.filename());
  prepare(targets);
  // The model file goes last, so that its appearance means the .mtl and texture are there.
  for (std::size_t i = written.size(); i-- > 0;) commit_file(written[i], targets[i], false);
}

nlohmann::json summary(const Reconstruction& r, const Model& model, const Params& params,
                       const std::vector<fs::path>& files, double total_ms) {
  nlohmann::json j;
  j["mode"] = params.mode;
  j["params_hash"] = params_hash(params);
  j["width"] = r.image_size.width;
  j["height"] = r.image_size.height;
  // What the outline was found on and the grids count: the frame reduced this many times.
  j["work_factor"] = r.work_factor;
  j["objects"] = r.outline.components.size();
  j["object_list"] = nlohmann::json::array();
  for (const ObjectSummary& o : summarise_objects(r.outline))
    j["object_list"].push_back(
        {{"area_px", o.area}, {"bbox", {o.bounds.x, o.bounds.y, o.bounds.width, o.bounds.height}}});
  // The published model's: with solid = true, walls and back included.
  j["vertices"] = model.n_vertices();
  j["faces"] = model.n_faces();
  j["delta"] = r.delta;
  if (r.light) {
    j["light"] = {(*r.light)[0], (*r.light)[1], (*r.light)[2]};
    j["light_ambient"] = r.ambient;
  }
  j["clusters"] = nlohmann::json::array();
  for (std::size_t c = 0; c < r.clusters.sizes.size(); ++c) {
    j["clusters"].push_back(
        {{"size", r.clusters.sizes[c]}, {"mean_intensity", r.clusters.mean_intensity[c]}});
  }
  j["timings_ms"] = nlohmann::json::object();
  for (const auto& t : r.timings) j["timings_ms"][t.stage] = t.ms;
  j["total_ms"] = total_ms;
  j["warnings"] = r.warnings;
  j["outputs"] = nlohmann::json::array();
  for (const auto& f : files) j["outputs"].push_back(f.string());
  return j;
}

void run(const ReconstructArgs& args) {
  // One frame's stages take milliseconds: OpenCV's thread pool costs more to wake than it saves.
  cv::setNumThreads(1);
  const Params params = params_from(args);
  format_of(args.output);  // refuse an unknown extension before the work
  const std::vector<unsigned char> bytes = read_image_file(args.image, params.max_pixels);
  // The pipeline's buffers of one frame (images, gradients, masks, the mesh): up to ~64 bytes a
  // pixel in color-sfs. Measured on a cold 640x480 JPEG, `paper`: 58 -> 42 ms, whole process.
  const ImageHeader header = read_image_header(bytes);
  reserve_frame_memory(
      std::min<std::size_t>(std::size_t{64} * static_cast<std::size_t>(header.width) *
                                static_cast<std::size_t>(header.height),
                            std::size_t{512} << 20));
  const cv::Mat image = decode_image(bytes, params.max_pixels);
  const cv::Mat mask = args.mask.empty() ? cv::Mat() : load_mask(args.mask, params.max_pixels);
  // A picture of the empty backdrop that cannot be read is a usage error, as a bad --set value.
  cv::Mat background;
  if (!params.background.empty()) {
    try {
      background = load_image(params.background, params.max_pixels);
    } catch (const Error& e) {
      throw Error(ErrorKind::usage, std::string("parameter 'background': ") + e.what());
    }
  }

  const auto start = std::chrono::steady_clock::now();
  const Reconstruction r = reconstruct(image, params, mask, background);
  const Model model = build_model(r, params);
  const double total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  // Paths are bytes, JSON is UTF-8: an invalid sequence in a path becomes U+FFFD.
  std::string json;
  publish(model, args.output, image, [&](const std::vector<fs::path>& files) {
    if (args.json)
      json = summary(r, model, params, files, total_ms)
                 .dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  });
  if (args.json) std::cout << json << '\n';
  for (const auto& w : r.warnings) std::cerr << "shadescan: warning: " << w << '\n';
}

}  // namespace

void add_reconstruct_command(CLI::App& app) {
  auto args = std::make_shared<ReconstructArgs>();
  auto* cmd = app.add_subcommand("reconstruct", "build a 3D model from one image");
  cmd->add_option("IMAGE", args->image, "input image (PNG, JPEG, WebP)")->required();
  cmd->add_option("-o,--output", args->output,
                  "model to write; the extension picks the format: .om .ply .obj .stl .glb")
      ->required();
  std::string mode_help = "depth method:";
  for (const auto& m : modes()) mode_help += "\n  " + m.name + ": " + m.summary;
  cmd->add_option("--mode", args->mode, mode_help);
  cmd->add_option("--mask", args->mask, "object mask image (white = object) replacing the contour");
  std::string set_help = "set a pipeline parameter (repeatable); keys:";
  for (const auto& k : param_keys()) set_help += "\n  " + k.key + ": " + k.help;
  cmd->add_option("--set", args->sets, set_help)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_flag("--json", args->json, "print a summary as JSON on stdout");
  cmd->callback([args] { run(*args); });
}

}  // namespace shadescan::cli
