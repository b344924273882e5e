// Replays every committed fuzzer input (seeds and crash regressions) through the fuzz harness:
// each must end in a Dataset or an InputError/UsageError, with no crash or sanitizer report.
#include <gtest/gtest.h>

#include <filesystem>

#include "fuzz_harness.h"
#include "io_test_util.h"

namespace twistfit::io {
namespace {

TEST(FuzzCorpus, ReplayCommittedInputs) {
  std::size_t n = 0;
  for (const char* sub : {"seeds", "regressions"}) {
    const std::filesystem::path dir = std::filesystem::path(TWISTFIT_FUZZ_CORPUS) / sub;
    if (!std::filesystem::exists(dir)) continue;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (!e.is_regular_file()) continue;
      const std::string bytes = testing::ReadAll(e.path().string());
      SCOPED_TRACE(e.path().string());
      fuzz::RunOne(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++n;
    }
  }
  EXPECT_GE(n, 20u);  // the seed corpus is committed
}

}  // namespace
}  // namespace twistfit::io
