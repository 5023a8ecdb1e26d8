// UVC-style MJPEG (no DHT) gets the standard tables and then decodes exactly like the original.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "capture/camera/jpeg_huffman.hpp"

namespace shadescan {
namespace {

std::vector<unsigned char> encode_test_jpeg() {
  cv::Mat image(120, 160, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));  // every code length gets used
  cv::circle(image, {80, 60}, 40, cv::Scalar(30, 200, 90), cv::FILLED);
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 85});
  return jpeg;
}

// Removes DHT segments the way a UVC camera omits them.
std::vector<unsigned char> strip_dht(const std::vector<unsigned char>& jpeg) {
  std::vector<unsigned char> out(jpeg.begin(), jpeg.begin() + 2);
  std::size_t at = 2;
  while (jpeg[at + 1] != 0xDA) {
    const std::size_t length = (std::size_t{jpeg[at + 2]} << 8) | jpeg[at + 3];
    if (jpeg[at + 1] != 0xC4)
      out.insert(out.end(), jpeg.begin() + at, jpeg.begin() + at + 2 + length);
    at += 2 + length;
  }
  out.insert(out.end(), jpeg.begin() + at, jpeg.end());
  return out;
}

TEST(JpegHuffman, DetectsTablesAndTheirAbsence) {
  const auto jpeg = encode_test_jpeg();
  EXPECT_TRUE(has_huffman_tables(jpeg));
  EXPECT_FALSE(has_huffman_tables(strip_dht(jpeg)));
}

TEST(JpegHuffman, StandardTablesRestoreTheExactPicture) {
  // libjpeg encodes with the T.81 Annex K tables unless told to optimise, so re-inserting the
  // standard tables must reproduce the original decode bit for bit.
  const auto jpeg = encode_test_jpeg();
  const auto stripped = strip_dht(jpeg);
  ASSERT_LT(stripped.size(), jpeg.size());
  const auto restored = with_standard_huffman_tables(stripped);
  EXPECT_EQ(restored.size(), stripped.size() + 420);
  EXPECT_TRUE(has_huffman_tables(restored));
  const cv::Mat original = cv::imdecode(jpeg, cv::IMREAD_COLOR);
  const cv::Mat decoded = cv::imdecode(restored, cv::IMREAD_COLOR);
  ASSERT_FALSE(decoded.empty());
  EXPECT_EQ(cv::norm(original, decoded, cv::NORM_INF), 0.0);
}

TEST(JpegHuffman, FramesWithTablesOrGarbageAreLeftAlone) {
  const auto jpeg = encode_test_jpeg();
  EXPECT_EQ(with_standard_huffman_tables(jpeg), jpeg);
  const std::vector<unsigned char> garbage = {0x00, 0x11, 0x22, 0x33, 0x44};
  EXPECT_EQ(with_standard_huffman_tables(garbage), garbage);
  const std::vector<unsigned char> truncated = {0xFF, 0xD8, 0xFF, 0xE0, 0x00};
  EXPECT_EQ(with_standard_huffman_tables(truncated), truncated);
}

}  // namespace
}  // namespace shadescan
