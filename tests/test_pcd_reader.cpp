// edgegrasp's own PCD reader: the same clouds as PCL's reader on every good file, and
// one clear error (file, line, field) on every malformed one that crashed, hung or
// fooled PCL's reader before.
#include "test_util.h"

#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/pcd_format.h>
#include <edgegrasp/synth/scene.h>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <vector>

using namespace edgegrasp;
namespace fs = std::filesystem;

namespace {

// A valid 3x3 binary frame: the reproducers of the hostile-input table change it.
std::string
header(const std::string& fields = "x y z", const std::string& size = "4 4 4",
       const std::string& type = "F F F", const std::string& count = "1 1 1",
       const std::string& width = "3", const std::string& height = "3",
       const std::string& data = "binary", const std::string& extra = "")
{
  return "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " + type +
         "\nCOUNT " + count + "\nWIDTH " + width + "\nHEIGHT " + height + "\n" + extra +
         "POINTS 9\nDATA " + data + "\n";
}

std::string
body(int points = 9, int floats = 3)
{
  std::string b(static_cast<std::size_t>(points * floats * 4), '\0');
  for (int i = 0; i < points * floats; ++i) {
    const float v = 0.5f + 0.01f * static_cast<float>(i);
    std::memcpy(&b[static_cast<std::size_t>(i) * 4], &v, 4);
  }
  return b;
}

// The InputError message for these bytes, or "" when they load.
std::string
errorOf(const std::string& bytes)
{
  try {
    io::frameFromPcd("in.pcd", bytes.data(), bytes.size());
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_REFUSED(bytes, text)                            \
  do {                                                         \
    const std::string err_ = errorOf(bytes);                   \
    EXPECT_NE(err_.find("in.pcd"), std::string::npos) << err_; \
    EXPECT_NE(err_.find(text), std::string::npos) << err_;     \
    EXPECT_EQ(err_.find('\n'), std::string::npos) << err_;     \
  } while (0)

void
expectSameCloud(const pcl::PCLPointCloud2& ours, const pcl::PCLPointCloud2& pcls,
                const std::string& what)
{
  ASSERT_EQ(ours.width, pcls.width) << what;
  ASSERT_EQ(ours.height, pcls.height) << what;
  ASSERT_EQ(ours.point_step, pcls.point_step) << what;
  ASSERT_EQ(ours.fields.size(), pcls.fields.size()) << what;
  for (std::size_t k = 0; k < ours.fields.size(); ++k) {
    EXPECT_EQ(ours.fields[k].name, pcls.fields[k].name) << what;
    EXPECT_EQ(ours.fields[k].offset, pcls.fields[k].offset) << what;
    EXPECT_EQ(ours.fields[k].datatype, pcls.fields[k].datatype) << what;
    EXPECT_EQ(ours.fields[k].count, pcls.fields[k].count) << what;
  }
  ASSERT_EQ(ours.data.size(), pcls.data.size()) << what;
  // NaN bit patterns may differ between an ascii "nan" and a binary one: compare
  // values field by field.
  std::size_t differ = 0;
  for (std::size_t i = 0; i < ours.data.size(); i += 4) {
    float a, b;
    std::memcpy(&a, &ours.data[i], std::min<std::size_t>(4, ours.data.size() - i));
    std::memcpy(&b, &pcls.data[i], std::min<std::size_t>(4, pcls.data.size() - i));
    if (std::memcmp(&ours.data[i], &pcls.data[i],
                    std::min<std::size_t>(4, ours.data.size() - i)) != 0 &&
        !(std::isnan(a) && std::isnan(b)))
      ++differ;
  }
  EXPECT_EQ(differ, 0u) << what;
}

class PcdReaderFiles : public ::testing::Test {
protected:
  void
  SetUp() override
  {
    dir_ = fs::temp_directory_path() /
           ("edgegrasp_pcd_reader_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void
  TearDown() override
  {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string
  path(const std::string& name) const
  {
    return (dir_ / name).string();
  }
  fs::path dir_;
};

} // namespace

TEST(PcdReader, ReadsTheValidReproducerBase)
{
  const std::string good = header() + body();
  ASSERT_EQ(errorOf(good), "");
  const io::Frame f = io::frameFromPcd("in.pcd", good.data(), good.size());
  EXPECT_EQ(f.xyz.width, 3);
  EXPECT_EQ(f.xyz.height, 3);
  EXPECT_FLOAT_EQ(f.xyz.z[8], 0.5f + 0.01f * 26);
}

// Missing depth is NaN (the cloud is then not dense); an infinite coordinate is refused
// with the first such point and its coordinate, whichever field holds it.
TEST(PcdReader, InfiniteCoordinatesAreNamedAndNanIsMissingDepth)
{
  const float kInf = std::numeric_limits<float>::infinity();
  const float kNan = std::numeric_limits<float>::quiet_NaN();
  const std::string good = header() + body();
  EXPECT_TRUE(io::frameFromPcd("in.pcd", good.data(), good.size()).blob->is_dense);
  std::string holes = good;
  const std::size_t at = header().size();              // the first point's x
  std::memcpy(&holes[at + (4 * 3 + 2) * 4], &kNan, 4); // point 4's z
  const io::Frame f = io::frameFromPcd("in.pcd", holes.data(), holes.size());
  EXPECT_FALSE(f.blob->is_dense);
  EXPECT_TRUE(std::isnan(f.xyz.z[4]));
  const struct {
    int point, axis;
    float value;
    const char* text;
  } cases[] = {{7, 1, kInf, "point 7 (u 1, v 2) has an infinite y"},
               {0, 0, -kInf, "point 0 (u 0, v 0) has an infinite x"},
               {5, 2, kInf, "point 5 (u 2, v 1) has an infinite z"}};
  for (const auto& c : cases) {
    std::string bad = holes;
    std::memcpy(&bad[at + static_cast<std::size_t>(c.point * 3 + c.axis) * 4], &c.value,
                4);
    if (c.point == 5) // a later point's infinite x: the first point is named
      std::memcpy(&bad[at + (8 * 3 + 0) * 4], &kInf, 4);
    EXPECT_REFUSED(bad, c.text);
  }
}

// Row 1: an unknown keyword before FIELDS crashed PCL's reader.
TEST(PcdReader, UnknownKeywordIsNamedWithItsLine)
{
  std::string bad = header();
  bad.insert(bad.find("FIELDS"), "FOO 1\n");
  EXPECT_REFUSED(bad + body(), "line 2: unknown keyword 'FOO'");
  // Row 12: an unknown keyword after FIELDS too.
  bad = header();
  bad.insert(bad.find("SIZE"), "BAR\n");
  EXPECT_REFUSED(bad + body(), "line 3: unknown keyword 'BAR'");
}

// Rows 2, 2b, 2c: a negative COUNT wrapped around the size check (crash, hang, silent
// success in ascii).
TEST(PcdReader, NegativeCountIsRefused)
{
  EXPECT_REFUSED(header("x y z", "4 4 4", "F F F", "1 1 -1") + body(),
                 "COUNT of field 'z' is '-1'");
  EXPECT_REFUSED(header("x y z a b", "4 4 4 4 4", "F F F F F", "1 1 1 -1 1") +
                     body(9, 5),
                 "COUNT of field 'a' is '-1'");
  EXPECT_REFUSED(header("x y z", "4 4 4", "F F F", "1 1 -1", "3", "3", "ascii") +
                     "1 2 3\n",
                 "COUNT of field 'z'");
  EXPECT_REFUSED(header("x y z", "4 4 4", "F F F", "1 1 0") + body(),
                 "COUNT of field 'z' is '0'");
}

// Row 3: a second SIZE line after TYPE overflowed a heap buffer in PCL.
TEST(PcdReader, RepeatedOrReorderedKeywordIsRefused)
{
  std::string bad = header();
  bad.insert(bad.find("COUNT"), "SIZE 1 1 1\n");
  EXPECT_REFUSED(bad + body(), "SIZE appears a second time");
  bad = "VERSION 0.7\nFIELDS x y z\nTYPE F F F\nSIZE 4 4 4\nWIDTH 3\nHEIGHT 3\nDATA "
        "binary\n";
  EXPECT_REFUSED(bad + body(), "TYPE before SIZE");
  bad = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nHEIGHT 3\nWIDTH 3\nDATA "
        "binary\n";
  EXPECT_REFUSED(bad + body(), "WIDTH comes after HEIGHT");
}

// Rows 12 and 14: WIDTH 0, negative, fractional, missing POINTS is fine, comments are
// fine.
TEST(PcdReader, WidthAndHeightMustBePositiveIntegers)
{
  EXPECT_REFUSED(header("x y z", "4 4 4", "F F F", "1 1 1", "0") + body(),
                 "WIDTH is '0'; a positive integer expected");
  EXPECT_REFUSED(header("x y z", "4 4 4", "F F F", "1 1 1", "-3") + body(),
                 "WIDTH is '-3'");
  EXPECT_REFUSED(header("x y z", "4 4 4", "F F F", "1 1 1", "64.5") + body(),
                 "WIDTH is '64.5'");
  EXPECT_REFUSED(
      header("x y z", "4 4 4", "F F F", "1 1 1", "3", "99999999999999999999") + body(),
      "HEIGHT is '99999999999999999999'");
  EXPECT_REFUSED(header("x y z", "4 4 4", "F F F", "1 1 1", "9", "1") + body(),
                 "not organized (HEIGHT 1, WIDTH 9)");
  std::string no_points = header();
  no_points.erase(no_points.find("POINTS"), std::string("POINTS 9\n").size());
  EXPECT_EQ(errorOf(no_points + body()), "");
  std::string comments;
  for (int i = 0; i < 70; ++i)
    comments += "# comment line " + std::to_string(i) + "\n";
  EXPECT_EQ(errorOf(comments + header() + body()), "");
  EXPECT_REFUSED(header("x y z", "4 4 4", "F F F", "1 1 1", "3", "3", "binary") +
                     body(8),
                 "truncated PCD");
}

TEST(PcdReader, FieldListMustBeConsistent)
{
  EXPECT_REFUSED(header("x y z", "4 4") + body(), "SIZE has 2 values, FIELDS names 3");
  EXPECT_REFUSED(header("x y z", "4 4 3") + body(), "SIZE of field 'z' is '3'");
  EXPECT_REFUSED(header("x y z", "4 4 2", "F F F") + body(), "floats have SIZE 4 or 8");
  EXPECT_REFUSED(header("x y z", "4 4 4", "F F Q") + body(),
                 "TYPE of field 'z' is 'Q'");
  EXPECT_REFUSED(header("x y x") + body(), "field 'x' is listed twice");
  EXPECT_REFUSED(header("x y w") + body(), "field 'z' missing");
  EXPECT_REFUSED(header("x y z", "4 4 8", "F F F") + body(9, 4),
                 "field 'z' missing or not");
  EXPECT_REFUSED(header("x y z", "4 4 4", "F F F", "1 1 1", "3", "3", "binary_zip") +
                     body(),
                 "DATA must be ascii, binary or binary_compressed");
  EXPECT_REFUSED("this is not a point cloud\n", "not a PCD file");
  EXPECT_REFUSED(std::string(300, '\x07'), "not a PCD file");
}

// Rows 13 and 13b: the ascii body is checked token by token, and its size before any
// allocation.
TEST(PcdReader, AsciiBodyIsCheckedTokenByToken)
{
  const std::string h = header("x y z", "4 4 4", "F F F", "1 1 1", "3", "3", "ascii");
  std::string rows;
  for (int i = 0; i < 9; ++i)
    rows += "0.1 0.2 " + std::to_string(0.5 + 0.01 * i) + "\n";
  ASSERT_EQ(errorOf(h + rows), "");
  std::string garbage = rows;
  garbage.replace(garbage.find("0.2"), 3, "abc");
  EXPECT_REFUSED(h + garbage,
                 "ascii point 1 (line 10), field 'y': 'abc' is not a number");
  std::string short_line = rows;
  short_line.replace(short_line.find("0.1 0.2 "), 8, "0.1 ");
  EXPECT_REFUSED(h + short_line, "ascii point 1 (line 10): 2 values, 3 expected");
  EXPECT_REFUSED(h + rows + "0.1 0.2 0.3\n", "data after the last of the 9 points");
  EXPECT_REFUSED(h + rows.substr(0, rows.size() - 3), "ends inside this point");
  EXPECT_REFUSED(h + rows.substr(0, rows.rfind("0.1")),
                 "8 points, the header announces 9");
  // Integer fields are range-checked.
  const std::string hl =
      header("x y z label", "4 4 4 1", "F F F U", "1 1 1 1", "3", "3", "ascii");
  std::string labelled;
  for (int i = 0; i < 9; ++i)
    labelled += "0.1 0.2 0.5 " + std::string(i == 4 ? "256" : "7") + "\n";
  EXPECT_REFUSED(hl + labelled, "field 'label': '256' is not a 8-bit unsigned integer");
  // 5000 x 5000 announced by a tiny file: refused at once, nothing allocated.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_REFUSED("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                 "WIDTH 5000\nHEIGHT 5000\nPOINTS 25000000\nDATA ascii\n" +
                     rows,
                 "truncated ascii PCD");
  EXPECT_LT(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
      1.0);
}

TEST(PcdReader, CompressedBodyIsCheckedBeforeUnpacking)
{
  const std::string h =
      header("x y z", "4 4 4", "F F F", "1 1 1", "3", "3", "binary_compressed");
  std::string sizes(8, '\0');
  const std::uint32_t s[2] = {1u << 30, 108};
  std::memcpy(&sizes[0], s, 8);
  EXPECT_REFUSED(h + sizes + "abc", "1073741824 compressed bytes announced, 3 present");
  const std::uint32_t huge[2] = {4, 108u * 1000};
  std::memcpy(&sizes[0], huge, 8);
  EXPECT_REFUSED(h + sizes + "abcd", "unpacks to 108000 bytes, the header needs 108");
  // A back reference before the start of the output.
  const std::uint32_t ok[2] = {3, 108};
  std::memcpy(&sizes[0], ok, 8);
  EXPECT_REFUSED(h + sizes + std::string("\xe0\x10\x00", 3),
                 "corrupt binary_compressed");
  EXPECT_REFUSED(h + std::string(5, '\0'), "no size words");
}

TEST(PcdReader, LzfRefusesEveryOutOfBoundsStream)
{
  unsigned char out[16];
  const unsigned char literal[] = {2, 'a', 'b', 'c'};
  EXPECT_TRUE(io::lzfDecompress(literal, 4, out, 3));
  EXPECT_FALSE(io::lzfDecompress(literal, 4, out, 2));  // output too small
  EXPECT_FALSE(io::lzfDecompress(literal, 3, out, 3));  // literal cut short
  const unsigned char backref[] = {0, 'a', 0x20, 0x00}; // 'a' then 3 more 'a'
  EXPECT_TRUE(io::lzfDecompress(backref, 4, out, 4));
  EXPECT_EQ(std::string(reinterpret_cast<char*>(out), 4), "aaaa");
  const unsigned char far[] = {0, 'a', 0x20, 0x05}; // 6 back: before the start
  EXPECT_FALSE(io::lzfDecompress(far, 4, out, 4));
  const unsigned char cut[] = {0, 'a', 0xe0}; // long back reference without its bytes
  EXPECT_FALSE(io::lzfDecompress(cut, 3, out, 16));
}

namespace {

// LZF decoded by its definition, one byte at a time (the reference the reader's
// chunked copies must equal).
bool
lzfByDefinition(const std::vector<unsigned char>& in, std::vector<unsigned char>& out,
                std::size_t out_n)
{
  out.assign(out_n, 0);
  std::size_t ip = 0, op = 0;
  while (ip < in.size()) {
    const unsigned ctrl = in[ip++];
    std::size_t len = 0, back = 0;
    if (ctrl < 32) {
      len = ctrl + 1;
      if (ip + len > in.size() || op + len > out_n)
        return false;
      for (std::size_t k = 0; k < len; ++k)
        out[op++] = in[ip++];
      continue;
    }
    len = ctrl >> 5;
    if (len == 7) {
      if (ip >= in.size())
        return false;
      len += in[ip++];
    }
    if (ip >= in.size())
      return false;
    back = ((ctrl & 0x1fu) << 8) + in[ip++] + 1;
    len += 2;
    if (back > op || op + len > out_n)
      return false;
    for (std::size_t k = 0; k < len; ++k, ++op)
      out[op] = out[op - back];
  }
  return op == out_n;
}

// A valid LZF stream of random literal runs and back references: distances 1–8192
// (short ones, which repeat a pattern, often), lengths 3–264.
std::vector<unsigned char>
randomLzf(std::mt19937& rng, std::size_t& out_n)
{
  std::vector<unsigned char> in;
  std::size_t op = 0;
  const int runs = std::uniform_int_distribution<int>(1, 400)(rng);
  for (int r = 0; r < runs; ++r) {
    if (op == 0 || rng() % 3 == 0) {
      const unsigned len = 1 + rng() % 32;
      in.push_back(static_cast<unsigned char>(len - 1));
      for (unsigned k = 0; k < len; ++k)
        in.push_back(static_cast<unsigned char>(rng()));
      op += len;
      continue;
    }
    const std::size_t max_back = std::min<std::size_t>(op, 8192);
    const std::size_t back = rng() % 2 ? 1 + rng() % std::min<std::size_t>(max_back, 9)
                                       : 1 + rng() % max_back;
    const std::size_t len = rng() % 4 ? 3 + rng() % 20 : 3 + rng() % 262;
    const std::size_t l2 = len - 2, d = back - 1;
    if (l2 < 7) {
      in.push_back(static_cast<unsigned char>((l2 << 5) | (d >> 8)));
    }
    else {
      in.push_back(static_cast<unsigned char>((7u << 5) | (d >> 8)));
      in.push_back(static_cast<unsigned char>(l2 - 7));
    }
    in.push_back(static_cast<unsigned char>(d & 0xFFu));
    op += len;
  }
  out_n = op;
  return in;
}

} // namespace

TEST(PcdReader, LzfChunkedCopiesDecodeAsTheDefinition)
{
  std::mt19937 rng(20261224);
  int valid = 0, refused = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::size_t out_n = 0;
    std::vector<unsigned char> in = randomLzf(rng, out_n);
    // A third of the streams are damaged: a byte changed, the end cut, or a wrong
    // output size. Both decoders must then agree on refusing them.
    if (trial % 3 == 1)
      in[rng() % in.size()] = static_cast<unsigned char>(rng());
    else if (trial % 3 == 2 && rng() % 2)
      in.resize(rng() % in.size());
    else if (trial % 3 == 2)
      out_n += rng() % 2 ? 1 : static_cast<std::size_t>(-1);
    std::vector<unsigned char> want;
    const bool ok = lzfByDefinition(in, want, out_n);
    // Both buffers exactly as long as told (a shrunk vector keeps its capacity), so
    // that a sanitizer build sees any read past the stream or write past the output.
    std::unique_ptr<unsigned char[]> stream(new unsigned char[in.size()]);
    std::copy(in.begin(), in.end(), stream.get());
    std::unique_ptr<unsigned char[]> out_bytes(new unsigned char[out_n]);
    const bool got_ok =
        io::lzfDecompress(stream.get(), in.size(), out_bytes.get(), out_n);
    const std::vector<unsigned char> got(out_bytes.get(), out_bytes.get() + out_n);
    ASSERT_EQ(got_ok, ok) << "trial " << trial;
    if (ok) {
      ASSERT_EQ(got, want) << "trial " << trial;
      ++valid;
    }
    else
      ++refused;
  }
  EXPECT_GT(valid, 1000);
  EXPECT_GT(refused, 300);
}

// Random byte flips of a good file: every outcome is a load or an InputError.
TEST(PcdReader, MutatedFilesLoadOrFailCleanly)
{
  const std::string good =
      header("x y z label", "4 4 4 4", "F F F U", "1 1 1 1") + body(9, 4);
  std::mt19937 rng(7);
  int refused = 0;
  for (int k = 0; k < 3000; ++k) {
    std::string m = good;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int i = 0; i < flips; ++i)
      m[rng() % m.size()] = static_cast<char>(rng() % 256);
    if (rng() % 4 == 0)
      m.resize(rng() % m.size());
    refused += !errorOf(m).empty();
  }
  EXPECT_GT(refused, 100);
}

TEST_F(PcdReaderFiles, SameCloudsAsPclForEveryEncodingAndType)
{
  pcl::PCLPointCloud2 c;
  c.width = 5;
  c.height = 4;
  const std::pair<const char*, std::uint8_t> types[] = {
      {"x", pcl::PCLPointField::FLOAT32},  {"y", pcl::PCLPointField::FLOAT32},
      {"z", pcl::PCLPointField::FLOAT32},  {"i8", pcl::PCLPointField::INT8},
      {"u16", pcl::PCLPointField::UINT16}, {"i32", pcl::PCLPointField::INT32},
      {"d", pcl::PCLPointField::FLOAT64},  {"label", pcl::PCLPointField::UINT32}};
  std::uint32_t off = 0;
  for (const auto& t : types) {
    pcl::PCLPointField f;
    f.name = t.first;
    f.datatype = t.second;
    f.count = std::string(t.first) == "u16" ? 3 : 1;
    f.offset = off;
    off += f.count * static_cast<std::uint32_t>(pcl::getFieldSize(t.second));
    c.fields.push_back(f);
  }
  c.point_step = off;
  c.row_step = off * c.width;
  c.data.resize(static_cast<std::size_t>(c.row_step) * c.height);
  std::mt19937 rng(3);
  for (std::size_t i = 0; i < c.width * c.height; ++i) {
    std::uint8_t* p = &c.data[i * c.point_step];
    for (std::uint32_t b = 0; b < c.point_step; ++b)
      p[b] = static_cast<std::uint8_t>(rng());
    const float xyz[3] = {0.01f * static_cast<float>(i), -0.02f * static_cast<float>(i),
                          i == 7 ? NAN : 0.5f + 0.001f * static_cast<float>(i)};
    std::memcpy(p, xyz, 12);
    const double d = 1.0 / (1.0 + static_cast<double>(i));
    std::memcpy(p + c.fields[6].offset, &d, 8);
  }
  pcl::PCDWriter w;
  ASSERT_EQ(w.writeASCII(path("a.pcd"), c, Eigen::Vector4f::Zero(),
                         Eigen::Quaternionf::Identity(), 12),
            0);
  ASSERT_EQ(w.writeBinary(path("b.pcd"), c), 0);
  ASSERT_EQ(w.writeBinaryCompressed(path("c.pcd"), c), 0);
  for (const char* name : {"a.pcd", "b.pcd", "c.pcd"}) {
    pcl::PCLPointCloud2 theirs;
    ASSERT_EQ(pcl::io::loadPCDFile(path(name), theirs), 0) << name;
    const io::Frame f = io::loadFrame(path(name));
    expectSameCloud(*f.blob, theirs, name);
    EXPECT_TRUE(std::isnan(f.xyz.z[7])) << name;
    EXPECT_FLOAT_EQ(f.xyz.x[3], 0.03f) << name;
  }
}

TEST(PcdReaderShared, SameCloudsAsPclOnEverySharedFile)
{
  const std::string d = test::sharedDataDir();
  if (d.empty())
    GTEST_SKIP() << "../shared/data is absent: PCL comparison on real files skipped";
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(d)) {
    if (e.path().extension() != ".pcd")
      continue;
    pcl::PCLPointCloud2 theirs;
    ASSERT_EQ(pcl::io::loadPCDFile(e.path().string(), theirs), 0) << e.path();
    const io::Frame f = io::loadFrame(e.path().string());
    expectSameCloud(*f.blob, theirs, e.path().string());
    ++n;
  }
  EXPECT_GT(n, 60u);
}

TEST_F(PcdReaderFiles, SpecialFilesAreNamed)
{
  EXPECT_THROW(io::loadFrame(path("none.pcd")), io::InputError);
  fs::create_directory(path("dir.pcd"));
  try {
    io::loadFrame(path("dir.pcd"));
    ADD_FAILURE() << "a directory loaded";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos)
        << e.what();
  }
  fs::create_symlink(path("gone.pcd"), path("dangling.pcd"));
  try {
    io::loadFrame(path("dangling.pcd"));
    ADD_FAILURE() << "a dangling link loaded";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dangling"), std::string::npos) << e.what();
  }
  ASSERT_EQ(::mkfifo(path("fifo.pcd").c_str(), 0600), 0);
  try {
    io::loadFrame(path("fifo.pcd"));
    ADD_FAILURE() << "a FIFO loaded";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos)
        << e.what();
  }
}

