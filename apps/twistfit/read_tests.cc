// cli::ReadTests (cli_common.h): the reading half of `fit` and `slip`. In its own file because it
// needs the analysis layer (and through it the solver stack): the front executable `twistfit`
// links cli_common.cc without it (start-up, issue 14; apps/twistfit/CMakeLists.txt).
#include <optional>
#include <string>
#include <vector>

#include "cli_common.h"
#include "read_options.h"
#include "twistfit/common/error.h"

namespace twistfit::cli {

std::vector<analysis::TorsionTest> ReadTests(const std::vector<std::string>& files, io::ReadOptions read,
                                             const std::string& delimiter, const std::string& decimal,
                                             const std::string& step, const QuantityOption& P) {
  FinishReadOptions(&read, delimiter, decimal);
  const std::optional<double> P_si = P.si_if_given();
  if (P_si && !(*P_si > 0)) throw UsageError("--" + P.name + ": must be positive");
  read.step = step;
  std::vector<analysis::TorsionTest> tests;
  for (const auto& file : files) {
    io::Dataset ds = io::ReadFile(file, read);
    PrintWarnings(ds);
    for (auto& t : analysis::TestsFromDataset(std::move(ds), step, P_si)) tests.push_back(std::move(t));
  }
  return tests;
}

}  // namespace twistfit::cli
