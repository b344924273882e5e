#include "twistfit/common/heap.h"

#include <cstdint>
#include <cstdlib>  // defines __GLIBC__ on glibc (through <features.h>)

#if defined(__GLIBC__)
#include <malloc.h>
#include <unistd.h>
#endif
#include <sys/mman.h>

namespace twistfit {
namespace {
constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;  // x86-64 and arm64 (4 KiB base pages)
}  // namespace

#if defined(__GLIBC__)
namespace {

constexpr std::size_t kTopPad = std::size_t{64} << 20;     // the heap grows by this beyond a request
constexpr std::size_t kMmapThreshold = std::size_t{32} << 20;  // the largest glibc allows

// The heap's first bytes are in 4 KiB pages whatever is advised: the 2 MiB page holding the
// heap's start reaches below it (where the break starts is random, ASLR), and the top header
// malloc writes when the heap grows touches one more. Allocations made after main starts (a
// fit's channels, copies and Jacobians) land there first: in a 100k-point fit in a fresh
// process 450-500 of its ~600 page faults were 4 KiB faults in the heap's first two 2 MiB
// pages. The pad is held for the life of the process (a static, so leak checkers see it
// reachable): it spans the free top up to the first whole 2 MiB page, so everything allocated
// later comes from 2 MiB pages. It costs address space only: malloc writes its header and the
// new top's, a few bytes below the boundary; the pages under it are never touched.
void* heap_pad = nullptr;

// Grow the heap once, by the pad (up to the 2 MiB boundary B above the break) plus M_TOP_PAD,
// and advise huge pages for [B, new break). glibc's malloc carves a request larger than its free
// top from the start of the top, after growing the break (main arena, contiguous sbrk): the pad
// chunk is [top start, B - 32), the new top's header at B - 32. If the pad did not land there
// (another allocator, as under ASan, or a free chunk reused) it is freed again and the region
// from 1 MiB past the old break on is advised, as before.
void AdviseHugeHeap() {
  const std::size_t top = mallinfo2().keepcost;  // the free top of the heap, ending at the break
  if (top > kMmapThreshold / 2) return;
  const auto before = reinterpret_cast<std::uintptr_t>(sbrk(0));
  if (before == static_cast<std::uintptr_t>(-1) || top > before) return;
  const std::uintptr_t top_start = before - top;
  const std::uintptr_t boundary = (before + 4096 + kHugePage - 1) & ~(kHugePage - 1);
  const std::size_t chunk = boundary - 32 - top_start;  // 16-aligned: both ends are
  void* p = std::malloc(chunk - 8);                       // chunk = the request + its 8-byte size field
  asm volatile("" : : "r"(p) : "memory");                 // (else the compiler may drop the pair)
  const auto after = reinterpret_cast<std::uintptr_t>(sbrk(0));
  std::uintptr_t lo = boundary;
  if (reinterpret_cast<std::uintptr_t>(p) == top_start + 16 && after > boundary) {
    heap_pad = p;
  } else {
    std::free(p);
    // The first MiB and the header of the top behind it are touched (4 KiB pages): skip them.
    lo = before + (std::size_t{1} << 20) + 2 * 4096;
  }
  if (after > lo) AdviseHugePages(reinterpret_cast<void*>(lo), after - lo);
}

}  // namespace
#endif

void AdviseHugePages(void* p, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t from = (a + kHugePage - 1) & ~(kHugePage - 1), to = (a + bytes) & ~(kHugePage - 1);
  if (to > from) ::madvise(reinterpret_cast<void*>(from), to - from, MADV_HUGEPAGE);
#else
  (void)p, (void)bytes;
#endif
}

void KeepFreedMemory() {
#if defined(__GLIBC__)
  mallopt(M_TRIM_THRESHOLD, 2 * kTopPad);
  mallopt(M_TOP_PAD, kTopPad);
  // Fixed (not glibc's adaptive default): a large Jacobian then comes from the kept heap instead
  // of a fresh mmap, whose pages would be faulted in on every fit.
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(kMmapThreshold));
  AdviseHugeHeap();
#endif
}

}  // namespace twistfit
