#pragma once
// GoogleTest fixture shared by the gait tests: the bundled SPEJBL, its r_sole chain, a
// workspace, and the plausible half step of gait_fixtures.hpp.

#include <gtest/gtest.h>

#include "gait_fixtures.hpp"
#include "model/model.hpp"
#include "test_support.hpp"

namespace gs::test {

class GaitTestFixture : public ::testing::Test {
 protected:
  Eigen::VectorXd plausibleParameters(const GaitParametrization& g) {
    return test::plausibleParameters(chain_, d_, g);
  }
  Model model_ = Model::loadUrdfFile(spejblUrdf());
  StanceChain chain_ = StanceChain::build(model_);
  ChainData d_;
};

}  // namespace gs::test
