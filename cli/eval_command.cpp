// shadescan eval [--out DIR] [--scenes a,b] [--modes a,b] [--size WxH] [--capture clean|kiosk|both]
//                [--kiosk-variant N] [--kiosk-off PART,...] [--neutral SHARE]
//                [--set K=V]... [--renders] [--pictures] [--footprints]
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "base/error.hpp"
#include "base/frame_memory.hpp"
#include "base/text.hpp"
#include "commands.hpp"
#include "eval/chart.hpp"
#include "eval/footprint.hpp"
#include "eval/report.hpp"
#include "eval/runner.hpp"
#include "eval/scanned.hpp"
#include "io/model.hpp"
#include "io/png_file.hpp"
#include "pipeline/modes.hpp"
#include "render/render.hpp"
#include "size_option.hpp"
#include "synth/capture.hpp"
#include "synth/scene.hpp"

namespace shadescan::cli {
namespace {

namespace fs = std::filesystem;

struct EvalArgs {
  std::string out = "eval-results";
  std::vector<std::string> scenes;
  std::vector<std::string> modes;
  std::string size = "640x480";
  double noise = 0;
  int jpeg = 0;
  std::string capture = "both";
  int kiosk_variant = 0;
  std::vector<std::string> kiosk_off;
  double neutral = 0;
  std::vector<std::string> sets;
  bool renders = false;
  bool pictures = false;
  bool footprints = false;
  std::vector<std::string> views{"front", "side"};
};

void make_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(ErrorKind::io, "cannot create '" + dir.string() + "': " + ec.message());
}

void run(const EvalArgs& args) {
  eval::EvalOptions options;
  options.scenes = args.scenes;
  options.modes = args.modes;
  options.size = parse_size(args.size, "--size");
  options.noise_sigma = args.noise;
  options.jpeg_quality = args.jpeg;
  if (args.capture == "both") {
    options.captures = {"clean", "kiosk"};
  } else if (args.capture == "clean" || args.capture == "kiosk") {
    options.captures = {args.capture};
  } else {
    throw Error(ErrorKind::usage,
                "--capture takes clean, kiosk or both, got '" + args.capture + "'");
  }
  options.kiosk_variant = args.kiosk_variant;
  options.kiosk_off = args.kiosk_off;
  options.neutral = args.neutral;
  for (const auto& kv : args.sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw Error(ErrorKind::usage, "--set takes KEY=VALUE, got '" + kv + "'");
    }
    set_param(options.params, kv.substr(0, eq), kv.substr(eq + 1));
  }
  std::vector<render::View> views;
  for (const auto& v : args.views) views.push_back(render::parse_view(v));
  eval::check_names(options);  // a typo costs no directory and no work
  const fs::path out(args.out);
  make_dir(out);
  if (args.renders || args.footprints) {
    if (args.renders) make_dir(out / "renders");
    if (args.footprints) make_dir(out / "footprints");
    options.on_result = [&](const synth::Scene& scene, const std::string& mode,
                            const Reconstruction& r) {
      if (args.footprints) {
        write_png(out / "footprints" / (scene.name + "-" + mode + ".png"),
                  eval::footprint_picture(r, scene.mask));
      }
      if (!args.renders) return;
      const Model model = build_model(r);
      for (std::size_t i = 0; i < views.size(); ++i) {
        write_png(out / "renders" / (scene.name + "-" + mode + "-" + args.views[i] + ".png"),
                  render::render_model(model, views[i]));
      }
    };
  }

  if (args.pictures) {
    make_dir(out / "pictures");
    options.on_scene = [&](const synth::Scene& scene) {
      write_png(out / "pictures" / (scene.name + ".png"), scene.image);
    };
  }

