// twistfit/model/hertz.h — Hertz normal contact of two elastic spheres (or sphere and plate).
//
// Units SI throughout: force N, lengths m, moduli Pa. Domain: P >= 0, R > 0, E* > 0.
// Source: the seed paper (Eqs. 1-4) with its Eq. 2 corrected (exponent 1/3, ../shared/docs/model.md);
// K. L. Johnson, Contact Mechanics (1985), Sec. 4.2.
#pragma once

namespace twistfit::model {

// 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2 (seed Eq. 3). A rigid plate is E2 = +inf.
double EffectiveYoungModulus(double E1, double nu1, double E2, double nu2);

// 1/R = 1/R1 + 1/R2; a flat plate is R2 = +inf.
double RelativeRadius(double R1, double R2);

// Contact radius a = (3 P R / (4 E*))^(1/3)  (seed Eq. 2 as corrected).
double ContactRadius(double P, double R, double Estar);

// Relative approach of the centres delta = a^2/R = (9 P^2 / (16 R E*^2))^(1/3)  (seed Eq. 4).
double Approach(double P, double R, double Estar);

// Maximum (central) pressure p0 = 3P/(2 pi a^2) (seed Eq. 1: the seed calls it "average").
double PeakPressure(double P, double a);
// Mean pressure P/(pi a^2).
double MeanPressure(double P, double a);

// Effective torsional (shear) modulus of a pair: 1/G = 1/G1 + 1/G2; a rigid plate is G2 = +inf.
// Two identical fruits: G = G_material/2. The same rule combines the viscosities eta.
double EffectiveShearModulus(double G1, double G2);

// Shear modulus of an isotropic material G = E/(2(1 + nu)).
double ShearModulus(double E, double nu);

}  // namespace twistfit::model
