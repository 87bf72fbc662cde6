#pragma once
// GoogleTest fixture shared by the gait tests: the bundled SPEJBL, its r_sole chain, a
// workspace, and the plausible half step of gait_fixtures.hpp.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include "gait_fixtures.hpp"

#include "model/model.hpp"
#include "optim/gait_problem.hpp"
#include "test_support.hpp"

namespace gs::test {

class GaitTestFixture : public ::testing::Test {
 protected:
  Eigen::VectorXd plausibleParameters(const GaitParametrization& g) {
    return test::plausibleParameters(chain_, d_, g);
  }
  /// The largest relative difference |exact − central| / max(1, |central|) between the rows
  /// of `family` in `g` (the exact gradients at P) and central differences (step 1e-6), each
  /// evaluation warm-started from `warm` (the double support's q0 at P).
  double worstFamilyGradientError(const GaitProblem& problem, const Eigen::VectorXd& P,
                                  const GaitGradients& g, const Vector12d& warm,
                                  const std::string& family) {
    const ConstraintLayout& layout = problem.constraintLayout();
    double worst = 0;
    const double h = 1e-6;
    for (int j = 0; j < P.size(); ++j) {
      Eigen::VectorXd Pp = P, Pm = P;
      Pp[j] += h;
      Pm[j] -= h;
      const GaitEvaluation ep = problem.evaluate(Pp, d_, &warm),
                           em = problem.evaluate(Pm, d_, &warm);
      for (size_t r = 0; r < layout.size(); ++r) {
        if (layout[r].family != family) continue;
        const auto R = static_cast<Eigen::Index>(r);
        const double fd = (ep.constraint_values[R] - em.constraint_values[R]) / (2 * h);
        worst =
            std::max(worst, std::abs(g.dconstraints_dP(R, j) - fd) / std::max(1.0, std::abs(fd)));
      }
    }
    return worst;
  }
  Model model_ = Model::loadUrdfFile(spejblUrdf());
  StanceChain chain_ = StanceChain::build(model_);
  ChainData d_;
};

}  // namespace gs::test
