// `--hertz` (contract: hertz_option.h).
#include "twistfit/analysis/hertz_option.h"

#include <string>

#include "twistfit/common/error.h"
#include "twistfit/common/units.h"

namespace twistfit::analysis {
namespace {

constexpr const char* kSyntax = "R=FRUIT_RADIUS,Estar=MODULUS[,plate] (or R=..,nu=.. for fit)";

double NonNegative(const std::string& v, Dimension d, const std::string& name, bool positive) {
  const double x = ParseQuantity(v, d, "hertz " + name);
  if (positive ? !(x > 0) : !(x >= 0))
    throw UsageError("--hertz " + name + ": must be " + (positive ? "positive" : "at least 0") + ", found \"" + v + "\"");
  return x;
}

}  // namespace

HertzOption ParseHertzOption(std::string_view text_view) {
  const std::string text(text_view);
  HertzOption h;
  bool have_R = false;
  for (std::size_t start = 0; start <= text.size();) {
    const auto comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto eq = item.find('=');
    const std::string k = item.substr(0, eq), v = eq == std::string::npos ? "" : item.substr(eq + 1);
    if (item == "plate") h.plate = true;
    else if (eq == std::string::npos || eq == 0)
      throw UsageError("--hertz: expected " + std::string(kSyntax) + ", found \"" + item + "\" in \"" + text + "\"");
    else if (k == "R") h.R = NonNegative(v, Dimension::kLength, k, true), have_R = true;
    else if (k == "Estar") h.Estar = NonNegative(v, Dimension::kPressure, k, true);
    else if (k == "nu") {
      h.nu = ParseQuantity(v, Dimension::kDimensionless, "hertz nu");
      if (!(*h.nu >= 0 && *h.nu < 0.5)) throw UsageError("--hertz nu: expected 0 <= nu < 0.5, found \"" + v + "\"");
    } else if (k == "R_sd") h.R_sd = NonNegative(v, Dimension::kLength, k, false);
    else if (k == "Estar_sd") h.Estar_sd = NonNegative(v, Dimension::kPressure, k, false);
    else throw UsageError("--hertz: expected R=, Estar=, nu=, plate, R_sd= or Estar_sd=, found \"" + item + "\"");
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (!have_R || h.Estar.has_value() == h.nu.has_value())
    throw UsageError("--hertz: expected " + std::string(kSyntax) + " with R and one of Estar, nu, found \"" + text + "\"");
  return h;
}

HertzTie FitHertzTie(const HertzOption& h) {
  if (h.R_sd > 0 || h.Estar_sd > 0)
    throw UsageError("--hertz: fit does not propagate R_sd or Estar_sd (slip does); for an uncertain contact radius give "
                     "--a with --a-sd");
  HertzTie t;
  t.R = h.RelativeRadius();
  t.Estar = h.Estar.value_or(0);
  t.nu = h.nu.value_or(0);
  return t;
}

SlipHertz SlipHertzOf(const HertzOption& h) {
  if (!h.Estar)
    throw UsageError("--hertz: slip needs Estar= (the pair's modulus from a compression test): it fits no G to take E* "
                     "from nu");
  return SlipHertz{h.R, *h.Estar, h.plate, h.R_sd, h.Estar_sd};
}

}  // namespace twistfit::analysis
