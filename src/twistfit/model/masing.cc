#include "twistfit/model/masing.h"

#include <cmath>
#include <vector>

namespace twistfit::model {
namespace {

struct Turn {
  double beta, me;  // turning point: twist and elastic moment
};

}  // namespace

void PredictHistory(const Params& p, double P, std::span<const double> beta,
                    std::span<const double> omega, Evaluator e, std::span<Moment> out) {
  // Branch from turning point (beta_r, M_r): M_e = M_r + 2 M_load((beta - beta_r)/2) (M_load
  // odd). The stack holds the open turning points; a branch that passes the twist of the turning
  // point before its origin has closed that loop and continues on the older branch.
  std::vector<Turn> turns;
  int last_dir = 0;
  double prev_beta = 0, prev_me = 0;
  for (std::size_t i = 0; i < beta.size(); ++i) {
    const double b = beta[i];
    const int dir = (b > prev_beta) - (b < prev_beta);
    if (dir != 0) {
      if (last_dir != 0 && dir != last_dir) turns.push_back({prev_beta, prev_me});
      last_dir = dir;
    }
    while (!turns.empty()) {
      // The branch from the newest turning point heads for the one before it (or, for the first
      // reversal off the virgin curve, for its mirror image -beta_r, where it meets that curve).
      const bool nested = turns.size() >= 2;
      const double target = nested ? turns[turns.size() - 2].beta : -turns.back().beta;
      const bool passed = last_dir > 0 ? b > target : b < target;
      if (!passed) break;
      turns.pop_back();
      if (nested) turns.pop_back();
    }
    Moment m;
    if (turns.empty()) {
      m = TwistMoment(p, P, b, omega[i], e);
    } else {
      // 2 M_load(d/2; mu) = M_load(d; 2 mu): the branch is the loading curve with doubled friction.
      const Turn& t = turns.back();
      Params p2 = p;
      p2.mu = 2 * p.mu;
      const Moment rel = TwistMoment(p2, P, b - t.beta, omega[i], e);
      m = rel;
      m.elastic = t.me + rel.elastic;
      m.total = m.elastic + m.viscous;
    }
    out[i] = m;
    prev_beta = b;
    prev_me = m.elastic;
  }
}

double LoopDissipation(const Params& p, double P, double beta_amp, Evaluator e) {
  // int_0^{x_A} f du by composite 8-point Gauss-Legendre on panels of width <= 1/16; f is
  // constant to double precision beyond x = 3.3, so the tail is integrated exactly.
  static constexpr double kNode[4] = {0.1834346424956498049394761, 0.5255324099163289858177390,
                                      0.7966664774136267395915539, 0.9602898564975362316835609};
  static constexpr double kWeight[4] = {0.3626837833783619829651504, 0.3137066458778872873379622,
                                        0.2223810344533744705443560, 0.1012285362903762591525314};
  const double beta0 = p.mu * P / (p.G * p.a * p.a);
  const double xa = std::fabs(beta_amp) / beta0;
  const double xq = std::min(xa, 3.5);
  const int panels = std::max(1, static_cast<int>(std::ceil(xq * 16)));
  const double h = xq / panels;
  double integral = 0;
  for (int k = 0; k < panels; ++k) {
    const double c = (k + 0.5) * h;
    double s = 0;
    for (int j = 0; j < 4; ++j) {
      s += kWeight[j] * (EvaluateMaster(e, c - 0.5 * h * kNode[j]).f +
                         EvaluateMaster(e, c + 0.5 * h * kNode[j]).f);
    }
    integral += 0.5 * h * s;
  }
  const double fa = EvaluateMaster(e, xa).f;
  if (xa > xq) integral += (xa - xq) * fa;
  return p.mu * P * p.a * beta0 * (8 * integral - 4 * xa * fa);
}

}  // namespace twistfit::model
