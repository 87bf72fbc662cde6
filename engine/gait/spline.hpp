#pragma once
// C2 cubic splines clamped at both ends (paper section 4.1, eqs. 38–39), for one scalar
// joint trajectory on [0, T] with n uniform segments: knots t_k = k T / n, values y_0 … y_n,
// end slopes s_0 = ydot(0) and s_T = ydot(T).
//
// The spline is linear in its data d = [y_0 … y_n, s_0, s_T] (n + 3 numbers), so every value,
// rate and acceleration at a time t is a fixed weight row times d. SplineBasis precomputes
// those rows once for a set of sample times; derivatives with respect to the data are then
// the rows themselves (used for exact gradients of the gait problem).

#include <vector>

#include <Eigen/Core>

namespace gs {

class SplineBasis {
 public:
  /// n >= 1 segments on [0, duration_s]; throws std::invalid_argument otherwise.
  SplineBasis(int segments, double duration_s);

  int segments() const { return n_; }
  double duration_s() const { return T_; }
  int dataSize() const { return n_ + 3; }

  /// Weight rows at time t (clamped into [0, T]): value = w_q · d, rate = w_qd · d,
  /// acceleration = w_qdd · d.
  void weights(double t, Eigen::Ref<Eigen::RowVectorXd> w_q, Eigen::Ref<Eigen::RowVectorXd> w_qd,
               Eigen::Ref<Eigen::RowVectorXd> w_qdd) const;

 private:
  int n_;
  double T_, h_;
  /// Knot second derivatives M = K d  ((n+1) x (n+3)), from the clamped C2 conditions.
  Eigen::MatrixXd K_;
};

/// Evaluates one spline directly from its data (convenience; same result as the weights).
struct SplineValue {
  double q, qd, qdd;
};
SplineValue evaluateSpline(const SplineBasis& basis, const Eigen::VectorXd& data, double t);

}  // namespace gs
