// Frame validation and conversion with known bytes.
#include <gtest/gtest.h>
#include <linux/videodev2.h>

#include <opencv2/imgcodecs.hpp>

#include "base/error.hpp"
#include "capture/camera/frame_check.hpp"
#include "capture/camera/frame_convert.hpp"

namespace shadescan {
namespace {

TEST(FrameCheck, YuyvNeedsEveryLine) {
  std::vector<unsigned char> bytes(640 * 480 * 2, 128);
  EXPECT_FALSE(frame_defect(V4L2_PIX_FMT_YUYV, 640, 480, 1280, bytes));
  bytes.resize(640 * 480);
  const auto defect = frame_defect(V4L2_PIX_FMT_YUYV, 640, 480, 1280, bytes);
  ASSERT_TRUE(defect);
  EXPECT_EQ(*defect, "short frame: 307200 of 614400 bytes");
}

TEST(FrameCheck, GreyNeedsWidthTimesHeight) {
  const std::vector<unsigned char> bytes(320 * 240 - 1, 7);
  EXPECT_TRUE(frame_defect(V4L2_PIX_FMT_GREY, 320, 240, 320, bytes));
  const std::vector<unsigned char> full(320 * 240, 7);
  EXPECT_FALSE(frame_defect(V4L2_PIX_FMT_GREY, 320, 240, 320, full));
}

TEST(FrameCheck, MjpegNeedsSoiAndEoiAllowingZeroPadding) {
  std::vector<unsigned char> jpeg = {0xFF, 0xD8, 0x12, 0x34, 0xFF, 0xD9};
  EXPECT_FALSE(frame_defect(V4L2_PIX_FMT_MJPEG, 8, 8, 0, jpeg));
  jpeg.insert(jpeg.end(), 16, 0x00);  // padded by the camera
  EXPECT_FALSE(frame_defect(V4L2_PIX_FMT_MJPEG, 8, 8, 0, jpeg));
  jpeg[0] = 0x00;
  EXPECT_EQ(*frame_defect(V4L2_PIX_FMT_MJPEG, 8, 8, 0, jpeg), "MJPEG frame without SOI marker");
  const std::vector<unsigned char> cut = {0xFF, 0xD8, 0x12, 0x34, 0x56};
  EXPECT_EQ(*frame_defect(V4L2_PIX_FMT_MJPEG, 8, 8, 0, cut),
            "MJPEG frame without EOI marker (truncated)");
}

TEST(FrameConvert, YuyvGreyAndBgr24BecomeBgr) {
  RawFrame yuyv;
  yuyv.fourcc = V4L2_PIX_FMT_YUYV;
  yuyv.width = 4;
  yuyv.height = 2;
  yuyv.bytes_per_line = 8;
  yuyv.bytes.assign(16, 128);  // Y = 128, U = V = 128: mid grey
  const cv::Mat grey_from_yuyv = to_bgr(yuyv);
  ASSERT_EQ(grey_from_yuyv.type(), CV_8UC3);
  // BT.601 limited range: Y 128 -> (128 - 16) * 255 / 219 = 130.
  EXPECT_NEAR(grey_from_yuyv.at<cv::Vec3b>(1, 3)[1], 130, 1);

  RawFrame grey;
  grey.fourcc = V4L2_PIX_FMT_GREY;
  grey.width = 3;
  grey.height = 1;
  grey.bytes = {0, 100, 255};
  const cv::Mat bgr = to_bgr(grey);
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 1), cv::Vec3b(100, 100, 100));

  RawFrame rgb888;  // libcamera RGB888 = B,G,R in memory = V4L2 BGR24
  rgb888.fourcc = V4L2_PIX_FMT_BGR24;
  rgb888.width = 1;
  rgb888.height = 1;
  rgb888.bytes = {10, 20, 30};
  EXPECT_EQ(to_bgr(rgb888).at<cv::Vec3b>(0, 0), cv::Vec3b(10, 20, 30));
  rgb888.fourcc = V4L2_PIX_FMT_RGB24;  // libcamera BGR888 = R,G,B in memory
  EXPECT_EQ(to_bgr(rgb888).at<cv::Vec3b>(0, 0), cv::Vec3b(30, 20, 10));
}

TEST(FrameConvert, UndecodableMjpegIsBadInputNotACrash) {
  RawFrame mjpeg;
  mjpeg.fourcc = V4L2_PIX_FMT_MJPEG;
  mjpeg.width = 8;
  mjpeg.height = 8;
  mjpeg.bytes = {0xFF, 0xD8, 0xFF, 0xDA, 0x00, 0x02, 0x11, 0xFF, 0xD9};
  try {
    to_bgr(mjpeg);
    FAIL() << "decoded garbage";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::bad_input);
  }
}

