// Safe image decoding: header parsers on bytes from real encoders, the size bound applied before
// decoding, truncation, non-images and non-regular files refused with bad_input.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include <zlib.h>

#include "base/error.hpp"
#include "io/image_decode.hpp"
#include "io/png_file.hpp"
#include "support/error_kind.hpp"

namespace shadescan {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<unsigned char>;

constexpr std::int64_t limit = 50'000'000;

// A width and height that differ and are not multiples of 8, so a swapped or rounded field shows.
constexpr int W = 37;
constexpr int H = 23;

// With `type` CV_8UC4 the result is translucent.
cv::Mat gradient(int type = CV_8UC3) {
  cv::Mat m(H, W, CV_8UC3);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) m.at<cv::Vec3b>(y, x) = cv::Vec3b(x * 6, y * 10, 200);
  if (type == CV_8UC3) return m;
  cv::Mat out;
  cv::cvtColor(m, out, cv::COLOR_BGR2BGRA);
  out.forEach<cv::Vec4b>(
      [](cv::Vec4b& p, const int*) { p[3] = 128; });  // real alpha, kept by codecs
  return out;
}

Bytes encode(const std::string& ext, const cv::Mat& m, const std::vector<int>& params = {}) {
  Bytes b;
  EXPECT_TRUE(cv::imencode(ext, m, b, params)) << ext;
  return b;
}

void expect_header(const Bytes& b, const std::string& format, int w, int h) {
  const ImageHeader hd = read_image_header(b);
  EXPECT_EQ(hd.format, format);
  EXPECT_EQ(hd.width, w);
  EXPECT_EQ(hd.height, h);
}

void put_be16(Bytes& b, unsigned v) {
  b.push_back(static_cast<unsigned char>(v >> 8));
  b.push_back(static_cast<unsigned char>(v));
}
void put_be32(Bytes& b, unsigned v) {
  put_be16(b, v >> 16);
  put_be16(b, v & 0xFFFF);
}

class ImageFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "shadescan-image-io-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir = tmpl;
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path write(const std::string& name, const Bytes& b) {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary)
        .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    return p;
  }
  fs::path dir;
};

TEST(ImageHeader, PngFromEncoder) { expect_header(encode(".png", gradient()), "png", W, H); }

TEST(ImageHeader, JpegBaselineAndProgressive) {
  expect_header(encode(".jpg", gradient()), "jpeg", W, H);
  // Progressive JPEG puts its size in SOF2 after the DHT/DQT segments of the first scan set.
  expect_header(encode(".jpg", gradient(), {cv::IMWRITE_JPEG_PROGRESSIVE, 1}), "jpeg", W, H);
}

TEST(ImageHeader, WebpLossyLosslessExtended) {
  expect_header(encode(".webp", gradient(), {cv::IMWRITE_WEBP_QUALITY, 80}), "webp", W, H);
  // Quality above 100 selects lossless (VP8L); lossy with alpha writes VP8X (libwebp).
  expect_header(encode(".webp", gradient(), {cv::IMWRITE_WEBP_QUALITY, 101}), "webp", W, H);
  expect_header(encode(".webp", gradient(CV_8UC4), {cv::IMWRITE_WEBP_QUALITY, 80}), "webp", W, H);
}

// Issue 10: only what the codec libraries read safely; the rest is refused by name.
TEST(ImageHeader, OtherFormatsRefusedByName) {
  for (const auto& [ext, name] : std::vector<std::pair<std::string, std::string>>{
           {".bmp", "BMP"}, {".ppm", "PNM"}, {".pgm", "PNM"}, {".tiff", "TIFF"}}) {
    std::string msg;
    const cv::Mat picture = ext == ".pgm" ? cv::Mat(H, W, CV_8UC1, cv::Scalar(9)) : gradient();
    const Bytes bytes = encode(ext, picture);
    EXPECT_EQ(test::thrown_kind([&] { decode_image(bytes, limit); }, &msg), ErrorKind::bad_input)
        << ext;
    EXPECT_NE(msg.find("unsupported image format: " + name), std::string::npos) << msg;
  }
}

TEST(ImageHeader, NonImagesAreBadInput) {
  const std::string text = "hello, this is not an image\n";
  std::mt19937 rng(7);
  Bytes noise(4096);
  for (auto& c : noise) c = static_cast<unsigned char>(rng());
  noise[0] = 0x13;  // keep the noise from starting with a real signature by chance
  for (const Bytes& b : {Bytes{}, Bytes(text.begin(), text.end()), Bytes(1000, 0), noise}) {
    std::string msg;
    EXPECT_EQ(test::thrown_kind([&] { read_image_header(b); }, &msg), ErrorKind::bad_input);
    EXPECT_NE(msg.find("not an image"), std::string::npos) << msg;
  }
}

