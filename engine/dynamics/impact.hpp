#pragma once
// Impulsive impact at touchdown (paper section 2.4, eqs. 13–21): the swing sole lands flat
// and sticks (inelastic), the old stance foot takes off (the "rear foot takes off" case, the
// only valid one for SPEJBL).

#include "dynamics/dynamics.hpp"

namespace gs {

struct ImpactResult {
  /// Velocity just before: [0 (3); 0 (3); qd-], the stance foot at rest (eq. 17).
  Vector18d V_minus;
  /// Velocity just after, in the V ordering of dynamics.hpp: the old stance foot's twist
  /// (velocity of the S origin, angular velocity, both in S), then the joint rates qd+.
  Vector18d V_plus;
  /// Impulse exerted by the ground on the landing sole, in S: linear (N s), then the moment
  /// about the landing sole's origin (N m s). This is −I_Rf of eq. 18 (the paper's I_Rf is
  /// the sole's impulse on the ground).
  Vector6d impulse_S;
  /// The landing sole's twist before impact, [v; ω] of its origin in S (what the impact stops).
  Vector6d landing_twist_minus_S;
};

/// Solves eqs. 15–19 at configuration q with joint rates qd_minus just before touchdown:
///   I_Rf = (D_fᵀ D⁻¹ D_f)⁻¹ D_fᵀ V⁻,   V⁺ = V⁻ − D⁻¹ D_f I_Rf,
/// D_f the transpose of the landing sole's 6x18 Jacobian (origin velocity and angular
/// velocity in S). Throws std::invalid_argument on non-finite input, and std::runtime_error
/// naming the cause when D or D_fᵀ D⁻¹ D_f is singular (reciprocal condition number below
/// 1e-12: a body with almost no mass or inertia).
ImpactResult impact(const StanceChain& chain, ChainData& data, const Vector12d& q,
                    const Vector12d& qd_minus);

/// 6x18 Jacobian of the swing sole with a free stance foot: [v; ω] of the swing sole origin
/// in S per unit V (paper eq. 20, expressed in S). Needs forwardKinematics at q first.
Eigen::Matrix<double, 6, kFloatingDofs> swingSoleJacobianFloating_S(const StanceChain& chain,
                                                                    const ChainData& data);

}  // namespace gs
