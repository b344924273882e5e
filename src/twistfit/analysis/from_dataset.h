// twistfit/analysis/from_dataset.h — from what a reader returns (io::Dataset) to fit input.
//
// Contract: a test needs twist angle and torque; the normal force comes from the file's
// normal-force channel point by point, or from `P_override` (--P), which wins when given; the
// twist rate from the velocity channel (derived by the reader when absent), else 0 (a static
// ramp). Without `step`, every step that has angle and torque is a test (joint fit).
// Errors name the file (and step) and what is missing: InputError.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/io/dataset.h"

namespace twistfit::analysis {

TorsionTest TestFromStep(const io::Dataset& ds, const io::Step& step, std::optional<double> P_override);

std::vector<TorsionTest> TestsFromDataset(const io::Dataset& ds, const std::string& step,
                                          std::optional<double> P_override);
// The same from a Dataset given away: its channels are moved into the tests, not copied
// (ds's steps are left empty of them).
std::vector<TorsionTest> TestsFromDataset(io::Dataset&& ds, const std::string& step,
                                          std::optional<double> P_override);

}  // namespace twistfit::analysis
