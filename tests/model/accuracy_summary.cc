// accuracy_summary — writes the max/RMS error of every master-curve evaluator over the committed
// mpmath table as JSON (the accuracy axis of data/figures/speed_accuracy.png). A tool, not a
// test: scripts/accuracy_summary.sh builds and runs it; test_master_accuracy asserts the budgets.
// Usage: accuracy_summary [OUT.json]   (stdout when omitted; exit 2 when the table is unreadable)
#include <cstdio>
#include <fstream>
#include <iostream>

#include "accuracy_measure.h"

int main(int argc, char** argv) {
  using namespace twistfit::model;
  std::string err;
  const auto rows = testing::LoadReference(testing::ReferencePath(), &err);
  if (rows.empty()) {
    std::fprintf(stderr, "accuracy_summary: %s\n", err.c_str());
    return 2;
  }
  const std::vector<Evaluator> all = {Evaluator::kExact, Evaluator::kFast, Evaluator::kLubkin,
                                      Evaluator::kSeries};
  if (argc < 2) {
    testing::WriteAccuracyJson(std::cout, rows, all);
    return std::cout.good() ? 0 : 1;
  }
  std::ofstream out(argv[1]);
  testing::WriteAccuracyJson(out, rows, all);
  if (!out.good()) {
    std::fprintf(stderr, "accuracy_summary: %s: cannot write\n", argv[1]);
    return 1;
  }
  std::fprintf(stderr, "wrote %s\n", argv[1]);
  return 0;
}
