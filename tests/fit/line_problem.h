// tests/fit/line_problem.h — the straight line y = a + b x as a fit::Problem (the engine tests'
// closed-form reference problem).
#pragma once

#include <vector>

#include "twistfit/fit/least_squares.h"

namespace twistfit::fit::test_problems {

// y = a + b x, residual y - a - b x.
inline Problem Line(const std::vector<double>& x, const std::vector<double>& y) {
  Problem pb;
  pb.model.num_params = 2;
  pb.model.num_residuals = static_cast<int>(x.size());
  pb.model.eval = [x, y](const double* t, double* r, double* J) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      r[i] = y[i] - t[0] - t[1] * x[i];
      if (J) {
        J[i] = -1;
        J[x.size() + i] = -x[i];
      }
    }
    return true;
  };
  pb.parameters.resize(2);
  pb.parameters[0].name = "a";
  pb.parameters[0].start = 0.5;
  pb.parameters[1].name = "b";
  pb.parameters[1].start = 0.5;
  pb.observations = y;
  return pb;
}

}  // namespace twistfit::fit::test_problems