// Depth images (16-bit PNG + camera profile) become the same organized frame the camera
// would have given, to the image's millimetre quantization.
TEST_F(PcdReaderFiles, DepthPngGivesTheProjectedFrame)
{
  synth::Scene s = test::boxScene(true);
  synth::Rendering r;
  std::string error;
  ASSERT_TRUE(synth::render(s, r, error)) << error;
  cv::Mat depth(r.xyz.height, r.xyz.width, CV_16UC1, cv::Scalar(0));
  for (int v = 0; v < r.xyz.height; ++v)
    for (int u = 0; u < r.xyz.width; ++u) {
      const float z = r.xyz.z[static_cast<std::size_t>(v) * r.xyz.width + u];
      if (std::isfinite(z))
        depth.at<std::uint16_t>(v, u) =
            static_cast<std::uint16_t>(std::lround(z * 1000));
    }
  ASSERT_TRUE(cv::imwrite(path("d.png"), depth));
  const CameraIntrinsics k = CameraIntrinsics::kinectV1();
  const io::Frame f = io::loadDepthImage(path("d.png"), k);
  std::size_t compared = 0;
  for (std::size_t i = 0; i < f.xyz.size(); ++i) {
    ASSERT_EQ(std::isfinite(f.xyz.z[i]), std::isfinite(r.xyz.z[i])) << i;
    if (!std::isfinite(r.xyz.z[i]))
      continue;
    EXPECT_NEAR(f.xyz.z[i], r.xyz.z[i], 0.0005) << i;
    EXPECT_NEAR(f.xyz.x[i], r.xyz.x[i], 0.0005) << i;
    ++compared;
  }
  EXPECT_GT(compared, 100000u);
  // A colour picture, another size, a broken file: each named.
  cv::Mat colour(480, 640, CV_8UC3, cv::Scalar(1, 2, 3));
  ASSERT_TRUE(cv::imwrite(path("c.png"), colour));
  EXPECT_THROW(
      try { io::loadDepthImage(path("c.png"), k); } catch (const io::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("not a 16-bit single-channel"),
                  std::string::npos)
            << e.what();
        throw;
      },
      io::InputError);
  CameraIntrinsics one = CameraIntrinsics::kinectOne();
  EXPECT_THROW(
      try { io::loadDepthImage(path("d.png"), one); } catch (const io::InputError& e) {
        EXPECT_NE(
            std::string(e.what()).find("640 x 480 but the camera profile is 512 x 424"),
            std::string::npos)
            << e.what();
        throw;
      },
      io::InputError);
  std::ofstream(path("broken.png"), std::ios::binary) << "\x89PNG\r\n\x1a\n garbage";
  EXPECT_THROW(io::loadDepthImage(path("broken.png"), k), io::InputError);

  // The same depth as a 16-bit TIFF gives the same frame, bit for bit.
  ASSERT_TRUE(cv::imwrite(path("d.tif"), depth));
  EXPECT_TRUE(io::isDepthImagePath(path("d.tif")));
  EXPECT_TRUE(io::isDepthImagePath("X.TIFF"));
  EXPECT_FALSE(io::isDepthImagePath("x.pcd"));
  const io::Frame t = io::loadDepthImage(path("d.tif"), k);
  ASSERT_EQ(t.xyz.size(), f.xyz.size());
  for (std::size_t i = 0; i < f.xyz.size(); ++i)
    ASSERT_TRUE(std::memcmp(&t.xyz.z[i], &f.xyz.z[i], sizeof(float)) == 0 &&
                std::memcmp(&t.xyz.x[i], &f.xyz.x[i], sizeof(float)) == 0)
        << i;
}

