#include "twistfit/common/heap.h"

#include <cstdlib>  // defines __GLIBC__ on glibc (through <features.h>)

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace twistfit {

void KeepFreedMemory() {
#if defined(__GLIBC__)
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  mallopt(M_TOP_PAD, 16 << 20);
  // Fixed (not glibc's adaptive default): a large Jacobian then comes from the kept heap instead
  // of a fresh mmap, whose pages would be faulted in on every fit.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
#endif
}

}  // namespace twistfit
