#include "twistfit/model/masing.h"

#include <cmath>
#include <vector>

namespace twistfit::model {
namespace {

}  // namespace

std::vector<int> MasingOrigins(std::span<const double> beta, double beta0, std::span<const std::size_t> turns) {
  std::vector<int> origin(beta.size(), -1);
  if (turns.empty()) return origin;
  std::vector<int> open;  // indices into turns of the open turning points, oldest first
  int dir = beta[turns[0]] > beta0 ? 1 : -1;  // direction of the current branch
  std::size_t next = 0;                        // the next turning point to reach
  for (std::size_t i = 0; i < beta.size(); ++i) {
    if (next < turns.size() && i > turns[next]) {  // past a turning point: a new branch
      open.push_back(static_cast<int>(next));
      ++next;
      dir = -dir;
    }
    while (!open.empty()) {
      const bool nested = open.size() >= 2;
      const double target = nested ? beta[turns[open[open.size() - 2]]] : 2 * beta0 - beta[turns[open.back()]];
      const bool passed = dir > 0 ? beta[i] > target : beta[i] < target;
      if (!passed) break;
      open.pop_back();
      if (nested) open.pop_back();
    }
    origin[i] = open.empty() ? -1 : open.back();
  }
  return origin;
}

void PredictHistory(const Params& p, double P, std::span<const double> beta,
                    std::span<const double> omega, Evaluator e, std::span<Moment> out) {
  // Turning points: every reversal of the twist (the point before the direction changes).
  std::vector<std::size_t> turns;
  int last_dir = 0;
  for (std::size_t i = 1; i < beta.size(); ++i) {
    const int dir = (beta[i] > beta[i - 1]) - (beta[i] < beta[i - 1]);
    if (dir == 0) continue;
    if (last_dir != 0 && dir != last_dir) turns.push_back(i - 1);
    last_dir = dir;
  }
  const std::vector<int> origin = MasingOrigins(beta, 0.0, turns);
  Params p2 = p;
  p2.mu = 2 * p.mu;  // 2 M_load(d/2; mu) = M_load(d; 2 mu): the loading curve with doubled friction
  for (std::size_t i = 0; i < beta.size(); ++i) {
    if (origin[i] < 0) {
      out[i] = TwistMoment(p, P, beta[i], omega[i], e);
      continue;
    }
    const std::size_t t = turns[static_cast<std::size_t>(origin[i])];
    const Moment rel = TwistMoment(p2, P, beta[i] - beta[t], omega[i], e);
    out[i] = rel;
    out[i].elastic = out[t].elastic + rel.elastic;
    out[i].total = out[i].elastic + out[i].viscous;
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
