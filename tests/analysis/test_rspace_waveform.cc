// Protects the whole route from a Malvern/Netzsch Kinexus rSpace export of an oscillation to the
// fit (issue 9, item 6: "a real rSpace step fails with 'the loading branch has fewer than 5
// points'"). rSpace's "Oscillation Single Frequency" rows are raw waveform samples: torque and
// angular displacement against `Time (action)`, while `Time (sequence)` stays at the point's time
// (../shared/docs/formats.md section 3: decimal comma, three-digit exponents, `Name(unit)`,
// `Torque(N m)`, no velocity column). The data here are the exact model (tests/analysis/
// synthetic.h) over one and a quarter cycles, written in that layout: the reader must take the
// time from `Time (action)`, derive the velocity, and the fit must use every branch of the
// waveform (loading, unloading, reloading, Masing from each turn) and recover the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "synthetic.h"
#include "twistfit/analysis/from_dataset.h"
#include "twistfit/io/reader.h"

namespace twistfit::testing {
namespace {

// 4,516E+003: rSpace's number format (decimal comma, three-digit exponent).
std::string RspaceNumber(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9E", v);  // d.dddddddddE+dd
  std::string s = buf;
  const auto e = s.find('E');
  std::string mant = s.substr(0, e), exp = s.substr(e + 2);
  while (exp.size() < 3) exp = "0" + exp;
  for (char& c : mant)
    if (c == '.') c = ',';
  return mant + "E" + s[e + 1] + exp;
}

std::string RspaceWaveform(const analysis::TorsionTest& t) {
  std::string out =
      "Action Name;Time (sequence)(s);Time (action)(s);Shear stress(Pa);Shear rate(s-\xC2\xB9);Shear strain(%);"
      "Normal force(N);Complex shear strain(%);Frequency(Hz);Complex shear stress(Pa);Shear modulus (elastic "
      "component)(Pa);Shear modulus (viscous component)(Pa);Shear modulus (complex component)(Pa);Torque(N m);"
      "Angular displacement(rad);Temperature(\xC2\xB0" "C);Gap(mm)\n";
  out += "Pre Shear Initial;112,3;1,000;30,54;47,57;4,75275E+003;0,2044;;;;;;;1,284E-003;4,516;20,93;9,1500\n";
  for (std::size_t i = 0; i < t.beta_rad.size(); ++i)
    out += "Oscillation Single Frequency (1);4,273E+003;" + RspaceNumber(t.time_s[i]) + ";;;;" + RspaceNumber(t.P_N[i]) +
           ";;1,000E+000;;;;;" + RspaceNumber(t.torque_Nm[i]) + ";" + RspaceNumber(t.beta_rad[i]) + ";21,00;9,1500\n";
  return out;
}

TEST(RspaceWaveform, EveryBranchOfTheWaveformIsFittedAndRecoversTheTruth) {
  Scene s;
  s.sigma = 0.015 * Plateau();
  s.seed = 20261215;
  const analysis::TorsionTest truth = CyclesScene(s, 3.0, 1.0, 1.25, 300);  // load, unload, reload
  const io::Dataset ds = io::ReadBuffer(RspaceWaveform(truth), "kinexus_waveform.csv");
  ASSERT_EQ(ds.format, "rspace");
  const auto tests = analysis::TestsFromDataset(ds, "Oscillation Single Frequency (1)", std::nullopt);
  ASSERT_EQ(tests.size(), 1u);
  ASSERT_EQ(tests[0].beta_rad.size(), 300u);
  EXPECT_EQ(tests[0].omega_source, "derived");  // no velocity column: from angle and Time (action)

  analysis::TorsionFitOptions o;
  o.a.fixed = kTruth.a;  // --a 5mm
  const auto r = analysis::FitTorsion(tests, o);
  EXPECT_EQ(r.status, "ok") << (r.warnings.empty() ? "" : r.warnings.front());
  ASSERT_EQ(r.points_per_test.size(), 1u);
  EXPECT_EQ(r.points_per_test[0], 300u);  // every point, not the first monotone run
  int masing = 0;
  for (const auto& b : r.branches) masing += b.kind == "masing";
  EXPECT_GE(masing, 2);  // the unloading and the reloading after the two turns
  for (const auto& p : r.core.parameters) {
    const double want = p.name == "mu" ? kTruth.mu : p.name == "G" ? kTruth.G : p.name == "eta" ? kTruth.eta : -1;
    if (want < 0 || (p.name == "eta" && p.status == fit::ParameterStatus::kFixed)) continue;  // eta may be dropped
    ASSERT_TRUE(p.ci) << p.name;
    EXPECT_LE(p.ci->lower, want) << p.name;
    EXPECT_GE(p.ci->upper, want) << p.name;
  }
}

}  // namespace
}  // namespace twistfit::testing
