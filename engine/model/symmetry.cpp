#include "model/symmetry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gs {
namespace {

std::string str(const Eigen::Vector3d& v, const char* unit) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ") " << unit;
  return s.str();
}

std::string num(double v, const char* unit) {
  std::ostringstream s;
  s << v << " " << unit;
  return s.str();
}

}  // namespace

std::string SymmetryReport::summary() const {
  std::ostringstream s;
  s << (symmetrised ? "mirror-averaged" : "not symmetrised");
  if (!largest.empty()) {
    const Asymmetry& a = largest.front();
    s << "; largest asymmetry ";
    if (a.quantity == "mass" || a.quantity == "centre of mass" || a.quantity == "inertia") {
      s << a.relative * 100 << " %";
    } else {
      s << a.relative << " m";
    }
    s << " (" << a.quantity << " of " << a.where << ")";
  } else {
    s << "; exactly symmetric";
  }
  return s.str();
}

Vector12d mirrorSigns(const Model& model, const StanceChain& chain) {
  const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
  const std::vector<Pose> W = model.zeroPosePoses();
  Vector12d sigma;
  for (int i = 0; i < kChainJoints; ++i) {
    const Joint& a = model.joints()[chain.joints()[i].urdf_joint];
    const Joint& b = model.joints()[chain.joints()[kChainJoints - 1 - i].urdf_joint];
    const Eigen::Vector3d mirrored =
        -(M * (W[a.parent_link].R_AB * a.X_parent_joint.R_AB * a.axis_J));
    const Eigen::Vector3d axis_b = W[b.parent_link].R_AB * b.X_parent_joint.R_AB * b.axis_J;
    sigma(i) = mirrored.dot(axis_b) >= 0 ? 1.0 : -1.0;
  }
  return sigma;
}

