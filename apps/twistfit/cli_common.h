// apps/twistfit/cli_common.h — small helpers shared by the subcommands.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "twistfit/common/units.h"

namespace twistfit::cli {

// A quantity option given as text ("3.42MPa") and parsed to SI when the command runs, so that
// the error can name the option (UsageError, exit code 2).
struct QuantityOption {
  std::string text;
  Dimension dim = Dimension::kDimensionless;
  std::string name;  // without "--"
  bool given() const { return !text.empty(); }
  double si() const { return ParseQuantity(text, dim, name); }
  std::optional<double> si_if_given() const {
    return given() ? std::optional<double>(si()) : std::nullopt;
  }
};

// Writes `content` to stdout when path is "-" or empty, else atomically to `path`.
void WriteOutput(const std::string& path, std::string_view content);

}  // namespace twistfit::cli