  // The ms column is the pipeline's, as the daemon runs it: without this every frame of a new
  // size paid its buffers' page faults again (the clean synthetic scenes at 1920x1080 read 40-77
  // ms a frame, against 17 ms without the faults).
  keep_frame_memory();
  const auto rows = eval::run_eval(options);
  const std::string table = eval::markdown_table(rows);
  eval::write_text_file(out / "eval.md", table);
  eval::write_text_file(out / "eval.csv", eval::csv_table(rows));
  write_png(out / "eval-chart.png", eval::bar_chart(rows));
  std::cout << "NRMSE (correlation) of vertex depths against the true depth, after a "
               "least-squares affine fit, / footprint IoU against the true mask:\n\n"
            << table;
  for (const auto& r : rows) {
    if (!r.error.empty())
      std::cerr << "shadescan: " << r.scene << " (" << r.capture << ") / " << r.mode << ": "
                << r.error << '\n';
  }
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand(
      "eval", "run every mode on every ground-truth scene and score it against the true depth");
  // Not default_scenes(): that reads the meshes' package, which --help has no need of.
  const std::string scene_list =
      join(synth::scene_names()) + ", and with libcgal-demo <mesh>-0..2 for " + [] {
        std::vector<std::string> meshes;
        for (const auto& s : eval::scanned_scenes())
          if (std::find(meshes.begin(), meshes.end(), s.mesh) == meshes.end())
            meshes.push_back(s.mesh);
        return join(meshes);
      }();
  const std::string mode_list = join(mode_names());
  cmd->add_option("--out", args->out, "directory for eval.md, eval.csv, eval-chart.png, renders/")
      ->capture_default_str();
  cmd->add_option("--scenes", args->scenes,
                  "comma-separated scenes (default all: " + scene_list + ")")
      ->delimiter(',');
  cmd->add_option("--modes", args->modes, "comma-separated modes (default all: " + mode_list + ")")
      ->delimiter(',');
  cmd->add_option("--size", args->size, "WIDTHxHEIGHT of the scenes")->capture_default_str();
  cmd->add_option("--noise", args->noise, "Gaussian noise on the pictures, sigma in grey levels")
      ->capture_default_str();
  cmd->add_option("--jpeg", args->jpeg,
                  "JPEG quality the clean pictures are compressed at after the noise, 1..100 "
                  "(0: none)")
      ->capture_default_str();
  cmd->add_option("--capture", args->capture,
                  "clean (the paper's conditions), kiosk (backdrop paper, lamp off the axis, cast "
                  "shadow, fall-off, vignetting, noise, JPEG) or both, side by side")
      ->capture_default_str();
  cmd->add_option("--kiosk-variant", args->kiosk_variant,
                  "another draw of each scene's kiosk (paper, lamp, fall-off, noise): 0 is the "
                  "benchmark's, on which the pipeline was tuned; 1, 2, ... are held out")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_option("--kiosk-off", args->kiosk_off,
                  "parts of every kiosk capture switched off, to see what each costs: " +
                      join(synth::kiosk_part_names()) + " (comma-separated)")
      ->delimiter(',');
  cmd->add_option(
         "--neutral", args->neutral,
         "every object of the kiosk captures painted in the paper's own colour times this "
         "share (0..1.25, above 1 whiter than the paper; needs --capture kiosk): what the colour "
         "test cannot tell from a "
         "shadow")
      ->capture_default_str();
  cmd->add_option("--set", args->sets, "a pipeline parameter KEY=VALUE for every run (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_flag("--renders", args->renders, "save a picture of every model in DIR/renders/");
  cmd->add_flag("--pictures", args->pictures,
                "save every picture the modes are given in DIR/pictures/ (<scene>[-kiosk].png)");
  cmd->add_flag(
      "--footprints", args->footprints,
      "save where every model's footprint errs in DIR/footprints/ (<scene>[-kiosk]-<mode>.png: "
      "grey both, red the model's only, blue the truth's only)");
  cmd->add_option("--views", args->views, "views of --renders: front, side, iso (comma-separated)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->footer(
      "NRMSE: RMSE of the vertex depths after the least-squares affine fit to the true depth, "
      "over\n"
      "the true depth's range at those vertices. Scenes are reconstructed from their picture\n"
      "alone. Exit 2: usage (unknown scene, mode, key or view); 5: an output could not be "
      "written.");
  cmd->callback([args] { run(*args); });
}

}  // namespace shadescan::cli