StanceChain symmetrise(const Model& model, const StanceChain& chain, SymmetryReport* out) {
  const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
  const std::vector<Pose> W = model.zeroPosePoses();
  std::vector<Asymmetry> mass_diffs, geometry_diffs;
  auto note = [](std::vector<Asymmetry>& into, double rel, std::string where, std::string quantity,
                 std::string a, std::string b) {
    if (rel > 0)
      into.push_back({std::move(where), std::move(quantity), std::move(a), std::move(b), rel});
  };
  // Geometry: joint origins and axes (as the leg exchange reads them), and the soles.
  for (int i = 0; i < kChainJoints; ++i) {
    const Joint& a = model.joints()[chain.joints()[i].urdf_joint];
    const Joint& b = model.joints()[chain.joints()[kChainJoints - 1 - i].urdf_joint];
    const Pose Xa = W[a.parent_link] * a.X_parent_joint, Xb = W[b.parent_link] * b.X_parent_joint;
    const std::string where = "joints '" + a.name + "' / '" + b.name + "'";
    note(geometry_diffs, (Xb.p_AB - M * Xa.p_AB).norm(), where, "joint origin", str(Xa.p_AB, "m"),
         str(Xb.p_AB, "m"));
    const Eigen::Vector3d mirrored = -(M * (Xa.R_AB * a.axis_J));
    const Eigen::Vector3d axis_b = Xb.R_AB * b.axis_J;
    const double sgn = mirrored.dot(axis_b) >= 0 ? 1.0 : -1.0;
    note(geometry_diffs, (mirrored - sgn * axis_b).norm(), where, "axis",
         str(Xa.R_AB * a.axis_J, ""), str(axis_b, ""));
  }
  {
    const Pose& Sa = W[model.linkIndex(chain.stanceSole())];
    const Pose& Sb = W[model.linkIndex(chain.swingSole())];
    const double d =
        std::max((Sb.p_AB - M * Sa.p_AB).norm(), (Sb.R_AB - M * Sa.R_AB * M).cwiseAbs().maxCoeff());
    note(geometry_diffs, d, "soles '" + chain.stanceSole() + "' / '" + chain.swingSole() + "'",
         "sole", str(Sa.p_AB, "m"), str(Sb.p_AB, "m"));
  }
  // Mass properties, in the root frame.
  struct RootBody {
    double m;
    Eigen::Vector3d c;
    Eigen::Matrix3d I;
    Pose W;
  };
  std::array<RootBody, kChainBodies> rb;
  for (int k = 0; k < kChainBodies; ++k) {
    const ChainBody& b = chain.bodies()[k];
    const int l = model.linkIndex(b.name);
    const Pose Wb = W[l] * chain.frames()[l].X_body_link.inverse();
    rb[k] = {b.mass_kg, Wb * b.p_B_com_m, Wb.R_AB * b.I_com_B_kgm2 * Wb.R_AB.transpose(), Wb};
  }
  std::array<ChainBody, kChainBodies> avg = chain.bodies();
  for (int k = 0; k < kChainBodies; ++k) {
    const int p = kChainBodies - 1 - k;
    const RootBody &a = rb[k], &b = rb[p];
    const std::string where =
        k == p ? "the trunk '" + chain.bodies()[k].name + "' (its own mirror)"
               : "bodies '" + chain.bodies()[k].name + "' / '" + chain.bodies()[p].name + "'";
    if (k <= p) {
      note(mass_diffs, std::abs(a.m - b.m) / std::max(a.m, b.m), where, "mass", num(a.m, "kg"),
           num(b.m, "kg"));
      // The COM's scale: its distance from the body frame's origin, or the body's radius of
      // gyration (its size), whichever is larger; 1 cm at least.
      const double gyration = std::sqrt(std::max(a.I.trace() / (2 * a.m), b.I.trace() / (2 * b.m)));
      const double c_scale =
          std::max({(a.c - a.W.p_AB).norm(), (b.c - b.W.p_AB).norm(), gyration, 0.01});
      note(mass_diffs, (a.c - M * b.c).norm() / c_scale, where, "centre of mass", str(a.c, "m"),
           str(M * b.c, "m (mirrored)"));
      const double i_scale = std::max(a.I.cwiseAbs().maxCoeff(), b.I.cwiseAbs().maxCoeff());
      note(mass_diffs, (a.I - M * b.I * M).cwiseAbs().maxCoeff() / i_scale, where, "inertia",
           num(a.I.cwiseAbs().maxCoeff(), "kg m^2 (largest entry)"),
           num(b.I.cwiseAbs().maxCoeff(), "kg m^2"));
    }
    const double m = 0.5 * (a.m + b.m);
    const Eigen::Vector3d c = 0.5 * (a.c + M * b.c);
    const Eigen::Matrix3d I = 0.5 * (a.I + M * b.I * M);
    avg[k].mass_kg = m;
    avg[k].p_B_com_m = a.W.inverse() * c;
    avg[k].I_com_B_kgm2 = a.W.R_AB.transpose() * I * a.W.R_AB;
  }
  auto largestFirst = [](std::vector<Asymmetry>& v) {
    std::sort(v.begin(), v.end(),
              [](const Asymmetry& x, const Asymmetry& y) { return x.relative > y.relative; });
  };
  largestFirst(mass_diffs);
  largestFirst(geometry_diffs);
  SymmetryReport r;
  r.largest_mass_relative = mass_diffs.empty() ? 0.0 : mass_diffs.front().relative;
  r.largest_geometry_m = geometry_diffs.empty() ? 0.0 : geometry_diffs.front().relative;
  const bool geometry_bad = r.largest_geometry_m > kMirrorGeometryTolerance_m;
  const bool mass_bad = r.largest_mass_relative > kMirrorMassTolerance;
  const std::vector<Asymmetry>& shown =
      geometry_bad || mass_diffs.empty() ? geometry_diffs : mass_diffs;
  for (size_t i = 0; i < shown.size() && i < 5; ++i) r.largest.push_back(shown[i]);
  if (geometry_bad || mass_bad) {
    std::ostringstream msg;
    msg << model.source()
        << ": not left-right symmetric about the trunk's y = 0 plane beyond the tolerance ("
        << (geometry_bad ? "geometry to " : "mass properties to ")
        << (geometry_bad ? kMirrorGeometryTolerance_m : kMirrorMassTolerance * 100)
        << (geometry_bad ? " m" : " %") << "); the largest differences:";
    for (const Asymmetry& a : r.largest) {
      if ((geometry_bad && a.relative <= kMirrorGeometryTolerance_m) ||
          (!geometry_bad && a.relative <= kMirrorMassTolerance))
        break;
      msg << " " << a.quantity << " of " << a.where << ": " << a.a << " against " << a.b << " ("
          << (geometry_bad ? a.relative : a.relative * 100) << (geometry_bad ? " m" : " %") << ");";
    }
    msg << " the half-step gait mirrors one step onto the next, so it needs a symmetric robot (a "
           "full-cycle gait "
           "for asymmetric robots is not done yet)";
    if (out) *out = r;  // what was measured, for a caller that shows it (inspect)
    throw std::invalid_argument(msg.str());
  }
  // An exactly symmetric robot (SPEJBL) keeps its chain bit for bit.
  if (r.largest_mass_relative <= 1e-12) {
    if (out) *out = r;
    return chain;
  }
  r.symmetrised = true;
  if (out) *out = r;
  return chain.withMassProperties(avg);
}

}  // namespace gs