TEST(ImageHeader, SignatureWithCutHeaderIsBadInput) {
  const Bytes png = encode(".png", gradient());
  const Bytes jpg = encode(".jpg", gradient());
  for (const Bytes& whole : {png, jpg}) {
    const Bytes head(whole.begin(), whole.begin() + 10);
    EXPECT_EQ(test::thrown_kind([&] { read_image_header(head); }), ErrorKind::bad_input);
  }
}

// A valid signature and IHDR claiming 10000 x 6000, with no pixel data behind it: if anything
// tried to decode it, the error would be about the missing data, not about the size.
Bytes huge_png_header() {
  Bytes b = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  put_be32(b, 13);
  for (char c : std::string("IHDR")) b.push_back(static_cast<unsigned char>(c));
  put_be32(b, 10000);
  put_be32(b, 6000);
  for (unsigned char c : {8, 2, 0, 0, 0}) b.push_back(c);  // 8-bit RGB
  // libpng checks the CRC of IHDR, over the chunk type and data.
  put_be32(b, static_cast<unsigned>(::crc32(0, b.data() + 12, 17)));
  return b;
}

TEST(DecodeImage, SixtyMegapixelsRefusedFromTheHeader) {
  const Bytes b = huge_png_header();
  expect_header(b, "png", 10000, 6000);
  std::string msg;
  EXPECT_EQ(test::thrown_kind([&] { decode_image(b, limit); }, &msg), ErrorKind::bad_input);
  EXPECT_NE(msg.find("10000x6000"), std::string::npos) << msg;
  EXPECT_NE(msg.find("60000000"), std::string::npos) << msg;
  EXPECT_NE(msg.find("50000000"), std::string::npos) << msg;
}

TEST(DecodeImage, LimitIsInclusive) {
  const Bytes b = encode(".png", gradient());
  EXPECT_EQ(decode_image(b, W * H).size(), cv::Size(W, H));
  EXPECT_EQ(test::thrown_kind([&] { decode_image(b, W * H - 1); }), ErrorKind::bad_input);
}

// Large enough that half the file ends in the pixel data, not in the header's tables.
cv::Mat noisy(int w = 320, int h = 240) {
  cv::Mat m(h, w, CV_8UC3);
  cv::randu(m, cv::Scalar::all(0), cv::Scalar::all(255));
  return m;
}

TEST(DecodeImage, TruncatedFilesRefused) {
  for (const std::string ext : {".png", ".jpg", ".webp"}) {
    const Bytes whole = encode(ext, noisy());
    ASSERT_EQ(decode_image(whole, limit).size(), cv::Size(320, 240)) << ext;
    const Bytes half(whole.begin(), whole.begin() + static_cast<long>(whole.size() / 2));
    std::string msg;
    EXPECT_EQ(test::thrown_kind([&] { decode_image(half, limit); }, &msg), ErrorKind::bad_input)
        << ext;
    EXPECT_NE(msg.find("truncated"), std::string::npos) << ext << ": " << msg;
  }
}

// Issue 11: a truncated JPEG with FF D9 appended decoded half grey and was published; a
// progressive JPEG that repeats a scan cost a minute of CPU. libjpeg only warns about both.
TEST(DecodeImage, JpegWarningsFailTheDecode) {
  const Bytes whole = encode(".jpg", noisy());
  Bytes cut(whole.begin(), whole.begin() + static_cast<long>(whole.size() / 2));
  cut.push_back(0xFF);
  cut.push_back(0xD9);
  std::string msg;
  EXPECT_EQ(test::thrown_kind([&] { decode_image(cut, limit); }, &msg), ErrorKind::bad_input);
  EXPECT_NE(msg.find("jpeg"), std::string::npos) << msg;
}

