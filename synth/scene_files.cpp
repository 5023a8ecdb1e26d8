#include "synth/scene_files.hpp"

#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "base/error.hpp"
#include "base/files.hpp"
#include "base/text.hpp"

namespace shadescan::synth {

namespace {

std::string lower_extension(const std::filesystem::path& path) {
  const std::string ext = lowercase_extension(path);
  return ext.empty() ? ext : "." + ext;
}

std::vector<unsigned char> encode(const std::string& ext, const cv::Mat& picture,
                                  const std::vector<int>& flags,
                                  const std::filesystem::path& path) {
  std::vector<unsigned char> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(ext, picture, bytes, flags);
  } catch (const cv::Exception&) {
    ok = false;  // OpenCV throws for an extension it has no encoder for
  }
  if (!ok || bytes.empty()) {
    throw Error(ErrorKind::usage, "cannot write '" + path.string() +
                                      "': OpenCV has no encoder for '" + ext +
                                      "' that takes this picture");
  }
  return bytes;
}

}  // namespace

std::vector<unsigned char> encode_picture(const cv::Mat& picture,
                                          const std::filesystem::path& path) {
  return encode(lower_extension(path), picture, {}, path);
}

std::vector<unsigned char> encode_depth(const cv::Mat& depth, const std::filesystem::path& path) {
  CV_Assert(depth.type() == CV_32F);
  const std::string ext = lower_extension(path);
  if (ext == ".tiff" || ext == ".tif" || ext == ".exr") return encode(ext, depth, {}, path);
  if (ext == ".png" || ext == ".png16") {
    double max_depth = 0;
    cv::minMaxLoc(depth, nullptr, &max_depth);
    if (max_depth * png_depth_per_px > 65535.0) {
      throw Error(ErrorKind::usage, "depth reaches " + std::to_string(max_depth) +
                                        " px, beyond the 655.35 px a 16-bit PNG holds: use .tiff");
    }
    cv::Mat centi_px;
    depth.convertTo(centi_px, CV_16U, png_depth_per_px);  // rounds to the nearest 1/100 px
    return encode(".png", centi_px, {}, path);
  }
  throw Error(ErrorKind::usage,
              "depth file '" + path.string() +
                  "': use .tiff (32-bit float), .exr or .png16 (16-bit, 1/100 px)");
}

void write_scene_files(const Scene& scene, const SceneFiles& files) {
  struct Output {
    std::filesystem::path path;
    std::vector<unsigned char> bytes;
  };
  std::vector<Output> outputs;
  if (!files.image.empty())
    outputs.push_back({files.image, encode_picture(scene.image, files.image)});
  if (!files.depth.empty())
    outputs.push_back({files.depth, encode_depth(scene.depth, files.depth)});
  if (!files.mask.empty()) outputs.push_back({files.mask, encode_picture(scene.mask, files.mask)});

  // Checked before anything is written, so that no rename can fail half-way for these reasons.
  for (size_t i = 0; i < outputs.size(); ++i) {
    std::error_code ec;
    if (std::filesystem::is_directory(outputs[i].path, ec)) {
      throw Error(ErrorKind::usage, "output '" + outputs[i].path.string() + "' is a directory");
    }
    const auto normal = std::filesystem::absolute(outputs[i].path).lexically_normal();
    for (size_t j = 0; j < i; ++j) {
      if (normal == std::filesystem::absolute(outputs[j].path).lexically_normal()) {
        throw Error(ErrorKind::usage,
                    "two outputs name one file: '" + outputs[i].path.string() + "'");
      }
    }
  }

  std::vector<std::unique_ptr<StagedFile>> staged;
  for (const Output& output : outputs) {
    staged.push_back(std::make_unique<StagedFile>(
        output.path,
        std::string_view(reinterpret_cast<const char*>(output.bytes.data()), output.bytes.size())));
  }
  // Renames come last and rarely fail once every file has been written and synced.
  for (auto& file : staged) file->commit();
}

}  // namespace shadescan::synth
