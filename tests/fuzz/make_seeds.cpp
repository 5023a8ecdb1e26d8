// Writes the seed corpora of the fuzz targets into corpus/<target>/ (run once; the output is
// checked in): small images, masks, camera frames, models and block images. The TOML seeds of
// the config target are hand-written files, not made here.
//   cmake --build build-fuzz --target make_fuzz_seeds && build-fuzz/tests/fuzz/make_fuzz_seeds
//   tests/fuzz/corpus
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "io/model.hpp"
#include "io/model_files.hpp"
#include "pipeline/modes.hpp"
#include "pipeline/reconstruct.hpp"

namespace fs = std::filesystem;
using Bytes = std::vector<unsigned char>;

namespace {

fs::path root;

void put(const std::string& target, const std::string& name, const Bytes& bytes) {
  const fs::path dir = root / target;
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

Bytes encode(const std::string& ext, const cv::Mat& image, const std::vector<int>& params = {}) {
  Bytes out;
  if (!cv::imencode(ext, image, out, params)) throw std::runtime_error("imencode " + ext);
  return out;
}

Bytes cat(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// A shaded disc on a white backdrop, the kind of picture the kiosk takes.
cv::Mat scene(int w, int h) {
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(245, 245, 245));
  const cv::Point c(w / 2, h / 2);
  const int r = std::min(w, h) / 3;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double dx = (x - c.x) / double(r), dy = (y - c.y) / double(r);
      const double d2 = dx * dx + dy * dy;
      if (d2 < 1) {
        const double shade = std::sqrt(1 - d2);
        img.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(40 + 120 * shade),
                                            cv::saturate_cast<uchar>(60 + 150 * shade),
                                            cv::saturate_cast<uchar>(90 + 160 * shade));
      }
    }
  return img;
}

// The JPEG without its DHT segments, as UVC cameras send MJPEG frames.
Bytes strip_dht(const Bytes& jpeg) {
  Bytes out(jpeg.begin(), jpeg.begin() + 2);
  std::size_t at = 2;
  while (at + 4 <= jpeg.size() && jpeg[at] == 0xFF) {
    const unsigned char marker = jpeg[at + 1];
    if (marker == 0xDA) break;
    const std::size_t len = 2 + ((std::size_t{jpeg[at + 2]} << 8) | jpeg[at + 3]);
    if (marker != 0xC4) out.insert(out.end(), jpeg.begin() + at, jpeg.begin() + at + len);
    at += len;
  }
  out.insert(out.end(), jpeg.begin() + at, jpeg.end());
  return out;
}

Bytes le16(int v) {
  return {static_cast<unsigned char>(v & 0xFF), static_cast<unsigned char>((v >> 8) & 0xFF)};
}

Bytes raw_frame(int format, int w, int h, int stride, const Bytes& pixels) {
  Bytes b{static_cast<unsigned char>(format)};
  b = cat(b, le16(w));
  b = cat(b, le16(h));
  b = cat(b, le16(stride));
  return cat(b, pixels);
}

Bytes mat_bytes(const cv::Mat& m, int stride) {
  Bytes out;
  for (int y = 0; y < m.rows; ++y) {
    const auto* row = m.ptr<unsigned char>(y);
    const std::size_t n = m.cols * m.elemSize();
    out.insert(out.end(), row, row + n);
    out.resize(out.size() + (stride - n), 0);
  }
  return out;
}

// YUYV of a BGR image (BT.601, limited range), two pixels per four bytes.
cv::Mat to_yuyv(const cv::Mat& bgr) {
  cv::Mat yuv;
  cv::cvtColor(bgr, yuv, cv::COLOR_BGR2YUV);
  cv::Mat out(bgr.rows, bgr.cols, CV_8UC2);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; x += 2) {
      const cv::Vec3b a = yuv.at<cv::Vec3b>(y, x), b = yuv.at<cv::Vec3b>(y, x + 1);
      out.at<cv::Vec2b>(y, x) = cv::Vec2b(a[0], static_cast<uchar>((a[1] + b[1]) / 2));
      out.at<cv::Vec2b>(y, x + 1) = cv::Vec2b(b[0], static_cast<uchar>((a[2] + b[2]) / 2));
    }
  return out;
}