// A colour image registered to the depth colours the pictures: found beside a depth
// image by the RGB-D datasets' names, or given; a wrong one is named, never guessed.
TEST_F(PcdReaderFiles, ColourImageBesideOrGivenColoursTheFrame)
{
  cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(1000));
  ASSERT_TRUE(cv::imwrite(path("000001-depth.png"), depth));
  ASSERT_TRUE(cv::imwrite(path("TUM_depth.png"), depth));
  cv::Mat colour(480, 640, CV_8UC3, cv::Scalar(10, 20, 30)); // B, G, R
  colour.at<cv::Vec3b>(5, 7) = cv::Vec3b(200, 100, 50);
  ASSERT_TRUE(cv::imwrite(path("000001-color.png"), colour));
  ASSERT_TRUE(cv::imwrite(path("TUM_rgb.png"), colour));
  EXPECT_EQ(io::colourBeside(path("000001-depth.png")), path("000001-color.png"));
  EXPECT_EQ(io::colourBeside(path("TUM_depth.png")), path("TUM_rgb.png"));
  EXPECT_EQ(io::colourBeside(path("nothing-depth.png")), "");
  EXPECT_EQ(io::colourBeside(path("frame.png")), "");

  const CameraIntrinsics k = CameraIntrinsics::kinectV1();
  io::Frame f = io::loadDepthImage(path("000001-depth.png"), k);
  EXPECT_FALSE(f.has_rgb);
  io::loadColourImage(path("000001-color.png"), f);
  ASSERT_TRUE(f.has_rgb);
  ASSERT_EQ(f.rgb.size(), f.xyz.size());
  EXPECT_EQ(f.rgb[0], 0x1e140au);           // R 30, G 20, B 10
  EXPECT_EQ(f.rgb[5 * 640 + 7], 0x3264c8u); // R 50, G 100, B 200

  cv::Mat grey(480, 640, CV_8UC1, cv::Scalar(77));
  ASSERT_TRUE(cv::imwrite(path("grey.png"), grey));
  io::loadColourImage(path("grey.png"), f);
  EXPECT_EQ(f.rgb[0], 0x4d4d4du);

  auto fails = [&](const std::string& file, const std::string& words) {
    io::Frame g = io::loadDepthImage(path("000001-depth.png"), k);
    try {
      io::loadColourImage(path(file), g);
      ADD_FAILURE() << file << " was taken as colour";
    } catch (const io::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(words), std::string::npos) << what;
      EXPECT_NE(what.find(file), std::string::npos) << what;
    }
  };
  cv::Mat small(240, 320, CV_8UC3, cv::Scalar(0));
  ASSERT_TRUE(cv::imwrite(path("small.png"), small));
  fails("small.png", "320 x 240 but the frame");
  fails("000001-depth.png", "a depth image given as colour?");
  std::ofstream(path("junk.png"), std::ios::binary) << "not an image";
  fails("junk.png", "not a readable image");
  fails("missing.png", "missing.png");
}
