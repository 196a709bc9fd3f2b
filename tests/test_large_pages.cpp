// The programs' operator new (src/cli/large_pages.cpp), linked into this test as into
// every program: large buffers on 2 MiB blocks advised as huge pages, small ones left
// to malloc, failures reported as std::bad_alloc.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <new>
#include <sstream>
#include <string>
#include <vector>

namespace {

// The VmFlags of the mapping that holds address p (/proc/self/smaps), empty if none.
std::string
vmFlagsAt(const void* p)
{
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = a >= lo && a < hi;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0)
      return line;
  }
  return {};
}

#ifdef EDGEGRASP_LARGE_PAGES
constexpr bool kLinked = true;
#else
constexpr bool kLinked = false;
#endif

} // namespace

TEST(LargePages, LargeBuffersStartOnHugePageBlocksAdvisedAsHugePages)
{
  if (!kLinked)
    GTEST_SKIP() << "sanitizer build: the programs keep the sanitizer's allocator";
  for (std::size_t bytes :
       {std::size_t(1) << 20, std::size_t(3) << 20, std::size_t(1228800)}) {
    std::vector<std::uint8_t> v(bytes, 1);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % (std::size_t(2) << 20), 0u)
        << bytes;
    const std::string flags = vmFlagsAt(v.data());
    ASSERT_FALSE(flags.empty()) << "no mapping holds the buffer";
    EXPECT_NE(flags.find(" hg"), std::string::npos) << bytes << " bytes: " << flags;
    EXPECT_EQ(v[bytes - 1], 1);
  }
}

TEST(LargePages, SmallBuffersAreLeftToMalloc)
{
  if (!kLinked)
    GTEST_SKIP() << "sanitizer build: the programs keep the sanitizer's allocator";
  // Below 1 MiB nothing is rounded: many small vectors do not each take 2 MiB.
  std::vector<std::vector<float>> many(64, std::vector<float>(1000, 2.0f));
  int aligned = 0;
  for (const auto& v : many)
    aligned += reinterpret_cast<std::uintptr_t>(v.data()) % (std::size_t(2) << 20) == 0;
  EXPECT_LT(aligned, 4);
}

TEST(LargePages, ImpossibleSizesThrowBadAlloc)
{
  if (!kLinked)
    GTEST_SKIP() << "sanitizer build: its operator new reports and aborts instead";
  // volatile: the sizes reach operator new at run time, as a hostile header's would.
  volatile std::size_t near_max = static_cast<std::size_t>(-1) - 4096;
  volatile std::size_t huge = std::size_t(1) << 62;
  EXPECT_THROW(::operator delete(::operator new(near_max)), std::bad_alloc);
  EXPECT_THROW(::operator delete(::operator new(huge)), std::bad_alloc);
}

TEST(LargePages, TheNewHandlerIsCalledBeforeBadAlloc)
{
  if (!kLinked)
    GTEST_SKIP() << "sanitizer build: its operator new reports and aborts instead";
  static int calls = 0;
  calls = 0;
  std::set_new_handler([] {
    if (++calls == 3)
      std::set_new_handler(nullptr);
  });
  volatile std::size_t huge = std::size_t(1) << 62;
  EXPECT_THROW(::operator delete(::operator new(huge)), std::bad_alloc);
  EXPECT_EQ(calls, 3);
}
