#include "gait/spline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace gs {

SplineBasis::SplineBasis(int segments, double duration_s) : n_(segments), T_(duration_s) {
  if (segments < 1) {
    throw std::invalid_argument("spline: " + std::to_string(segments) +
                                " segments; at least 1 is needed");
  }
  if (!std::isfinite(duration_s) || duration_s <= 0.0) {
    throw std::invalid_argument("spline: duration " + std::to_string(duration_s) +
                                " s must be positive and finite");
  }
  h_ = T_ / n_;
  const int m = n_ + 1;
  // Second derivatives M_k at the knots of a C2 cubic spline with clamped slopes:
  //   2 M_0 + M_1 = 6/h ((y_1 - y_0)/h - s_0)
  //   M_{k-1} + 4 M_k + M_{k+1} = 6/h^2 (y_{k-1} - 2 y_k + y_{k+1})   (uniform knots)
  //   M_{n-1} + 2 M_n = 6/h (s_T - (y_n - y_{n-1})/h)
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, m);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(m, n_ + 3);  // right-hand side as rows on d
  const int s0 = n_ + 1, sT = n_ + 2;
  A(0, 0) = 2;
  A(0, 1) = 1;
  B(0, 0) = -6 / (h_ * h_);
  B(0, 1) = 6 / (h_ * h_);
  B(0, s0) = -6 / h_;
  for (int k = 1; k < n_; ++k) {
    A(k, k - 1) = 1;
    A(k, k) = 4;
    A(k, k + 1) = 1;
    B(k, k - 1) = 6 / (h_ * h_);
    B(k, k) = -12 / (h_ * h_);
    B(k, k + 1) = 6 / (h_ * h_);
  }
  A(n_, n_ - 1) = 1;
  A(n_, n_) = 2;
  B(n_, n_) = -6 / (h_ * h_);
  B(n_, n_ - 1) = 6 / (h_ * h_);
  B(n_, sT) = 6 / h_;
  K_ = A.partialPivLu().solve(B);
}

void SplineBasis::weights(double t, Eigen::Ref<Eigen::RowVectorXd> w_q,
                          Eigen::Ref<Eigen::RowVectorXd> w_qd,
                          Eigen::Ref<Eigen::RowVectorXd> w_qdd) const {
  t = std::clamp(t, 0.0, T_);
  const int k = std::min(static_cast<int>(t / h_), n_ - 1);  // segment [t_k, t_k+1]
  const double a = (t - k * h_) / h_, b = 1 - a;             // local coordinates
  // On segment k, with M the knot second derivatives:
  //   y(t)   = b y_k + a y_k+1 + h^2/6 [(b^3 - b) M_k + (a^3 - a) M_k+1]
  //   y'(t)  = (y_k+1 - y_k)/h + h/6 [-(3b^2 - 1) M_k + (3a^2 - 1) M_k+1]
  //   y''(t) = b M_k + a M_k+1
  w_q.setZero();
  w_qd.setZero();
  w_q(k) += b;
  w_q(k + 1) += a;
  w_qd(k) -= 1 / h_;
  w_qd(k + 1) += 1 / h_;
  w_q += (h_ * h_ / 6) * ((b * b * b - b) * K_.row(k) + (a * a * a - a) * K_.row(k + 1));
  w_qd += (h_ / 6) * (-(3 * b * b - 1) * K_.row(k) + (3 * a * a - 1) * K_.row(k + 1));
  w_qdd = b * K_.row(k) + a * K_.row(k + 1);
}

SplineValue evaluateSpline(const SplineBasis& basis, const Eigen::VectorXd& data, double t) {
  if (data.size() != basis.dataSize()) {
    throw std::invalid_argument("spline: " + std::to_string(data.size()) +
                                " data values, expected " + std::to_string(basis.dataSize()));
  }
  Eigen::RowVectorXd wq(basis.dataSize()), wqd(basis.dataSize()), wqdd(basis.dataSize());
  basis.weights(t, wq, wqd, wqdd);
  return {wq.dot(data), wqd.dot(data), wqdd.dot(data)};
}

}  // namespace gs
