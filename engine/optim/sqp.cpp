#include "optim/sqp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace gs {

// ---- The subproblem: Goldfarb & Idnani's dual active-set method ---------------------------
//
// In the method's own convention every row is nᵀd + b ≥ 0 (an equality nᵀd + b = 0):
//   a row of AI:     n = −aᵢ, b = −cᵢ     (aᵢ d + cᵢ ≤ 0)
//   a lower bound j: n = e_j, b = −lo_j  (d_j ≥ lo_j)
//   an upper bound j: n = −e_j, b = hi_j (d_j ≤ hi_j)
// With B = L Lᵀ and J = L⁻ᵀ, the method keeps J·Q (Q orthogonal) and an upper triangular R
// such that the active normals N satisfy Lᵀ... (Goldfarb & Idnani 1983, §3): the step into
// the null space of the active normals is z = J₂ J₂ᵀ n, the change of the multipliers
// r = R⁻¹ J₁ᵀ n. From the unconstrained minimiser, each step adds a violated row (a full
// step) or drops the active row whose multiplier reaches zero first (a partial step); every
// iterate is dual feasible, and the first primal feasible one is the solution.

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
/// A row is violated when its slack nᵀd + b is below −this × (1 + |b|): rows are scaled to
/// order 1, and far from activity (|b| large, a bad start) rounding grows with |b|.
constexpr double kViolation = 1e-12;
bool violated(double slack, double b) {
  return slack < -kViolation * (1.0 + std::abs(b));
}

struct ActiveSet {
  int n = 0;
  Eigen::MatrixXd J, R;
  Eigen::VectorXd u;     // u[0..iq): the active rows' multipliers; u[iq]: the entering row's
  std::vector<int> ids;  // the active rows: an equality k as −1 − k, else the row's index
  int iq = 0;
  double r_norm = 1.0;

  /// J's columns rotated so that Jᵀn has zeros below position iq, then R's new column.
  /// False when n is (numerically) a combination of the active normals.
  bool add(Eigen::VectorXd& dv) {
    for (int j = n - 1; j >= iq + 1; --j) {
      double cc = dv[j - 1], ss = dv[j];
      const double h = std::sqrt(cc * cc + ss * ss);
      if (h == 0.0) continue;
      dv[j] = 0.0;
      ss /= h;
      cc /= h;
      if (cc < 0.0) {
        cc = -cc;
        ss = -ss;
        dv[j - 1] = -h;
      } else {
        dv[j - 1] = h;
      }
      const double xny = ss / (1.0 + cc);
      for (int k = 0; k < n; ++k) {
        const double t1 = J(k, j - 1), t2 = J(k, j);
        J(k, j - 1) = t1 * cc + t2 * ss;
        J(k, j) = xny * (t1 + J(k, j - 1)) - t2;
      }
    }
    ++iq;
    R.col(iq - 1).head(iq) = dv.head(iq);
    if (std::abs(dv[iq - 1]) <= kEps * r_norm) {
      R.col(iq - 1).setZero();
      --iq;
      return false;
    }
    r_norm = std::max(r_norm, std::abs(dv[iq - 1]));
    return true;
  }

  /// Removes the active row at position `pos`; the entering row's multiplier u[iq] moves
  /// down with the others.
  void drop(int pos) {
    for (int i = pos; i < iq - 1; ++i) {
      ids[static_cast<size_t>(i)] = ids[static_cast<size_t>(i) + 1];
      u[i] = u[i + 1];
      R.col(i) = R.col(i + 1);
    }
    u[iq - 1] = u[iq];
    u[iq] = 0.0;
    ids.pop_back();
    R.col(iq - 1).setZero();
    --iq;
    for (int j = pos; j < iq; ++j) {  // R is Hessenberg from column pos: rotate it back
      double cc = R(j, j), ss = R(j + 1, j);
      const double h = std::sqrt(cc * cc + ss * ss);
      if (h == 0.0) continue;
      cc /= h;
      ss /= h;
      R(j + 1, j) = 0.0;
      if (cc < 0.0) {
        R(j, j) = -h;
        cc = -cc;
        ss = -ss;
      } else {
        R(j, j) = h;
      }
      const double xny = ss / (1.0 + cc);
      for (int k = j + 1; k < iq; ++k) {
        const double t1 = R(j, k), t2 = R(j + 1, k);
        R(j, k) = t1 * cc + t2 * ss;
        R(j + 1, k) = xny * (t1 + R(j, k)) - t2;
      }
      for (int k = 0; k < n; ++k) {
        const double t1 = J(k, j), t2 = J(k, j + 1);
        J(k, j) = t1 * cc + t2 * ss;
        J(k, j + 1) = xny * (J(k, j) + t1) - t2;
      }
    }
  }

