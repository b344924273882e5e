#include "twistfit/common/heap.h"

#include <cstdint>
#include <cstdlib>  // defines __GLIBC__ on glibc (through <features.h>)

#if defined(__GLIBC__)
#include <malloc.h>
#include <unistd.h>
#endif
#include <sys/mman.h>

namespace twistfit {

#if defined(__GLIBC__)
namespace {

constexpr std::size_t kTopPad = std::size_t{64} << 20;     // the heap grows by this beyond a request
constexpr std::size_t kMmapThreshold = std::size_t{32} << 20;  // the largest glibc allows

// Grow the heap once, by a request 1 MiB larger than its free top plus M_TOP_PAD, without touching
// the new pages (malloc writes only the new top's header, 1 MiB in), and advise huge pages
// for the 2 MiB-aligned part of what was added. The request is freed at once and stays in the
// heap (M_TRIM_THRESHOLD above M_TOP_PAD). Where nothing grew (another allocator, as under
// ASan, or a top already large enough) nothing is advised.
void AdviseHugeHeap() {
  const std::size_t top = mallinfo2().keepcost;  // the free top of the heap
  if (top > kMmapThreshold / 2) return;
  const auto before = reinterpret_cast<std::uintptr_t>(sbrk(0));
  void* p = std::malloc(top + (std::size_t{1} << 20));  // below M_MMAP_THRESHOLD: from the heap
  asm volatile("" : : "r"(p) : "memory");        // (else the compiler may drop the pair)
  const auto after = reinterpret_cast<std::uintptr_t>(sbrk(0));
  std::free(p);
  if (before == static_cast<std::uintptr_t>(-1) || after <= before) return;
  // The first MiB and the header of the top behind it are touched (4 KiB pages): skip them.
  const std::uintptr_t lo = before + (std::size_t{1} << 20) + 2 * 4096;
  if (after > lo) AdviseHugePages(reinterpret_cast<void*>(lo), after - lo);
}

}  // namespace
#endif

void AdviseHugePages(void* p, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;  // x86-64 and arm64 (4 KiB base pages)
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t from = (a + kHuge - 1) & ~(kHuge - 1), to = (a + bytes) & ~(kHuge - 1);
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
