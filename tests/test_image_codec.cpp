// Our PNG/TIFF/JPEG codec (src/io/image_codec.h) against OpenCV's imgcodecs, which the
// programs no longer load: the same pixels both ways, and damaged or oversized files
// refused with a reason instead of a crash.
#include "../src/io/image_codec.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cstdint>
#include <random>
#include <vector>

using namespace edgegrasp::io;

namespace {

cv::Mat
randomImage(int type, int w = 37, int h = 23)
{
  cv::Mat m(h, w, type);
  cv::randu(m, cv::Scalar::all(0),
            cv::Scalar::all(CV_MAT_DEPTH(type) == CV_16U ? 65535 : 255));
  return m;
}

bool
same(const cv::Mat& a, const cv::Mat& b)
{
  return a.type() == b.type() && a.size() == b.size() &&
         cv::norm(a, b, cv::NORM_INF) == 0;
}

cv::Mat
ours(const std::vector<unsigned char>& bytes)
{
  std::string error;
  cv::Mat m = codec::decode(bytes.data(), bytes.size(), error);
  EXPECT_FALSE(m.empty()) << error;
  return m;
}

std::string
refused(const std::vector<unsigned char>& bytes)
{
  std::string error;
  const cv::Mat m = codec::decode(bytes.data(), bytes.size(), error);
  EXPECT_TRUE(m.empty());
  EXPECT_FALSE(error.empty());
  return error;
}

} // namespace

TEST(ImageCodec, PngBothWaysAgainstOpenCv)
{
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1}) {
    const cv::Mat img = randomImage(type);
    std::vector<unsigned char> mine, theirs;
    std::string error;
    ASSERT_TRUE(codec::encodePng(img, mine, error)) << error;
    EXPECT_TRUE(same(cv::imdecode(mine, cv::IMREAD_UNCHANGED), img)) << type;
    ASSERT_TRUE(cv::imencode(".png", img, theirs));
    EXPECT_TRUE(same(ours(theirs), img)) << type;
  }
  // A 16-bit colour PNG (cameras' colour is 8-bit, but such files exist).
  const cv::Mat c16 = randomImage(CV_16UC3);
  std::vector<unsigned char> bytes;
  ASSERT_TRUE(cv::imencode(".png", c16, bytes));
  EXPECT_TRUE(same(ours(bytes), c16));
  // A 1-bit PNG comes out 8-bit, as OpenCV reads it.
  cv::Mat bw = randomImage(CV_8UC1) > 128;
  ASSERT_TRUE(cv::imencode(".png", bw, bytes, {cv::IMWRITE_PNG_BILEVEL, 1}));
  EXPECT_TRUE(same(ours(bytes), cv::imdecode(bytes, cv::IMREAD_UNCHANGED)));
}

TEST(ImageCodec, TiffBothWaysAgainstOpenCv)
{
  for (const int type : {CV_8UC1, CV_8UC3, CV_16UC1}) {
    const cv::Mat img = randomImage(type, 640, 48);
    std::vector<unsigned char> mine, theirs;
    std::string error;
    ASSERT_TRUE(codec::encodeTiff(img, mine, error)) << error;
    EXPECT_TRUE(same(cv::imdecode(mine, cv::IMREAD_UNCHANGED), img)) << type;
    ASSERT_TRUE(cv::imencode(".tiff", img, theirs));
    EXPECT_TRUE(same(ours(theirs), img)) << type;
  }
}

TEST(ImageCodec, JpegAsOpenCvReadsIt)
{
  cv::Mat img(60, 80, CV_8UC3);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u)
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(3 * u, 4 * v, 100);
  std::vector<unsigned char> bytes;
  ASSERT_TRUE(cv::imencode(".jpg", img, bytes));
  const cv::Mat a = ours(bytes), b = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(a.type(), CV_8UC3);
  EXPECT_LE(cv::norm(a, b, cv::NORM_INF), 1.0); // the same libjpeg; BGR order kept
  cv::Mat grey(30, 40, CV_8UC1, cv::Scalar(90));
  ASSERT_TRUE(cv::imencode(".jpg", grey, bytes));
  EXPECT_EQ(ours(bytes).type(), CV_8UC1);
}

TEST(ImageCodec, DamagedAndOversizedFilesAreRefusedWithAReason)
{
  EXPECT_NE(refused({'h', 'e', 'l', 'l', 'o'}).find("not a PNG, TIFF or JPEG"),
            std::string::npos);
  EXPECT_FALSE(refused({}).empty());
  const cv::Mat img = randomImage(CV_16UC1, 200, 100);
  for (const char* ext : {".png", ".tiff", ".jpg"}) {
    std::vector<unsigned char> bytes;
    const cv::Mat src =
        std::string(ext) == ".jpg" ? randomImage(CV_8UC3, 200, 100) : img;
    ASSERT_TRUE(cv::imencode(ext, src, bytes));
    // Every cut of the file: refused or (a TIFF missing only trailing bytes) read,
    // never a crash.
    for (std::size_t cut = 0; cut < bytes.size(); cut += 1 + bytes.size() / 97) {
      std::vector<unsigned char> head(bytes.begin(), bytes.begin() + cut);
      std::string error;
      const cv::Mat m = codec::decode(head.data(), head.size(), error);
      EXPECT_TRUE(m.empty() != error.empty()) << ext << " cut at " << cut;
    }
    // Flipped bytes in the body.
    std::mt19937 rng(7);
    for (int k = 0; k < 50; ++k) {
      std::vector<unsigned char> bad = bytes;
      for (int j = 0; j < 8; ++j)
        bad[8 + rng() % (bad.size() - 8)] ^=
            static_cast<unsigned char>(1 + rng() % 255);
      std::string error;
      codec::decode(bad.data(), bad.size(), error);
    }
  }
  // A PNG header that promises 100000 x 100000 pixels: refused before any allocation.
  std::vector<unsigned char> png;
  std::string error;
  ASSERT_TRUE(codec::encodePng(cv::Mat(1, 1, CV_8UC1, cv::Scalar(0)), png, error));
  auto put32 = [&](std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k)
      png[at + k] = static_cast<unsigned char>(v >> (24 - 8 * k));
  };
  put32(16, 100000); // IHDR width
  put32(20, 100000); // IHDR height (the CRC is now wrong too: either reason will do)
  EXPECT_FALSE(refused(png).empty());
  // Types without a PNG or TIFF form are refused, not guessed.
  std::vector<unsigned char> out;
  EXPECT_FALSE(codec::encodePng(cv::Mat(2, 2, CV_32FC1), out, error));
  EXPECT_FALSE(codec::encodeTiff(cv::Mat(2, 2, CV_8UC4), out, error));
  EXPECT_FALSE(codec::encodePng(cv::Mat(), out, error));
}