  /// dv = Jᵀ np, z = J₂ dv₂ (the primal step direction), r = R⁻¹ dv₁ (the multipliers').
  void directions(const Eigen::VectorXd& np, Eigen::VectorXd& dv, Eigen::VectorXd& z,
                  Eigen::VectorXd& r) const {
    dv.noalias() = J.transpose() * np;
    z.noalias() = J.rightCols(n - iq) * dv.tail(n - iq);
    r.head(iq) = R.topLeftCorner(iq, iq).triangularView<Eigen::Upper>().solve(dv.head(iq));
  }
};

}  // namespace

QpSolution solveQp(const QpProblem& p) {
  QpSolution out;
  const Eigen::MatrixXd& B = *p.B;
  const Eigen::VectorXd& g = *p.g;
  const int n = static_cast<int>(g.size());
  const int me = p.AE != nullptr ? static_cast<int>(p.AE->rows()) : 0;
  const int mi = p.AI != nullptr ? static_cast<int>(p.AI->rows()) : 0;
  out.lambda_E = Eigen::VectorXd::Zero(me);
  out.lambda_I = Eigen::VectorXd::Zero(mi);

  const Eigen::LLT<Eigen::MatrixXd> llt(B);
  if (llt.info() != Eigen::Success) {
    out.status = QpSolution::Status::NotPositiveDefinite;
    return out;
  }
  ActiveSet s;
  s.n = n;
  // J = L⁻ᵀ
  s.J = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n)).transpose();
  s.R = Eigen::MatrixXd::Zero(n, n);
  s.u = Eigen::VectorXd::Zero(n + 1);
  // The unconstrained minimiser d = −B⁻¹ g.
  Eigen::VectorXd d = -(s.J * (s.J.transpose() * g));
  Eigen::VectorXd np(n), dv(n), z(n), r(n + 1);

  // Row k of the method's list: 0 … mi−1 AI's rows, then n lower and n upper bounds.
  auto normal = [&](int k, Eigen::VectorXd& v) {
    if (k < mi) {
      v = -p.AI->row(k).transpose();
    } else if (k < mi + n) {
      v.setZero();
      v[k - mi] = 1.0;
    } else {
      v.setZero();
      v[k - mi - n] = -1.0;
    }
  };
  auto slack = [&](int k) {
    if (k < mi) return -((*p.cI)[k] + p.AI->row(k).dot(d));
    if (k < mi + n) return d[k - mi] - p.lo[k - mi];
    return p.hi[k - mi - n] - d[k - mi - n];
  };
  auto boundOffset = [&](int k) { return k < mi + n ? p.lo[k - mi] : p.hi[k - mi - n]; };

  // The equalities first, each a full step (they are never dropped).
  for (int k = 0; k < me; ++k) {
    np = p.AE->row(k).transpose();
    const double bk = (*p.cE)[k];
    s.directions(np, dv, z, r);
    // zᵀn = |J₂ᵀn|², exactly ≥ 0 and free of B's scale.
    const double zn = dv.tail(n - s.iq).squaredNorm();
    const double res = np.dot(d) + bk;
    if (zn <= kEps * dv.squaredNorm()) {  // a combination of those before it
      if (std::abs(res) <= 1e-9 * (1.0 + std::abs(bk))) continue;
      out.status = QpSolution::Status::Infeasible;
      return out;
    }
    const double t2 = -res / zn;
    d += t2 * z;
    s.u.head(s.iq) -= t2 * r.head(s.iq);
    s.u[s.iq] = t2;
    s.ids.push_back(-1 - k);
    if (!s.add(dv)) {
      s.ids.pop_back();
      out.status = QpSolution::Status::Infeasible;
      return out;
    }
    ++out.steps;
  }
  const int meq_active = s.iq;

  const int total = mi + 2 * n;
  std::vector<char> active(static_cast<size_t>(total), 0), watched(static_cast<size_t>(mi), 0);
  // The rows of AI looked at between full checks, gathered into one matrix so that their
  // slacks at each step are one matrix-vector product.
  std::vector<int> watch;
  watch.reserve(p.hint.size() + 64);
  for (int k : p.hint) {
    if (k >= 0 && k < mi && !watched[static_cast<size_t>(k)]) {
      watched[static_cast<size_t>(k)] = 1;
      watch.push_back(k);
    }
  }
  RowMatrix AW;
  Eigen::VectorXd cW, sW;
  auto gather = [&](size_t from) {
    const auto rows = static_cast<Eigen::Index>(watch.size());
    AW.conservativeResize(rows, n);
    cW.conservativeResize(rows);
    for (size_t w = from; w < watch.size(); ++w) {
      AW.row(static_cast<Eigen::Index>(w)) = p.AI->row(watch[w]);
      cW[static_cast<Eigen::Index>(w)] = (*p.cI)[watch[w]];
    }
  };
  gather(0);
  std::vector<int> bound_rows;  // the finite bounds
  for (int j = 0; j < n; ++j) {
    if (std::isfinite(p.lo[j])) bound_rows.push_back(mi + j);
    if (std::isfinite(p.hi[j])) bound_rows.push_back(mi + n + j);
  }
  Eigen::VectorXd all_slack;
  const int max_steps = 20 * (n + 50) + 4 * mi;
  while (true) {
    // The most violated row being watched: slack −(aᵢ d + cᵢ).
    int pick = -1;
    double worst = 0.0;
    if (!watch.empty()) {
      sW.noalias() = AW * d;
      for (size_t w = 0; w < watch.size(); ++w) {
        const double c = cW[static_cast<Eigen::Index>(w)];
        const double v = -(sW[static_cast<Eigen::Index>(w)] + c);
        if (v < worst && violated(v, c) && !active[static_cast<size_t>(watch[w])]) {
          worst = v;
          pick = watch[w];
        }
      }
    }
    for (int k : bound_rows) {
      if (active[static_cast<size_t>(k)]) continue;
      const double v = slack(k);
      if (v < worst && violated(v, boundOffset(k))) {
        worst = v;
        pick = k;
      }
    }
    if (pick < 0) {
      // Every watched row holds: check them all; the violated ones are watched from now on.
      ++out.full_checks;
      const size_t before = watch.size();
      if (mi > 0) {
        all_slack.noalias() = -(*p.AI * d);
        all_slack -= *p.cI;
        for (int k = 0; k < mi; ++k) {
          if (violated(all_slack[k], (*p.cI)[k]) && !watched[static_cast<size_t>(k)] &&
              !active[static_cast<size_t>(k)]) {
            watched[static_cast<size_t>(k)] = 1;
            watch.push_back(k);
          }
        }
      }
      if (watch.size() == before) break;
      gather(before);
      continue;
    }
    // Bring row `pick` in: partial steps drop rows until the full step is possible.
    s.u[s.iq] = 0.0;
    while (true) {
      if (++out.steps > max_steps) {
        out.status = QpSolution::Status::Stalled;
        return out;
      }
      normal(pick, np);
      s.directions(np, dv, z, r);
      double t1 = std::numeric_limits<double>::infinity();
      int drop_at = -1;
      for (int k = meq_active; k < s.iq; ++k) {
        if (r[k] > 0.0) {
          const double t = s.u[k] / r[k];
          if (t < t1) {
            t1 = t;
            drop_at = k;
          }
        }
      }
      // The full step: the row's slack to 0 along z (zᵀn = |J₂ᵀn|²; a slack that rounding
      // has already brought to ≥ 0 gives the step 0, and the row is added with its multiplier).
      const double sp = slack(pick);
      const double zn = dv.tail(n - s.iq).squaredNorm();
      const bool moves = zn > kEps * dv.squaredNorm();
      const double t2 = moves ? std::max(0.0, -sp / zn) : std::numeric_limits<double>::infinity();
      const double t = std::min(t1, t2);
      if (!std::isfinite(t)) {  // no step: the rows contradict each other
        out.status = QpSolution::Status::Infeasible;
        return out;
      }
      if (!moves) {  // a dual step: the row's normal is in the active normals' span
        s.u.head(s.iq) -= t * r.head(s.iq);
        s.u[s.iq] += t;
        active[static_cast<size_t>(s.ids[static_cast<size_t>(drop_at)])] = 0;
        s.drop(drop_at);
        continue;
      }
      d += t * z;
      s.u.head(s.iq) -= t * r.head(s.iq);
      s.u[s.iq] += t;
      if (t2 <= t1) {  // the full step: the row becomes active
        s.ids.push_back(pick);
        if (!s.add(dv)) {
          s.ids.pop_back();
          out.status = QpSolution::Status::Stalled;
          return out;
        }
        active[static_cast<size_t>(pick)] = 1;
        break;
      }
      // A partial step: the row whose multiplier reached 0 leaves; the entering row keeps
      // its multiplier u[iq] (> 0) and is added at the next pass, however small its slack.
      active[static_cast<size_t>(s.ids[static_cast<size_t>(drop_at)])] = 0;
      s.drop(drop_at);
    }
  }
  out.status = QpSolution::Status::Solved;
  out.d = d;
  for (int k = 0; k < s.iq; ++k) {
    const int id = s.ids[static_cast<size_t>(k)];
    if (id < 0) {
      out.lambda_E[-1 - id] = -s.u[k];
    } else if (id < mi) {
      out.lambda_I[id] = s.u[k];
      out.active.push_back(id);
    }
  }
  return out;
}

