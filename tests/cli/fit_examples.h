// The bundled examples (data/examples, made by scripts/make_examples.py with the seed's Fig. 3
// parameters: mu 0.27, G 3.42 MPa, eta 6658 Pa s, a 5 mm, P 20.05 N, 0.05 mN.m of noise) and
// `fit ... --json -` through the built binary, for the fit CLI tests.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "run.h"

namespace twistfit::testing {

inline const std::string kSlow = std::string(TWISTFIT_SOURCE_DIR) + "/data/examples/apple_pair_slow.txt";
inline const std::string kFast = std::string(TWISTFIT_SOURCE_DIR) + "/data/examples/apple_pair_fast.txt";

// `twistfit fit ARGS --json -`: its JSON, the exit code checked.
inline nlohmann::json FitJson(const std::string& args, int expected_exit = 0) {
  const auto r = RunTwistfit("fit " + args + " --json -");
  EXPECT_EQ(r.exit_code, expected_exit) << r.err;
  return nlohmann::json::parse(r.out);
}

}  // namespace twistfit::testing