// The smallest AC scan of a progressive JPEG, repeated until the file has over 500 scans.
TEST(DecodeImage, ProgressiveJpegWithRepeatedScansRefused) {
  const Bytes good = encode(".jpg", noisy(64, 48), {cv::IMWRITE_JPEG_PROGRESSIVE, 1});
  ASSERT_EQ(decode_image(good, limit).size(), cv::Size(64, 48));
  // Find the last SOS segment; its scan runs up to the EOI at the end.
  std::size_t last_sos = 0;
  for (std::size_t i = 2; i + 1 < good.size(); ++i)
    if (good[i] == 0xFF && good[i + 1] == 0xDA) last_sos = i;
  ASSERT_GT(last_sos, 0u);
  const Bytes scan(good.begin() + static_cast<long>(last_sos), good.end() - 2);
  Bytes bomb(good.begin(), good.end() - 2);
  for (int i = 0; i < 600; ++i) bomb.insert(bomb.end(), scan.begin(), scan.end());
  bomb.push_back(0xFF);
  bomb.push_back(0xD9);
  std::string msg;
  EXPECT_EQ(test::thrown_kind([&] { decode_image(bomb, limit); }, &msg), ErrorKind::bad_input);
  EXPECT_NE(msg.find("jpeg"), std::string::npos) << msg;
}

TEST(DecodeImage, PngMissingOnlyIendRefused) {
  Bytes b = encode(".png", gradient());
  b.resize(b.size() - 12);  // IEND is the last 12 bytes: every data chunk is still complete
  std::string msg;
  EXPECT_EQ(test::thrown_kind([&] { decode_image(b, limit); }, &msg), ErrorKind::bad_input);
  EXPECT_NE(msg.find("IEND"), std::string::npos) << msg;
}

TEST(DecodeImage, JpegWithZeroPaddingAccepted) {
  Bytes b = encode(".jpg", gradient());
  b.resize(b.size() + 64, 0);
  EXPECT_EQ(decode_image(b, limit).size(), cv::Size(W, H));
}

TEST(DecodeImage, SixteenBitPngBecomesEightBitBgr) {
  cv::Mat m(H, W, CV_16UC3, cv::Scalar(0x1000, 0x8000, 0xFFFF));
  const cv::Mat out = decode_image(encode(".png", m), limit);
  ASSERT_EQ(out.type(), CV_8UC3);
  const cv::Vec3b p = out.at<cv::Vec3b>(3, 4);
  EXPECT_EQ(p, cv::Vec3b(0x10, 0x80, 0xFF));
}

TEST(DecodeImage, GreyAndBgraPngBecomeBgr) {
  const cv::Mat grey(H, W, CV_8UC1, cv::Scalar(77));
  const cv::Mat g = decode_image(encode(".png", grey), limit);
  ASSERT_EQ(g.type(), CV_8UC3);
  EXPECT_EQ(g.at<cv::Vec3b>(10, 10), cv::Vec3b(77, 77, 77));

  const cv::Mat bgra(H, W, CV_8UC4, cv::Scalar(10, 20, 30, 128));
  const cv::Mat c = decode_image(encode(".png", bgra), limit);
  ASSERT_EQ(c.type(), CV_8UC3);
  EXPECT_EQ(c.at<cv::Vec3b>(10, 10), cv::Vec3b(10, 20, 30));
}

TEST(DecodeImage, PngPixelsRoundTrip) {
  const cv::Mat in = gradient();
  const cv::Mat out = decode_image(encode(".png", in), limit);
  EXPECT_EQ(cv::norm(in, out, cv::NORM_INF), 0.0);
}

// Both efforts of the project's own encoder are lossless, grey, BGR and BGRA alike (the fast one
// writes the daemon's previews).
TEST(EncodePng, BothEffortsRoundTripThePixels) {
  cv::Mat grey;
  cv::cvtColor(gradient(), grey, cv::COLOR_BGR2GRAY);
  for (const cv::Mat& in : {gradient(), gradient(CV_8UC4), grey}) {
    for (const PngEffort effort : {PngEffort::small, PngEffort::fast}) {
      const std::string png = encode_png(in, effort);
      const cv::Mat out = cv::imdecode(
          cv::Mat(1, static_cast<int>(png.size()), CV_8U, const_cast<char*>(png.data())),
          cv::IMREAD_UNCHANGED);
      ASSERT_EQ(out.type(), in.type());
      EXPECT_EQ(cv::norm(in, out, cv::NORM_INF), 0.0) << in.channels();
    }
  }
}

TEST_F(ImageFile, LoadImageReadsAFile) {
  const fs::path p = write("a.png", encode(".png", gradient()));
  const cv::Mat m = load_image(p, limit);
  EXPECT_EQ(m.size(), cv::Size(W, H));
  EXPECT_EQ(m.type(), CV_8UC3);
}

