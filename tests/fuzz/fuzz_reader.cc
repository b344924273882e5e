// libFuzzer target over the whole reader (sniffer, transcoding, every vendor reader, numbers).
// Build and run: scripts/fuzz.sh [SECONDS]. See fuzz_harness.h for the input layout.
#include "fuzz_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  twistfit::fuzz::RunOne(data, size);
  return 0;
}