Bytes read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_fuzz_seeds CORPUS_DIR\n");
    return 2;
  }
  root = argv[1];
  const cv::Mat img = scene(32, 24);
  cv::Mat grey, rgba, img16;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(img, rgba, cv::COLOR_BGR2BGRA);
  img.convertTo(img16, CV_16UC3, 257);

  // image_decode: every format and flavour the decoders take, plus two refused by name.
  const Bytes jpeg = encode(".jpg", img, {cv::IMWRITE_JPEG_QUALITY, 80});
  put("image_decode", "rgb.png", encode(".png", img));
  put("image_decode", "grey.png", encode(".png", grey));
  put("image_decode", "rgba.png", encode(".png", rgba));
  put("image_decode", "rgb16.png", encode(".png", img16));
  put("image_decode", "baseline.jpg", jpeg);
  put("image_decode", "progressive.jpg",
      encode(".jpg", img, {cv::IMWRITE_JPEG_PROGRESSIVE, 1, cv::IMWRITE_JPEG_QUALITY, 70}));
  put("image_decode", "grey.jpg", encode(".jpg", grey));
  put("image_decode", "restart.jpg", encode(".jpg", img, {cv::IMWRITE_JPEG_RST_INTERVAL, 2}));
  put("image_decode", "truncated-eoi.jpg",
      cat(Bytes(jpeg.begin(), jpeg.begin() + static_cast<long>(jpeg.size() * 3 / 4)),
          {0xFF, 0xD9}));
  put("image_decode", "lossy.webp", encode(".webp", img, {cv::IMWRITE_WEBP_QUALITY, 80}));
  put("image_decode", "lossless.webp", encode(".webp", img, {cv::IMWRITE_WEBP_QUALITY, 101}));
  put("image_decode", "alpha.webp", encode(".webp", rgba, {cv::IMWRITE_WEBP_QUALITY, 101}));
  put("image_decode", "refused.bmp", {'B', 'M', 0, 0, 0, 0});
  put("image_decode", "refused.gif", {'G', 'I', 'F', '8', '9', 'a'});

  // mask: binary masks in each format.
  cv::Mat mask(24, 32, CV_8UC1, cv::Scalar(0));
  cv::circle(mask, {16, 12}, 8, cv::Scalar(255), cv::FILLED);
  cv::circle(mask, {16, 12}, 3, cv::Scalar(0), cv::FILLED);
  put("mask", "ring.png", encode(".png", mask));
  put("mask", "ring.jpg", encode(".jpg", mask));
  put("mask", "ring.webp", encode(".webp", mask, {cv::IMWRITE_WEBP_QUALITY, 101}));
  cv::Mat mask_rgb;
  cv::cvtColor(mask, mask_rgb, cv::COLOR_GRAY2BGR);
  put("mask", "ring-rgb.png", encode(".png", mask_rgb));
  cv::Mat two_rings(48, 64, CV_8UC1, cv::Scalar(255));
  cv::circle(two_rings, {20, 24}, 12, cv::Scalar(0), 3);
  cv::rectangle(two_rings, {40, 10}, {60, 40}, cv::Scalar(0), cv::FILLED);
  put("mask", "inverted.png", encode(".png", two_rings));

  // frame_mjpeg: flag byte, [width, height], frame.
  const cv::Mat frame_img = scene(64, 48);
  const Bytes mjpeg = encode(".jpg", frame_img, {cv::IMWRITE_JPEG_QUALITY, 60});
  put("frame_mjpeg", "uvc-no-dht", cat({0}, strip_dht(mjpeg)));
  put("frame_mjpeg", "with-dht", cat({0}, mjpeg));
  put("frame_mjpeg", "jpeg-fourcc", cat({2}, strip_dht(mjpeg)));
  put("frame_mjpeg", "zero-padded", cat(cat({0}, strip_dht(mjpeg)), Bytes(64, 0)));
  put("frame_mjpeg", "size-mismatch", cat(cat(cat({1}, le16(640)), le16(480)), strip_dht(mjpeg)));
  put("frame_mjpeg", "cut-off", cat({0}, Bytes(mjpeg.begin(), mjpeg.begin() + 300)));

  // frame_raw: format byte, width, height, bytes_per_line, pixels.
  const cv::Mat yuyv = to_yuyv(frame_img(cv::Rect(0, 0, 32, 24)));
  const cv::Mat small = frame_img(cv::Rect(0, 0, 32, 24));
  cv::Mat small_grey, nv12, rgb;
  cv::cvtColor(small, small_grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(small, nv12, cv::COLOR_BGR2YUV_I420);  // the size of NV12; the layout is close
  cv::cvtColor(small, rgb, cv::COLOR_BGR2RGB);
  put("frame_raw", "yuyv", raw_frame(0, 32, 24, 64, mat_bytes(yuyv, 64)));
  put("frame_raw", "yuyv-stride", raw_frame(1, 32, 24, 80, mat_bytes(yuyv, 80)));
  put("frame_raw", "yuyv-no-stride", raw_frame(2, 32, 24, 0, mat_bytes(yuyv, 64)));
  put("frame_raw", "grey", raw_frame(4, 32, 24, 32, mat_bytes(small_grey, 32)));
  put("frame_raw", "nv12", raw_frame(5, 32, 24, 32, mat_bytes(nv12, 32)));
  put("frame_raw", "bgr24", raw_frame(6, 32, 24, 96, mat_bytes(small, 96)));
  put("frame_raw", "rgb24", raw_frame(7, 32, 24, 0, mat_bytes(rgb, 96)));

  // model_read: selector byte (format index + 4 * view), then a model of a reconstructed disc.
  {
    shadescan::Params params;
    params.grid_step = 6;
    const cv::Mat model_img = scene(40, 30);
    const shadescan::Reconstruction r = shadescan::reconstruct(model_img, params);
    const shadescan::Model model = shadescan::build_model(r);
    const fs::path tmp = fs::temp_directory_path() / "shadescan-make-seeds";
    fs::create_directories(tmp);
    const char* formats[4] = {"om", "ply", "obj", "stl"};
    for (int f = 0; f < 4; ++f) {
      const auto files = shadescan::write_model(model, tmp, "disc", formats[f], model_img);
      for (int view = 0; view < 3; view += (f == 0 ? 1 : 3))
        put("model_read", std::string("disc-view") + std::to_string(view) + "." + formats[f],
            cat({static_cast<unsigned char>(f + 4 * view)}, read_all(files.front())));
    }
    fs::remove_all(tmp);
  }

  // reconstruct: flag, mode, then a block image (grid w, h, scale, BGR cells) or an image file.
  const auto& modes = shadescan::modes();
  const auto block = [](int gw, int gh, int scale, const std::vector<std::string>& rows) {
    Bytes b{static_cast<unsigned char>(gw - 1), static_cast<unsigned char>(gh - 1),
            static_cast<unsigned char>(scale - 1)};
    for (const std::string& row : rows)
      for (const char c : row) {
        const unsigned char v = c == '#' ? 40 : c == '+' ? 120 : c == 'r' ? 60 : 250;
        const unsigned char red = c == 'r' ? 200 : v;
        b.insert(b.end(), {v, v, red});
      }
    return b;
  };
  const Bytes disc = block(8, 8, 6,
                           {"........", "..####..", ".##++##.", ".#++++#.", ".#++rr#.", ".##++##.",
                            "..####..", "........"});
  const Bytes speck =
      block(16, 16, 4,
            {"................", "................", "................", "................",
             "................", "................", "................", ".......#........"});
  const Bytes pinched = block(8, 8, 6,
                              {"........", ".##.....", ".##.....", "...##...", "...##...",
                               ".....++.", ".....++.", "........"});
  const Bytes ring = block(8, 8, 6,
                           {"........", ".######.", ".#....#.", ".#....#.", ".#....#.", ".#....#.",
                            ".######.", "........"});
  const Bytes two = block(8, 4, 6, {"........", ".##..++.", ".##..++.", "........"});
  for (std::size_t m = 0; m < modes.size(); ++m) {
    const auto mode = static_cast<unsigned char>(m);
    put("reconstruct", "disc-" + modes[m].name, cat({0, mode}, disc));
  }
  put("reconstruct", "speck", cat({0, 0}, speck));
  put("reconstruct", "pinched", cat({0, 0}, pinched));
  put("reconstruct", "ring-masked", cat({2, 0, 128}, ring));
  put("reconstruct", "two-objects", cat({0, 1}, two));
  put("reconstruct", "decoded.png", cat({1, 0}, encode(".png", scene(48, 36))));
  put("reconstruct", "decoded.jpg", cat({1, 2}, encode(".jpg", scene(48, 36))));
  put("reconstruct", "decoded-masked.webp",
      cat({3, 0, 200}, encode(".webp", scene(40, 30), {cv::IMWRITE_WEBP_QUALITY, 90})));
  return 0;
}
