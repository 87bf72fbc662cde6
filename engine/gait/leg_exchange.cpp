#include "gait/leg_exchange.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "model/symmetry.hpp"

namespace gs {
namespace {

constexpr double kTol = 1e-9;  // mass properties: PreparedStudy hands over a mirror-averaged chain
constexpr double kGeometryTol = kMirrorGeometryTolerance_m;

std::string str(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

}  // namespace

LegExchange LegExchange::build(const Model& model, const StanceChain& chain) {
  const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();  // mirror y -> -y
  const std::vector<Pose> W = model.zeroPosePoses();                 // in the root frame
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(model.source() +
                                ": not left-right symmetric about the root's y = 0 plane, so the "
                                "mirrored half step does not apply: " +
                                what);
  };
  LegExchange e;
  for (int i = 0; i < kChainJoints; ++i) {
    const Joint& a = model.joints()[chain.joints()[i].urdf_joint];
    const Joint& b = model.joints()[chain.joints()[kChainJoints - 1 - i].urdf_joint];
    const Pose Xa = W[a.parent_link] * a.X_parent_joint, Xb = W[b.parent_link] * b.X_parent_joint;
    if ((Xb.p_AB - M * Xa.p_AB).norm() > kGeometryTol) {
      fail("joint '" + b.name + "' sits at " + str(Xb.p_AB) + ", the mirror of '" + a.name +
           "' is " + str(M * Xa.p_AB));
    }
    // An axis is a pseudo-vector: its mirror image is −M a.
    const Eigen::Vector3d mirrored = -(M * (Xa.R_AB * a.axis_J));
    const Eigen::Vector3d axis_b = Xb.R_AB * b.axis_J;
    const double s = mirrored.dot(axis_b) >= 0 ? 1.0 : -1.0;
    if ((mirrored - s * axis_b).norm() > kGeometryTol) {
      fail("joint '" + b.name + "' turns about " + str(axis_b) + ", not about the mirror of '" +
           a.name + "''s axis " + str(mirrored));
    }
    e.sigma_[i] = s;
    e.E_(i, kChainJoints - 1 - i) = s;
  }
  // Bodies k and 12 − k mirror onto each other (mass, COM, inertia), in the root frame.
  for (int k = 0; k < kChainBodies; ++k) {
    const ChainBody& a = chain.bodies()[k];
    const ChainBody& b = chain.bodies()[kChainBodies - 1 - k];
    const int la = model.linkIndex(a.name), lb = model.linkIndex(b.name);
    const Pose Wa = W[la] * chain.frames()[la].X_body_link.inverse();
    const Pose Wb = W[lb] * chain.frames()[lb].X_body_link.inverse();
    const Eigen::Vector3d ca = Wa * a.p_B_com_m, cb = Wb * b.p_B_com_m;
    const Eigen::Matrix3d Ia = Wa.R_AB * a.I_com_B_kgm2 * Wa.R_AB.transpose();
    const Eigen::Matrix3d Ib = Wb.R_AB * b.I_com_B_kgm2 * Wb.R_AB.transpose();
    if (std::abs(a.mass_kg - b.mass_kg) > kTol) {
      fail("body '" + b.name + "' weighs " + std::to_string(b.mass_kg) + " kg, '" + a.name + "' " +
           std::to_string(a.mass_kg) + " kg");
    }
    if ((cb - M * ca).norm() > kTol) {
      fail("the centre of mass of '" + b.name + "' " + str(cb) + " is not the mirror of '" +
           a.name + "''s " + str(ca));
    }
    if ((Ib - M * Ia * M).cwiseAbs().maxCoeff() > kTol) {
      fail("the inertia of '" + b.name + "' is not the mirror of '" + a.name + "''s");
    }
  }
  const Pose& Sa = W[model.linkIndex(chain.stanceSole())];
  const Pose& Sb = W[model.linkIndex(chain.swingSole())];
  if ((Sb.p_AB - M * Sa.p_AB).norm() > kGeometryTol ||
      (Sb.R_AB - M * Sa.R_AB * M).cwiseAbs().maxCoeff() > kGeometryTol) {
    fail("sole '" + chain.swingSole() + "' is not the mirror of '" + chain.stanceSole() + "'");
  }
  return e;
}

}  // namespace gs
