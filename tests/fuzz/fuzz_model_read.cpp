// The model readers `shadescan render` uses (io/model_files.hpp, then render::render_model as
// cli/render_command.cpp does, at a small size). Input: a format byte (modulo 4: om, ply, obj,
// stl), then the model file's bytes, written to a scratch file of that extension since the
// readers take a path. Read through a ModelReader: read_model's checks and answers, with one
// reader child for many inputs instead of a fork for each (25 ms of every execution here).
#include <cstddef>
#include <cstdint>
#include <string>

#include "base/error.hpp"
#include "fuzz_support.hpp"
#include "io/model_files.hpp"
#include "render/render.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shadescan;
  static const char* const formats[4] = {"om", "ply", "obj", "stl"};
  static constexpr render::View views[3] = {render::View::front, render::View::side,
                                            render::View::iso};
  fuzz::Reader in(data, size);
  const std::uint8_t selector = in.u8();
  const auto path = fuzz::scratch_file(std::string("model.") + formats[selector % 4], in.rest());
  try {
    static ModelReader reader;
    const Model model = reader.read(path);
    const cv::Mat view = render::render_model(model, views[(selector >> 2) % 3], {48, 36});
    if (view.cols != 48 || view.rows != 36) fuzz::fail("render_model ignored the size");
    fuzz::note("rendered a model of " + std::to_string(model.n_vertices()) + " vertices");
  } catch (const Error& e) {
    fuzz::note(std::string("refused: ") + e.what());
  }
  return 0;
}