// A 64x48 MJPEG frame in a stream of the given size.
RawFrame mjpeg_frame(int width, int height) {
  std::vector<unsigned char> jpeg;
  EXPECT_TRUE(cv::imencode(".jpg", cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 200, 30)), jpeg));
  RawFrame frame;
  frame.fourcc = V4L2_PIX_FMT_MJPEG;
  frame.width = width;
  frame.height = height;
  frame.bytes = jpeg;
  return frame;
}

// Issue 11: a 21 KB frame claiming 7000x7000 took the daemon from 88 MB to 738 MB. A frame whose
// own header differs from the negotiated size is refused before it is decompressed.
TEST(FrameConvert, MjpegOfAnotherSizeThanTheStreamIsRefused) {
  RawFrame frame = mjpeg_frame(64, 48);
  EXPECT_EQ(to_bgr(frame).size(), cv::Size(64, 48));
  frame.width = 32;  // the stream negotiated 32x24; the frame says 64x48
  frame.height = 24;
  try {
    to_bgr(frame);
    FAIL() << "decoded a frame of the wrong size";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::bad_input);
    EXPECT_NE(std::string(e.what()).find("64x48"), std::string::npos) << e.what();
  }
}

// Issue 11: all 39 damaged camera frames were published, half grey: libjpeg only warns.
TEST(FrameConvert, MjpegCutShortIsRefusedEvenWithAnEndMarker) {
  cv::Mat noise(120, 160, CV_8UC3);
  cv::randu(noise, cv::Scalar::all(0), cv::Scalar::all(255));
  std::vector<unsigned char> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", noise, jpeg));
  RawFrame frame;
  frame.fourcc = V4L2_PIX_FMT_MJPEG;
  frame.width = 160;
  frame.height = 120;
  frame.bytes.assign(jpeg.begin(), jpeg.begin() + static_cast<long>(jpeg.size() * 2 / 3));
  frame.bytes.push_back(0xFF);
  frame.bytes.push_back(0xD9);
  EXPECT_FALSE(frame_defect(frame.fourcc, 160, 120, 0, frame.bytes));  // looks whole
  EXPECT_THROW(to_bgr(frame), Error);
}

// Found by fuzzing (tests/fuzz/crashes/frame_raw): steps below a row, negative steps (which
// wrapped the size check) and NV12 of odd size passed frame_defect, and OpenCV then threw,
// asserted or read past the buffer.
TEST(FrameCheck, StepsBelowARowAndOddNv12AreDefects) {
  const std::vector<unsigned char> bytes(64 * 64 * 3, 9);
  EXPECT_TRUE(frame_defect(V4L2_PIX_FMT_GREY, 64, 64, -1, std::span(bytes).first(1)));
  EXPECT_TRUE(frame_defect(V4L2_PIX_FMT_GREY, 64, 64, -1, bytes));
  EXPECT_TRUE(frame_defect(V4L2_PIX_FMT_YUYV, 32, 2, 16, bytes));
  EXPECT_TRUE(frame_defect(V4L2_PIX_FMT_GREY, 32, 2, 8, bytes));
  EXPECT_TRUE(frame_defect(V4L2_PIX_FMT_NV12, 32, 11, 0, bytes));
  EXPECT_TRUE(frame_defect(V4L2_PIX_FMT_NV12, 31, 12, 0, bytes));
  EXPECT_FALSE(frame_defect(V4L2_PIX_FMT_NV12, 32, 12, 0, bytes));
  EXPECT_FALSE(frame_defect(V4L2_PIX_FMT_GREY, 32, 2, 40, bytes));  // padded rows are fine
}

TEST(FrameConvert, FramesOpenCvWouldRefuseAreBadInput) {
  RawFrame frame;
  frame.fourcc = V4L2_PIX_FMT_NV12;
  frame.width = 31;
  frame.height = 12;
  frame.bytes.assign(31 * 18, 7);
  EXPECT_THROW(to_bgr(frame), Error);
  frame.fourcc = V4L2_PIX_FMT_GREY;
  frame.width = 64;
  frame.height = 64;
  frame.bytes_per_line = -1;
  frame.bytes.assign(1, 0);
  EXPECT_THROW(to_bgr(frame), Error);
}

// Found by the fuzz smoke: a stream claiming 60000x60000 decoded its frames in full (11 GB).
TEST(FrameConvert, MjpegStreamBeyondAnyCameraIsRefusedBeforeDecoding) {
  const RawFrame frame = mjpeg_frame(9000, 9000);
  try {
    to_bgr(frame);
    FAIL() << "decoded a 9000x9000 stream's frame";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("larger than any camera"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace shadescan
