#include "fake_frames.hpp"

#include <linux/videodev2.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace shadescan::fakev4l2 {
namespace {

std::vector<cv::Mat> load_pictures(const std::string& frames_dir) {
  std::vector<cv::Mat> pictures;
  if (!frames_dir.empty()) {
    std::vector<std::filesystem::path> names;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(frames_dir, ec)) {
      if (entry.is_regular_file()) names.push_back(entry.path());
    }
    std::sort(names.begin(), names.end());
    for (const auto& name : names) {
      cv::Mat picture = cv::imread(name.string(), cv::IMREAD_COLOR);
      if (!picture.empty()) pictures.push_back(picture);
    }
    if (pictures.empty()) {
      std::fprintf(stderr, "fakev4l2: no readable image in %s, using a test pattern\n",
                   frames_dir.c_str());
    }
  }
  if (pictures.empty()) {
    // A lit disc moving across a dark background: something a reconstruction can find.
    for (int i = 0; i < 8; ++i) {
      cv::Mat picture(480, 640, CV_8UC3, cv::Scalar(20, 20, 20));
      cv::circle(picture, cv::Point(220 + 25 * i, 240), 140, cv::Scalar(60, 160, 220), cv::FILLED,
                 cv::LINE_AA);
      cv::circle(picture, cv::Point(190 + 25 * i, 200), 60, cv::Scalar(160, 230, 250), cv::FILLED,
                 cv::LINE_AA);
      pictures.push_back(picture);
    }
  }
  return pictures;
}

// YUYV from OpenCV's own BT.601 I420 conversion, so that OpenCV's YUY2 decoder is its inverse.
Payload encode_yuyv(const cv::Mat& bgr) {
  cv::Mat i420;
  cv::cvtColor(bgr, i420, cv::COLOR_BGR2YUV_I420);
  const int w = bgr.cols;
  const int h = bgr.rows;
  const unsigned char* y_plane = i420.ptr<unsigned char>(0);
  const unsigned char* u_plane = y_plane + w * h;
  const unsigned char* v_plane = u_plane + (w / 2) * (h / 2);
  Payload out(static_cast<std::size_t>(w) * h * 2);
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; col += 2) {
      const std::size_t at = (static_cast<std::size_t>(row) * w + col) * 2;
      const std::size_t chroma = static_cast<std::size_t>(row / 2) * (w / 2) + col / 2;
      out[at + 0] = y_plane[row * w + col];
      out[at + 1] = u_plane[chroma];
      out[at + 2] = y_plane[row * w + col + 1];
      out[at + 3] = v_plane[chroma];
    }
  }
  return out;
}

// Drops every DHT (FFC4) segment before the scan, as UVC cameras omit them.
Payload strip_dht(const Payload& jpeg) {
  Payload out(jpeg.begin(), jpeg.begin() + 2);
  std::size_t at = 2;
  while (at + 4 <= jpeg.size() && jpeg[at] == 0xFF) {
    const unsigned char marker = jpeg[at + 1];
    const std::size_t length = (static_cast<std::size_t>(jpeg[at + 2]) << 8) | jpeg[at + 3];
    if (marker == 0xDA) break;  // start of scan: the rest is entropy-coded data
    if (marker != 0xC4) out.insert(out.end(), jpeg.begin() + at, jpeg.begin() + at + 2 + length);
    at += 2 + length;
  }
  out.insert(out.end(), jpeg.begin() + at, jpeg.end());
  return out;
}

Payload encode(const cv::Mat& bgr, std::uint32_t fourcc, bool keep_dht) {
  switch (fourcc) {
    case V4L2_PIX_FMT_YUYV:
      return encode_yuyv(bgr);
    case V4L2_PIX_FMT_GREY: {
      cv::Mat grey;
      cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
      return Payload(grey.datastart, grey.dataend);
    }
    default: {
      Payload jpeg;
      cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
      return keep_dht ? jpeg : strip_dht(jpeg);
    }
  }
}

}  // namespace

std::vector<Payload> encode_frames(const std::string& frames_dir, std::uint32_t fourcc, int width,
                                   int height, bool keep_dht) {
  std::vector<Payload> payloads;
  for (const cv::Mat& picture : load_pictures(frames_dir)) {
    cv::Mat scaled;
    cv::resize(picture, scaled, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    payloads.push_back(encode(scaled, fourcc, keep_dht));
  }
  return payloads;
}

std::uint32_t bytes_per_line(std::uint32_t fourcc, int width) {
  switch (fourcc) {
    case V4L2_PIX_FMT_YUYV:
      return static_cast<std::uint32_t>(width) * 2;
    case V4L2_PIX_FMT_GREY:
      return static_cast<std::uint32_t>(width);
    default:
      return 0;  // compressed
  }
}

std::uint32_t size_image(std::uint32_t fourcc, int width, int height) {
  // uvcvideo reports the camera's maximum frame size for MJPEG; w*h*2 is what cheap cameras say.
  if (fourcc == V4L2_PIX_FMT_GREY) return static_cast<std::uint32_t>(width) * height;
  return static_cast<std::uint32_t>(width) * height * 2;
}

}  // namespace shadescan::fakev4l2
