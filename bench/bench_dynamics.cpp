// Time per call of the engine's dynamics against KDL's on the same chain, side by side in
// one program (docs/performance.md has the measured table and the command reproducing it).
//
// Both sides see the same fixed set of random states (fixed seed), cycled through inside
// every benchmark loop, converted to each library's input types before timing starts:
//  * inverse dynamics with the ground wrench: gs::inverseDynamics (12 dof, the wrench comes
//    out of the recursion) against KDL::ChainIdSolver_RNE on the oracle's 18-joint chain
//    (6 virtual joints at the stance sole: their efforts are the ground wrench);
//  * the 18x18 inertia matrix D: gs::inertiaMatrix (CRBA), gs::inertiaMatrixWalkerOrin
//    (Newton–Euler column by column) against KDL::ChainDynParam::JntToMass;
//  * forward kinematics, for scale: gs::forwardKinematics (every body and the swing sole)
//    against KDL::ChainFkSolverPos_recursive to the swing sole.
// Before any timing the two sides are checked to agree on every state, so that the
// programs measure the same computation.

#include <benchmark/benchmark.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "dynamics/derivatives.hpp"
#include "dynamics/dynamics.hpp"
#include "kdl_oracle.hpp"
#include "model/model.hpp"
#include "test_support.hpp"

namespace gs::bench {
namespace {

constexpr int kStates = 64;  // a power of two: the loops index with & (kStates-1)
constexpr std::uint64_t kSeed = 20240607;
static_assert((kStates & (kStates - 1)) == 0);

/// The chain, the oracle and the states in both libraries' types, built once.
struct Fixture {
  Model model;
  StanceChain chain;
  test::KdlOracle oracle;
  std::vector<test::RandomState> ours;
  std::vector<KDL::JntArray> q18, qd18, qdd18;

