// twistfit::dem without the CLI. Protects:
//  - the pair -> material mapping (G_material = 2 G or G, E = 2 G (1 + nu), intervals along);
//  - the LAMMPS marshall constants against closed forms: k/S0 = 3/(4 (2 - nu)), slip ratio
//    32/(9 pi) (so the "13 % high" and "56 % below" in the README are what the code computes);
//  - Hertz S0 = 16/3 G a^3 = 2 P (R/2)(1 - nu) for the fruit-fruit contact (closed form);
//  - sds: k is the minimax stiffness, e.g. (P_max - P_min)/(P_max + P_min) at a tiny twist;
//  - the three-twists-per-P shortcut of the error scan against a brute-force dense scan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "twistfit/common/error.h"
#include "twistfit/dem/export.h"

namespace twistfit::dem {
namespace {

PairFit AppleFit() {
  PairFit f;
  f.mu.value = 0.27, f.mu.lo = 0.26, f.mu.hi = 0.28;
  f.G.value = 3.42e6, f.G.lo = 3.4e6, f.G.hi = 3.44e6;
  f.eta.value = 6658, f.has_eta = true;
  f.status = "ok";
  return f;
}

Scene MakeScene(double lo, double hi, double twist, double tol = 0.05) {
  Scene s;
  s.P_min = lo, s.P_max = hi, s.twist_max = twist, s.R = 0.035, s.tolerance = tol;
  return s;
}

TEST(DemMaterial, PairToMaterial) {
  const Material m = MapMaterial(AppleFit(), PairKind::kIdentical, 0.3);
  EXPECT_DOUBLE_EQ(m.G.value, 6.84e6);
  EXPECT_DOUBLE_EQ(*m.G.lo, 6.8e6);
  EXPECT_DOUBLE_EQ(m.E.value, 2 * 6.84e6 * 1.3);
  EXPECT_DOUBLE_EQ(*m.E.hi, 2 * 6.88e6 * 1.3);
  EXPECT_DOUBLE_EQ(m.eta.value, 2 * 6658.0);
  EXPECT_DOUBLE_EQ(m.mu.value, 0.27);
  const Material p = MapMaterial(AppleFit(), PairKind::kPlate, 0.3);
  EXPECT_DOUBLE_EQ(p.G.value, 3.42e6);
  EXPECT_DOUBLE_EQ(p.eta.value, 6658.0);
  EXPECT_THROW(MapMaterial(AppleFit(), PairKind::kPlate, 0.5), UsageError);
}

TEST(DemContact, HertzStiffnessClosedForm) {
  // S0 = 16/3 G a^3 with a^3 = 3 P R_rel/(4 E*), E* = G_material/(1 - nu), G = G_material/2:
  // S0 = 2 P R_rel (1 - nu), independent of the modulus.
  const Contact c = FruitPairContact(MapMaterial(AppleFit(), PairKind::kIdentical, 0.3), 0.035);
  EXPECT_DOUBLE_EQ(c.G, 3.42e6);
  EXPECT_NEAR(c.InitialStiffness(20) / (2 * 20 * 0.0175 * 0.7), 1, 4e-16);
  EXPECT_NEAR(c.SlipTorque(20) / (3 * std::numbers::pi / 16 * 0.27 * 20 * c.ContactRadius(20)), 1, 4e-16);
}

TEST(DemLaws, MarshallConstantsClosedForm) {
  for (const double nu : {0.0, 0.3, 0.45}) {
    const Contact c = FruitPairContact(MapMaterial(AppleFit(), PairKind::kIdentical, nu), 0.035);
    const auto laws = EvaluateLaws(c, MakeScene(5, 40, 0.05));
    const Candidate& m = laws[2];
    ASSERT_EQ(m.kind, LawKind::kMarshall);
    for (const double P : {5.0, 17.0, 40.0}) {
      EXPECT_NEAR(m.Stiffness(c, P) / c.InitialStiffness(P), 3 / (4 * (2 - nu)), 1e-15) << nu;
      EXPECT_NEAR(m.Limit(c, P) / c.SlipTorque(P), 32 / (9 * std::numbers::pi), 1e-15);
    }
    // Worst at the smallest twist: the stiffness deficit 1 - 3/(4 (2 - nu)) (55.9 % at nu = 0.3).
    EXPECT_NEAR(m.max_rel_error, 1 - 3 / (4 * (2 - nu)), 1e-12);
    EXPECT_EQ(m.worst_twist, 0);
    EXPECT_NEAR(m.slip_rel_error, 32 / (9 * std::numbers::pi) - 1, 1e-12);
    EXPECT_FALSE(m.claims_slip_torque);
  }
}

TEST(DemLaws, SdsMinimaxStiffnessOverTheRange) {
  // A twist far below slip: the error is the stiffness's, S0 ~ P, so the minimax constant k
  // is off by (P_max - P_min)/(P_max + P_min) at both ends (7/9 for 5..40 N).
  const Contact c = FruitPairContact(MapMaterial(AppleFit(), PairKind::kIdentical, 0.3), 0.035);
  const auto laws = EvaluateLaws(c, MakeScene(5, 40, 1e-7));
  const Candidate& s = laws[1];
  ASSERT_EQ(s.kind, LawKind::kSds);
  EXPECT_NEAR(s.max_rel_error, 35.0 / 45.0, 1e-5);
  EXPECT_NEAR(s.k_twist, 2 * c.InitialStiffness(5) * c.InitialStiffness(40) / (c.InitialStiffness(5) + c.InitialStiffness(40)),
              1e-5 * s.k_twist);
  // One normal force: k = S0 (to the curvature of the curve over the tiny twist) and the slip exact.
  const auto one = EvaluateLaws(c, MakeScene(20, 20, 1e-7));
  EXPECT_LT(one[1].max_rel_error, 1e-4);
  EXPECT_NEAR(one[1].k_twist / c.InitialStiffness(20), 1, 1e-4);
  EXPECT_NEAR(one[1].mu_twist * 20 / c.SlipTorque(20), 1, 1e-15);
  EXPECT_TRUE(one[1].claims_slip_torque);
  EXPECT_NEAR(one[1].gamma_twist, one[1].k_twist * 6658 / 3.42e6, 1e-12 * one[1].gamma_twist);
}

TEST(DemLaws, ErrorScanMatchesBruteForce) {
  const Contact c = FruitPairContact(MapMaterial(AppleFit(), PairKind::kIdentical, 0.3), 0.035);
  for (const double twist : {0.004, 0.03, 0.3}) {
    const Scene s = MakeScene(8, 30, twist);
    for (const Candidate& law : EvaluateLaws(c, s)) {
      if (law.kind == LawKind::kNone) continue;
      double brute = 0;
      for (int i = 0; i <= 32; ++i) {  // every 4th point of the scan's P grid
        const double P = s.P_min * std::pow(s.P_max / s.P_min, i / 32.0);
        brute = std::max(brute, std::abs(law.Stiffness(c, P) / c.InitialStiffness(P) - 1));
        for (int j = 1; j <= 1500; ++j) {
          const double beta = twist * j / 1500.0;
          brute = std::max(brute, std::abs(law.Torque(c, P, beta) / c.ExactTorque(P, beta) - 1));
        }
      }
      EXPECT_GE(law.max_rel_error, brute - 1e-12) << LawName(law.kind) << " twist " << twist;
      EXPECT_LE(law.max_rel_error, brute + 5e-3) << LawName(law.kind) << " twist " << twist;
    }
  }
}

TEST(DemExport, ChoosesTheSimplestWithinAndSaysWhenNone) {
  const auto narrow = MakeExport(AppleFit(), PairKind::kIdentical, 0.3, MakeScene(19.5, 20.5, 0.2, 0.5), "lammps", "t");
  EXPECT_EQ(narrow.status, "ok");
  EXPECT_EQ(narrow.law().kind, LawKind::kSds);
  const auto wide = MakeExport(AppleFit(), PairKind::kIdentical, 0.3, MakeScene(5, 40, 0.05, 0.6), "lammps", "t");
  EXPECT_EQ(wide.law().kind, LawKind::kMarshall);
  const auto strict = MakeExport(AppleFit(), PairKind::kIdentical, 0.3, MakeScene(5, 40, 0.05, 0.05), "lammps", "t");
  EXPECT_EQ(strict.status, "no_law_within_tolerance");
  EXPECT_EQ(strict.law().kind, LawKind::kMarshall);  // the closest
  const auto lig = MakeExport(AppleFit(), PairKind::kIdentical, 0.3, MakeScene(19.5, 20.5, 0.2, 0.5), "liggghts", "t");
  EXPECT_EQ(lig.status, "no_law_within_tolerance");
  EXPECT_EQ(lig.law().kind, LawKind::kNone);
  EXPECT_THROW(MakeExport(AppleFit(), PairKind::kIdentical, 0.3, MakeScene(5, 40, 0.05), "abaqus", "t"), UsageError);
  EXPECT_THROW(MakeExport(AppleFit(), PairKind::kIdentical, 0.3, MakeScene(40, 5, 0.05), "lammps", "t"), UsageError);
}

}  // namespace
}  // namespace twistfit::dem