// ---- The outer iteration ------------------------------------------------------------------

Sqp::Sqp(unsigned n)
    : n_(n),
      lower_(n, -std::numeric_limits<double>::infinity()),
      upper_(n, std::numeric_limits<double>::infinity()) {}

void Sqp::setBounds(std::vector<double> lower, std::vector<double> upper) {
  if (lower.size() != n_ || upper.size() != n_)
    throw std::invalid_argument("Sqp::setBounds: the bounds' size is not the variables'");
  for (unsigned i = 0; i < n_; ++i)
    if (!(lower[i] <= upper[i]))
      throw std::invalid_argument("Sqp::setBounds: a lower bound above its upper bound");
  lower_ = std::move(lower);
  upper_ = std::move(upper);
}
void Sqp::setObjective(SqpObjective f, void* data) {
  f_ = f;
  f_data_ = data;
}
void Sqp::setInequalities(SqpRows c, void* data, unsigned m, double tol) {
  c_ = c;
  c_data_ = data;
  mi_ = m;
  tol_ = std::max(tol_, tol);
}
void Sqp::setEqualities(SqpRows h, void* data, unsigned m, double tol) {
  h_ = h;
  h_data_ = data;
  me_ = m;
  tol_ = std::max(tol_, tol);
}

namespace {

/// Everything the callbacks give at one point.
struct Point {
  Eigen::VectorXd x, g, cI, cE;
  RowMatrix AI, AE;
  double f = 0;
  bool has_gradients = false;
  void resize(int n, int mi, int me) {
    x.resize(n);
    g.resize(n);
    cI.resize(mi);
    cE.resize(me);
    AI.resize(mi, n);
    AE.resize(me, n);
  }
};

double maxViolation(const Point& p) {
  double v = 0;
  if (p.cI.size() > 0) v = std::max(v, p.cI.maxCoeff());
  if (p.cE.size() > 0) v = std::max(v, p.cE.cwiseAbs().maxCoeff());
  return v;
}

/// NLopt's relative stopping test on f (nlopt_stop_ftol): |new − old| below tol × the mean
/// magnitude, or exactly equal.
bool relativelyEqual(double a, double b, double tol) {
  if (!std::isfinite(a) || !std::isfinite(b)) return false;
  return std::abs(b - a) < tol * 0.5 * (std::abs(a) + std::abs(b)) || (tol > 0 && a == b);
}

}  // namespace