  Fixture()
      : model(Model::loadUrdfFile(test::spejblUrdf())),
        chain(StanceChain::build(model, "r_sole")),
        oracle(test::buildKdlOracle(test::spejblUrdf(), "r_sole")) {
    std::mt19937_64 rng(kSeed);
    for (int s = 0; s < kStates; ++s) {
      ours.push_back(test::randomState(chain, rng));
      KDL::JntArray q(18), qd(18), qdd(18);  // the 6 virtual joints stay at zero
      for (int i = 0; i < kChainJoints; ++i) {
        q(6 + i) = ours.back().q[i];
        qd(6 + i) = ours.back().qd[i];
        qdd(6 + i) = ours.back().qdd[i];
      }
      q18.push_back(q);
      qd18.push_back(qd);
      qdd18.push_back(qdd);
    }
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

[[noreturn]] void disagree(const char* what, double diff) {
  std::fprintf(stderr, "bench_dynamics: %s disagrees with KDL by %g; not benchmarking\n", what,
               diff);
  std::exit(1);
}

/// The same check as tests/test_dynamics_kdl.cpp, on the benchmark's own states.
void checkAgreement() {
  const Fixture& f = fixture();
  KDL::ChainIdSolver_RNE rne(f.oracle.chain, KDL::Vector(0, 0, -9.81));
  KDL::ChainDynParam dyn(f.oracle.chain, KDL::Vector(0, 0, -9.81));
  KDL::Wrenches fext(f.oracle.chain.getNrOfSegments(), KDL::Wrench::Zero());
  KDL::JntArray tau(18);
  KDL::JntSpaceInertiaMatrix H(18);
  ChainData d;
  Matrix18d D_crba, D_wo;
  for (int s = 0; s < kStates; ++s) {
    if (rne.CartToJnt(f.q18[s], f.qd18[s], f.qdd18[s], fext, tau) < 0 ||
        dyn.JntToMass(f.q18[s], H) < 0) {
      disagree("KDL itself (solver error)", NAN);
    }
    inverseDynamics(f.chain, d, f.ours[s].q, f.ours[s].qd, f.ours[s].qdd);
    Vector18d id;
    id << d.ground.force_S_N, d.ground.moment_S_Nm, d.torque_Nm;
    const double id_diff = id.allFinite() ? (id - tau.data).cwiseAbs().maxCoeff() : NAN;
    if (!(id_diff < 1e-9)) disagree("inverseDynamics", id_diff);
    inertiaMatrix(f.chain, d, f.ours[s].q, D_crba);
    const double crba_diff = D_crba.allFinite() ? (D_crba - H.data).cwiseAbs().maxCoeff() : NAN;
    if (!(crba_diff < 1e-12)) disagree("inertiaMatrix", crba_diff);
    inertiaMatrixWalkerOrin(f.chain, d, f.ours[s].q, D_wo);
    const double wo_diff = D_wo.allFinite() ? (D_wo - H.data).cwiseAbs().maxCoeff() : NAN;
    if (!(wo_diff < 1e-12)) disagree("inertiaMatrixWalkerOrin", wo_diff);
  }
}

// --- inverse dynamics with the ground wrench -------------------------------------------

void BM_Ours_InverseDynamics(benchmark::State& state) {
  const Fixture& f = fixture();
  ChainData d;
  int s = 0;
  for (auto _ : state) {
    const test::RandomState& x = f.ours[s++ & (kStates - 1)];
    inverseDynamics(f.chain, d, x.q, x.qd, x.qdd);
    benchmark::DoNotOptimize(d.torque_Nm.data());
    benchmark::DoNotOptimize(d.ground.force_S_N.data());
    benchmark::DoNotOptimize(d.ground.moment_S_Nm.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Ours_InverseDynamics);

// All 18x36 partial derivatives of the same outputs, with the values and the poses (analytic,
// the default): for the gait problem's exact gradients; compare with 36 extra
// inverse-dynamics calls per state that central differences would cost.
void BM_Ours_InverseDynamicsDerivatives(benchmark::State& state) {
  const Fixture& f = fixture();
  ChainData d;
  InverseDynamicsDerivatives out;
  int s = 0;
  for (auto _ : state) {
    const test::RandomState& x = f.ours[s++ & (kStates - 1)];
    inverseDynamicsDerivatives(f.chain, d, x.q, x.qd, x.qdd, out);
    benchmark::DoNotOptimize(out.d_dq.data());
    benchmark::DoNotOptimize(out.d_dqd.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Ours_InverseDynamicsDerivatives);

// The same by dual numbers with 24 directions for q and qd (the test oracle), for scale.
void BM_Ours_InverseDynamicsDerivativesDual(benchmark::State& state) {
  const Fixture& f = fixture();
  DerivativeWorkspace ws;
  InverseDynamicsDerivatives out;
  int s = 0;
  for (auto _ : state) {
    const test::RandomState& x = f.ours[s++ & (kStates - 1)];
    inverseDynamicsDerivativesDual(f.chain, ws, x.q, x.qd, x.qdd, out);
    benchmark::DoNotOptimize(out.d_dq.data());
    benchmark::DoNotOptimize(out.d_dqd.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Ours_InverseDynamicsDerivativesDual);

void BM_Kdl_RNE(benchmark::State& state) {
  const Fixture& f = fixture();
  KDL::ChainIdSolver_RNE rne(f.oracle.chain, KDL::Vector(0, 0, -9.81));
  KDL::Wrenches fext(f.oracle.chain.getNrOfSegments(), KDL::Wrench::Zero());
  KDL::JntArray tau(18);
  int s = 0;
  for (auto _ : state) {
    const int i = s++ & (kStates - 1);
    benchmark::DoNotOptimize(rne.CartToJnt(f.q18[i], f.qd18[i], f.qdd18[i], fext, tau));
    benchmark::DoNotOptimize(tau.data.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Kdl_RNE);

// --- the 18x18 inertia matrix D ---------------------------------------------------------

void BM_Ours_D_CRBA(benchmark::State& state) {
  const Fixture& f = fixture();
  ChainData d;
  Matrix18d D;
  int s = 0;
  for (auto _ : state) {
    inertiaMatrix(f.chain, d, f.ours[s++ & (kStates - 1)].q, D);
    benchmark::DoNotOptimize(D.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Ours_D_CRBA);

void BM_Ours_D_WalkerOrin(benchmark::State& state) {
  const Fixture& f = fixture();
  ChainData d;
  Matrix18d D;
  int s = 0;
  for (auto _ : state) {
    inertiaMatrixWalkerOrin(f.chain, d, f.ours[s++ & (kStates - 1)].q, D);
    benchmark::DoNotOptimize(D.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Ours_D_WalkerOrin);

void BM_Kdl_JntToMass(benchmark::State& state) {
  const Fixture& f = fixture();
  KDL::ChainDynParam dyn(f.oracle.chain, KDL::Vector(0, 0, -9.81));
  KDL::JntSpaceInertiaMatrix H(18);
  int s = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(dyn.JntToMass(f.q18[s++ & (kStates - 1)], H));
    benchmark::DoNotOptimize(H.data.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Kdl_JntToMass);

// --- forward kinematics, for scale ------------------------------------------------------

void BM_Ours_ForwardKinematics(benchmark::State& state) {
  const Fixture& f = fixture();
  ChainData d;
  int s = 0;
  for (auto _ : state) {
    forwardKinematics(f.chain, d, f.ours[s++ & (kStates - 1)].q);
    benchmark::DoNotOptimize(d.X_S_body.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Ours_ForwardKinematics);

void BM_Kdl_FkPos(benchmark::State& state) {
  const Fixture& f = fixture();
  KDL::ChainFkSolverPos_recursive fk(f.oracle.chain);
  KDL::Frame X;
  int s = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(fk.JntToCart(f.q18[s++ & (kStates - 1)], X));
    benchmark::DoNotOptimize(&X);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Kdl_FkPos);

}  // namespace
}  // namespace gs::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  gs::bench::checkAgreement();
  benchmark::AddCustomContext("engine_and_bench_flags", GAITSTUDIO_BENCH_FLAGS);
  benchmark::AddCustomContext("kdl", "the distribution's liborocos-kdl build in both programs");
  benchmark::AddCustomContext("compiler", __VERSION__);
  benchmark::AddCustomContext("states", std::to_string(gs::bench::kStates) + " random, fixed seed");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
