#pragma once
// The independent oracle: a KDL chain built straight from urdfdom's parse of the same URDF,
// with KDL's own frame and inertia arithmetic, sharing no code with the engine.
//
// Chain layout (18 joints): six massless virtual joints at the stance sole origin
// (TransX, TransY, TransZ, RotX, RotY, RotZ, all at zero position), a fixed segment carrying
// the stance foot, then the 12 leg joints from the stance ankle to the swing ankle (the
// stance leg's joints reversed), then a fixed segment to the swing sole.
// ChainIdSolver_RNE's efforts of the virtual joints are the ground wrench on the stance
// foot (force, then moment about the sole origin, in S); JntToMass is the full 18x18 D.

#include <map>
#include <string>
#include <vector>

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/tree.hpp>

namespace gs::test {

struct KdlOracle {
  KDL::Chain chain;                      ///< 18 joints as above
  std::vector<std::string> joint_names;  ///< the 12 leg joints in chain order
  KDL::Tree tree;                        ///< kdl_parser's tree of the URDF (plain tree walk)
};

/// Builds the oracle for `urdf_path` rooted at `stance_sole` ("r_sole" or "l_sole").
KdlOracle buildKdlOracle(const std::string& urdf_path, const std::string& stance_sole);

/// A sole frame S fixed in a URDF link (for robots whose URDF has no sole frame).
struct OracleSole {
  std::string link;
  KDL::Frame X_link_sole = KDL::Frame::Identity();
};

/// The same for any humanoid: the chain runs from `stance` to `swing`, and every movable
/// joint off it is held at its position in `locked` (rad or m; 0 if absent; floating and
/// planar joints at their origin), its subtree's inertia composed by KDL's own arithmetic
/// through the joint's pose at that position: nothing of the engine's merge is used.
KdlOracle buildKdlOracle(const std::string& urdf_path, const OracleSole& stance,
                         const OracleSole& swing, const std::map<std::string, double>& locked);

}  // namespace gs::test