SqpEnd Sqp::optimize(std::vector<double>& x_io, double& f_out) {
  if (x_io.size() != n_) throw std::invalid_argument("Sqp::optimize: x has the wrong size");
  if (f_ == nullptr) throw std::invalid_argument("Sqp::optimize: no objective");
  stop_ = false;
  stats_ = {};
  const int n = static_cast<int>(n_), mi = static_cast<int>(mi_), me = static_cast<int>(me_);
  const Eigen::Map<const Eigen::VectorXd> lower(lower_.data(), n), upper(upper_.data(), n);
  Point cur, trial;
  cur.resize(n, mi, me);
  trial.resize(n, mi, me);
  for (int i = 0; i < n; ++i)
    cur.x[i] = std::clamp(x_io[static_cast<size_t>(i)], lower_[i], upper_[i]);

  auto evaluate = [&](Point& p, bool gradients, bool same_point) {
    if (!same_point) ++stats_.evaluations;
    p.f = f_(n_, p.x.data(), gradients ? p.g.data() : nullptr, f_data_);
    if (mi_ > 0) c_(mi_, p.cI.data(), n_, p.x.data(), gradients ? p.AI.data() : nullptr, c_data_);
    if (me_ > 0) h_(me_, p.cE.data(), n_, p.x.data(), gradients ? p.AE.data() : nullptr, h_data_);
    p.has_gradients = gradients;
  };
  auto finish = [&](SqpEnd end) {
    for (int i = 0; i < n; ++i) x_io[static_cast<size_t>(i)] = cur.x[i];
    f_out = cur.f;
    return end;
  };

  evaluate(cur, true, false);
  if (stop_) return finish(SqpEnd::ForcedStop);

  Eigen::MatrixXd B = Eigen::MatrixXd::Identity(n, n);
  int since_reset = 0;  // iterations since B was last the identity
  // A fresh quasi-Newton model, once per stall: false when B is the identity already.
  auto resetModel = [&] {
    if (since_reset == 0) return false;
    B.setIdentity();
    since_reset = 0;
    ++stats_.hessian_resets;
    return true;
  };
  Eigen::VectorXd rI = Eigen::VectorXd::Zero(mi), rE = Eigen::VectorXd::Zero(me);
  bool penalties_set = false;
  std::vector<int> last_active;
  // The relaxed subproblem's matrices (an inconsistent linearisation), kept between uses.
  Eigen::MatrixXd B1;
  Eigen::VectorXd g1, cE1;
  RowMatrix AI1, AE1;
  Eigen::VectorXd s(n), y(n), Bs(n), grad_L_old(n), grad_L_new(n);
  constexpr double kWatchMargin = 0.05;  // rows within this (scaled) of activity are watched
  constexpr double kRelaxWeight = 100.0;
  constexpr double kArmijo = 0.1;
  constexpr int kLineSearchSteps = 10;

  while (true) {
    if (stats_.evaluations >= max_eval_) return finish(SqpEnd::MaxEval);
    // The subproblem at cur.
    QpProblem qp;
    qp.B = &B;
    qp.g = &cur.g;
    qp.AI = &cur.AI;
    qp.cI = &cur.cI;
    qp.AE = &cur.AE;
    qp.cE = &cur.cE;
    qp.lo = lower - cur.x;
    qp.hi = upper - cur.x;
    qp.hint = last_active;
    for (int k = 0; k < mi; ++k)
      if (cur.cI[k] >= -kWatchMargin) qp.hint.push_back(k);
    QpSolution sol = solveQp(qp);
    ++stats_.iterations;
    stats_.qp_steps += sol.steps;
    stats_.qp_full_checks += sol.full_checks;
    if (sol.status == QpSolution::Status::NotPositiveDefinite) {
      if (!resetModel()) return finish(SqpEnd::Failure);
      continue;
    }
    double relax = 0.0;  // ζ of the relaxed subproblem
    if (sol.status != QpSolution::Status::Solved) {
      // Inconsistent rows (Kraft's remedy): one more variable ζ ∈ [0, 1] scales back the
      // violated inequality rows and every equality row, aᵢ d + (1 − ζ) cᵢ ≤ 0, at the cost
      // ½ ρ ζ² + ρ ζ. ζ = 1, d = 0 is feasible.
      ++stats_.relaxed_subproblems;
      B1 = Eigen::MatrixXd::Zero(n + 1, n + 1);
      B1.topLeftCorner(n, n) = B;
      B1(n, n) = kRelaxWeight;
      g1.resize(n + 1);
      g1.head(n) = cur.g;
      g1[n] = kRelaxWeight;
      // (Blocks of an empty matrix are not formed: its data pointer is null.)
      AI1.resize(mi, n + 1);
      if (mi > 0) {
        AI1.leftCols(n) = cur.AI;
        AI1.col(n) = -cur.cI.cwiseMax(0.0);
      }
      AE1.resize(me, n + 1);
      if (me > 0) {
        AE1.leftCols(n) = cur.AE;
        AE1.col(n) = -cur.cE;
      }
      QpProblem q1 = qp;
      q1.B = &B1;
      q1.g = &g1;
      q1.AI = &AI1;
      q1.AE = &AE1;
      q1.lo.conservativeResize(n + 1);
      q1.hi.conservativeResize(n + 1);
      q1.lo[n] = 0.0;
      q1.hi[n] = 1.0;
      sol = solveQp(q1);
      stats_.qp_steps += sol.steps;
      stats_.qp_full_checks += sol.full_checks;
      if (sol.status != QpSolution::Status::Solved) {
        if (resetModel()) continue;
        return finish(SqpEnd::Failure);
      }
      relax = std::clamp(sol.d[n], 0.0, 1.0);
      sol.d.conservativeResize(n);
    }
    last_active = sol.active;
    const Eigen::VectorXd& d = sol.d;
    const double viol = maxViolation(cur);
    const double d_norm = d.cwiseAbs().maxCoeff();
    if (d_norm <= 1e-14 * (1.0 + cur.x.cwiseAbs().maxCoeff())) {
      if (viol <= tol_) return finish(SqpEnd::Stationary);
      // Infeasible, and the linearisation offers no step (a point that cannot be evaluated
      // gives zero gradients): as far as this iteration gets, not a spin to the limit.
      if (resetModel()) continue;
      return finish(SqpEnd::Roundoff);
    }

    // The L1 merit function φ = f + Σ r |h| + Σ r max(c, 0), its weights at least the
    // multipliers (Powell's update), and its derivative along d.
    if (!penalties_set) {
      rI = sol.lambda_I.cwiseAbs();
      rE = sol.lambda_E.cwiseAbs();
      penalties_set = true;
    } else {
      rI = sol.lambda_I.cwiseAbs().cwiseMax(0.5 * (rI + sol.lambda_I.cwiseAbs()));
      rE = sol.lambda_E.cwiseAbs().cwiseMax(0.5 * (rE + sol.lambda_E.cwiseAbs()));
    }
    auto merit = [&](const Point& p) {
      double phi = p.f;
      if (mi > 0) phi += rI.dot(p.cI.cwiseMax(0.0));
      if (me > 0) phi += rE.dot(p.cE.cwiseAbs());
      return phi;
    };
    const double phi0 = merit(cur);
    double penalty0 = 0;
    if (mi > 0) penalty0 += rI.dot(cur.cI.cwiseMax(0.0));
    if (me > 0) penalty0 += rE.dot(cur.cE.cwiseAbs());
    const double D = cur.g.dot(d) - (1.0 - relax) * penalty0;

    double alpha = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < kLineSearchSteps; ++ls) {
      trial.x = (cur.x + alpha * d).cwiseMax(lower).cwiseMin(upper);
      evaluate(trial, ls == 0, false);
      if (stop_) return finish(SqpEnd::ForcedStop);
      const double phi = merit(trial);
      // Armijo's test on the merit function; along a direction that is not one of descent
      // (rounding near a solution) a strict decrease at least.
      if (std::isfinite(phi) && (D < 0 ? phi - phi0 <= kArmijo * alpha * D : phi < phi0)) {
        accepted = true;
        break;
      }
      if (stats_.evaluations >= max_eval_) return finish(SqpEnd::MaxEval);
      // The minimiser of the quadratic through φ0, φ0' = D and φ(α), kept in [0.1, 0.5] α.
      double next = 0.1 * alpha;
      if (std::isfinite(phi) && D < 0) {
        const double curv = phi - phi0 - D * alpha;
        if (curv > 0)
          next = std::clamp(-D * alpha * alpha / (2.0 * curv), 0.1 * alpha, 0.5 * alpha);
      }
      alpha = next;
    }
    if (!accepted) {
      // No decrease along d: with a fresh quasi-Newton model once more, else this is as far
      // as the iteration gets.
      if (resetModel()) continue;
      return finish(SqpEnd::Roundoff);
    }
    if (!trial.has_gradients) {
      evaluate(trial, true, true);
      if (stop_) return finish(SqpEnd::ForcedStop);
    }
    // The damped BFGS update (Powell 1978) of B with s = x₊ − x and y the change of the
    // Lagrangian's gradient at the subproblem's multipliers.
    s = trial.x - cur.x;
    grad_L_old = cur.g;
    grad_L_new = trial.g;
    for (int k : sol.active) {
      grad_L_old += sol.lambda_I[k] * cur.AI.row(k).transpose();
      grad_L_new += sol.lambda_I[k] * trial.AI.row(k).transpose();
    }
    if (me > 0) {
      grad_L_old.noalias() += cur.AE.transpose() * sol.lambda_E;
      grad_L_new.noalias() += trial.AE.transpose() * sol.lambda_E;
    }
    y = grad_L_new - grad_L_old;
    Bs.noalias() = B * s;
    const double sBs = s.dot(Bs);
    if (sBs > 0 && std::isfinite(sBs) && y.allFinite()) {
      double sy = s.dot(y);
      if (sy < 0.2 * sBs) {
        const double theta = 0.8 * sBs / (sBs - sy);
        y = theta * y + (1.0 - theta) * Bs;
        sy = s.dot(y);
      }
      if (sy > 0) {
        B.noalias() -= (Bs * Bs.transpose()) / sBs;
        B.noalias() += (y * y.transpose()) / sy;
        B = 0.5 * (B + B.transpose()).eval();
        ++since_reset;
      }
    }
    const double f_old = cur.f;
    std::swap(cur, trial);  // trial now holds the previous iterate
    if (maxViolation(cur) <= tol_) {
      if (relativelyEqual(f_old, cur.f, ftol_rel_)) return finish(SqpEnd::FtolReached);
      // NLopt 2.7's nlopt_stop_x: the step's L1 norm below xtol_rel × the point's.
      if ((cur.x - trial.x).lpNorm<1>() < xtol_rel_ * cur.x.lpNorm<1>())
        return finish(SqpEnd::XtolReached);
    }
  }
}

}  // namespace gs
