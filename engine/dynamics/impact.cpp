#include "dynamics/impact.hpp"

#include "dynamics/impact_kernel.hpp"

namespace gs {

Eigen::Matrix<double, 6, kFloatingDofs> swingSoleJacobianFloating_S(const StanceChain& chain,
                                                                    const ChainData& d) {
  return detail::swingSoleJacobianFloatingT(chain, d);
}

ImpactResult impact(const StanceChain& chain, ChainData& d, const Vector12d& q,
                    const Vector12d& qd_minus) {
  detail::requireFinite(chain, q, "q");
  detail::requireFinite(chain, qd_minus, "qd_minus");
  detail::ImpactSystemT<double> sys;
  const detail::ImpactT<double> r = detail::impactT(chain, d, q, qd_minus, sys);
  detail::requireSolvableImpact(chain, sys);
  ImpactResult out;
  out.V_minus << Vector6d::Zero(), qd_minus;
  out.V_plus = r.V_plus;
  out.impulse_S = r.impulse_S;
  out.landing_twist_minus_S = r.landing_twist_minus_S;
  return out;
}

}  // namespace gs
