// twistfit/common/heap.h — process-wide heap policy for programs that run many fits.
//
// KeepFreedMemory(): tells glibc's malloc to keep freed memory in the process instead of handing
// the top of the heap back to the kernel after every large free (M_TRIM_THRESHOLD 128 MiB,
// M_TOP_PAD 64 MiB, M_MMAP_THRESHOLD 32 MiB, the largest glibc allows), and advises the 64 MiB it
// reserves at once for transparent huge pages (madvise MADV_HUGEPAGE; nothing is touched, so a
// small command pays one brk and one madvise). It holds a pad from the heap's free top up to the
// first whole 2 MiB page for the life of the process (address space, never touched), so what is
// allocated after the call comes from the advised part, not from the heap's first 4 KiB pages
// (a 100k-point fit in a fresh process: 438 -> 163 page faults, ~5 ms less CPU). A 100k-point fit's ~25 MB working set in a fresh
// process then costs ~500 page faults instead of ~5700: 2 MiB faults instead of 4 KiB ones, on a
// VM where one fault costs ~10 us (the fit ran in 55-60 instead of 120-130 ms CPU, 2 loaded
// cores; peak RSS 35 instead of 29 MB: the heap grows in 2 MiB pages). A fit allocates and frees
// a working set of about 0.3 kB per data point; with the default policy glibc trims it away at
// the end of a fit and the next fit faults it back in page by page. Measured with
// bench_torsion_fit (viscoelastic Wald fits one after another, 2-vCPU VM): 197 / 368 / 879 us
// per fit at 1000 / 2000 / 5000 points with this policy, 235 / 757 / 2050 us without.
//
// A program-level decision, not a library one: call it once at the start of main (twistfit's
// main does; benchmarks do when TWISTFIT_BENCH_KEEP_HEAP=1). The libraries never call it. A
// no-op where the C library is not glibc. Thread-safe in the sense of mallopt (call it before
// starting threads).
//
// AdviseHugePages(p, bytes): asks the kernel for transparent huge pages (madvise MADV_HUGEPAGE,
// honoured in the "madvise" mode, Debian's default) for the whole 2 MiB pages inside
// [p, p + bytes): one fault per 2 MiB written instead of 512. A hint: errors are ignored, and it
// does nothing where MADV_HUGEPAGE is not defined. Used by KeepFreedMemory and for large buffers
// (the reader's channels, io/columns.cc).
#pragma once

#include <cstddef>

namespace twistfit {

void KeepFreedMemory();
void AdviseHugePages(void* p, std::size_t bytes);

}  // namespace twistfit
