// The programs' global operator new: allocations of 1 MiB and more start on a 2 MiB
// boundary, span whole 2 MiB blocks and are advised as transparent huge pages
// (madvise MADV_HUGEPAGE; Debian's default THP mode is "madvise"). A 640 x 480 frame
// passes through about 30 MB of such buffers (file bytes, the PCD blob, x/y/z, labels,
// the edge labeller's scratch): a single-frame edgegrasp_pcd run took 7 640 page faults
// on 4 KiB pages and 1 520 with this, about half of its time.
//
// Linked into the programs only (edgegrasp_add_app), never into the libraries, and not
// into sanitizer builds, which keep their own allocator checks. Memory stays malloc's:
// the default operator delete (free) releases it; libstdc++'s array and nothrow forms
// come here, its aligned forms do not. Cost: a large buffer occupies whole 2 MiB blocks
// (at most twice its size); PCL's point clouds (Eigen's allocator) are not affected.
#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <new>

namespace {

constexpr std::size_t kHugePage = std::size_t(2) << 20;
constexpr std::size_t kLarge = std::size_t(1) << 20;

void*
allocate(std::size_t n)
{
  if (n < kLarge)
    return std::malloc(n ? n : 1);
  if (n > static_cast<std::size_t>(-1) - kHugePage)
    return nullptr;
  const std::size_t rounded = (n + kHugePage - 1) & ~(kHugePage - 1);
  void* p = std::aligned_alloc(kHugePage, rounded);
  if (p)
    ::madvise(p, rounded, MADV_HUGEPAGE); // advice only: 4 KiB pages when refused
  return p;
}

} // namespace

void*
operator new(std::size_t n)
{
  for (;;) {
    if (void* p = allocate(n))
      return p;
    const std::new_handler handler = std::get_new_handler();
    if (!handler)
      throw std::bad_alloc();
    handler();
  }
}