TEST_F(ImageFile, BadFilesAreBadInputNamingThePath) {
  const std::string text = "just some text\n";
  const std::vector<fs::path> bad = {
      write("empty.png", {}),
      write("text.png", Bytes(text.begin(), text.end())),
      write("zeros.png", Bytes(512, 0)),
      write("half.png",
            [] {
              Bytes b = encode(".png", gradient());
              b.resize(b.size() / 2);
              return b;
            }()),
      dir / "missing.png",
      dir,  // a directory
  };
  for (const fs::path& p : bad) {
    std::string msg;
    EXPECT_EQ(test::thrown_kind([&] { load_image(p, limit); }, &msg), ErrorKind::bad_input) << p;
    EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
  }
}

TEST_F(ImageFile, FifoRefusedWithoutBlocking) {
  const fs::path p = dir / "frame.png";
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  std::string msg;
  EXPECT_EQ(test::thrown_kind([&] { load_image(p, limit); }, &msg), ErrorKind::bad_input);
  EXPECT_NE(msg.find("fifo"), std::string::npos) << msg;
}

TEST_F(ImageFile, DeviceRefused) {
  std::string msg;
  EXPECT_EQ(test::thrown_kind([&] { load_image("/dev/null", limit); }, &msg), ErrorKind::bad_input);
  EXPECT_NE(msg.find("device"), std::string::npos) << msg;
}

TEST_F(ImageFile, HugeFileRefusedUnread) {
  // A sparse file: its size is over 1 GiB but it costs no disk and, unread, no time.
  const fs::path p = write("huge.png", encode(".png", gradient()));
  fs::resize_file(p, (std::uintmax_t{1} << 30) + 1);
  std::string msg;
  EXPECT_EQ(test::thrown_kind([&] { load_image(p, limit); }, &msg), ErrorKind::bad_input);
  EXPECT_NE(msg.find("limit"), std::string::npos) << msg;
}

// Issue 11: the whole file (up to 1 GiB) was read before the header was looked at; with memory
// capped at 1.1 GB a 1 GB inbox file failed every start. The header is read first now, and a
// file larger than any image of its size is refused from it.
TEST_F(ImageFile, FileFarLargerThanItsImageIsRefusedFromTheHeader) {
  const fs::path p = write("padded.png", encode(".png", gradient()));
  fs::resize_file(p, std::uintmax_t{300} << 20);  // sparse: costs no disk
  std::string msg;
  EXPECT_EQ(test::thrown_kind([&] { read_image_file(p, limit); }, &msg), ErrorKind::bad_input);
  EXPECT_NE(msg.find("larger than any png of 37x23"), std::string::npos) << msg;
}

// Bytes this process has read(2) so far (/proc/self/io).
std::uint64_t bytes_read() {
  std::ifstream io("/proc/self/io");
  std::string key;
  std::uint64_t value = 0;
  while (io >> key >> value) {
    if (key == "rchar:") return value;
  }
  return 0;
}

TEST_F(ImageFile, HeaderOverTheLimitIsRefusedBeforeTheRestIsRead) {
  Bytes b = huge_png_header();
  b.resize(std::size_t{64} << 20, 0);  // 64 MB of "pixel data", never to be read
  const fs::path p = write("huge.png", b);
  std::string msg;
  const std::uint64_t before = bytes_read();
  EXPECT_EQ(test::thrown_kind([&] { read_image_file(p, limit); }, &msg), ErrorKind::bad_input);
  EXPECT_LT(bytes_read() - before, std::uint64_t{1} << 20);
  EXPECT_NE(msg.find("image too large: 10000x6000"), std::string::npos) << msg;
}

TEST_F(ImageFile, LoadMaskIsOneChannelBinary) {
  cv::Mat grey(H, W, CV_8UC1, cv::Scalar(0));
  grey(cv::Rect(0, 0, 10, H)).setTo(200);
  grey(cv::Rect(10, 0, 10, H)).setTo(50);  // dark grey, e.g. JPEG ringing: not object
  const cv::Mat mask = load_mask(write("m.png", encode(".png", grey)), limit);
  ASSERT_EQ(mask.type(), CV_8UC1);
  EXPECT_EQ(mask.at<unsigned char>(5, 5), 255);
  EXPECT_EQ(mask.at<unsigned char>(5, 15), 0);
  EXPECT_EQ(mask.at<unsigned char>(5, 30), 0);
  EXPECT_EQ(cv::countNonZero(mask), 10 * H);

  // A colour mask (white object on black) works as well.
  cv::Mat colour(H, W, CV_8UC3, cv::Scalar(0, 0, 0));
  colour(cv::Rect(5, 5, 4, 4)).setTo(cv::Scalar(255, 255, 255));
  EXPECT_EQ(cv::countNonZero(load_mask(write("c.png", encode(".png", colour)), limit)), 16);
}

}  // namespace
}  // namespace shadescan
