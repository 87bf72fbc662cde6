#pragma once
// The OpenGL 3.3 core renderer of the 3D view, independent of the surface it draws on: the
// widget (GaitGlView), the offscreen renderer (renderOffscreen) and the tests call the same
// initialize() / render() with a current context.
//
// What it draws, in this order:
//  1. the ground grid on z = 0 of W (5 cm cells, a darker line every 25 cm; W's x axis red,
//     y axis green), depth tested;
//  2. the support polygon: the stance sole rectangle x ∈ [−L, 0], y ∈ [−w/2, w/2] in S, filled
//     translucent with an outline, 0.5 mm above the ground;
//  3. the meshes, one draw per visual with its model matrix X_W_visual and URDF colour,
//     Lambert + a little specular from a head light and a fixed sky light. No face culling:
//     STL files come with either winding, so the normal is turned towards the eye instead
//     (two-sided lighting), and a missing normal falls back to the face's screen-space normal;
//  4. the stick figure (chain polyline, trunk, joints as dots, the centre of mass), on top
//     of everything (no depth test), so it stays visible inside the meshes.

#include <memory>
#include <optional>
#include <vector>

#include <QColor>
#include <QSize>

#include "model/mesh.hpp"
#include "ui/render/camera.hpp"
#include "ui/render/robot_scene.hpp"

namespace gs::ui {

/// Everything one frame needs besides the camera.
struct FrameState {
  RobotPose pose;  ///< from RobotScene::poseAt
  /// A pinned reference run at the same time, drawn as a ghost: its meshes translucent and
  /// its stick figure faded, under the shown robot's.
  std::optional<RobotPose> ghost;
  /// The ground force on the stance foot at the CoP, both in W: drawn as an arrow from the
  /// CoP, `arrow_m_per_N` long per newton. Unset where the foot carries no load.
  std::optional<Eigen::Vector3d> p_W_cop_m, F_W_N;
  double arrow_m_per_N = 0.0;
  /// The CoM's path up to now (W) and, drawn on the ground, its projection.
  std::vector<Eigen::Vector3d> com_trail_W_m;
  /// The soles of the past steps (stance sole frames in W), drawn as outlines.
  std::vector<Pose> footprints_W;
  bool show_meshes = true;
  bool show_stick_figure = true;
  bool show_grid = true;
  bool show_support_polygon = true;
  double sole_length_m = 0.0;  ///< L of the support polygon (0: not drawn)
  double sole_width_m = 0.0;   ///< w
  /// The grid covers this box's ground footprint (W, m) plus a margin; empty: 1 m around 0.
  Eigen::AlignedBox3d ground_extent_W_m;
  QColor background = QColor(236, 239, 243);
};

class GaitRenderer {
 public:
  GaitRenderer();
  ~GaitRenderer();  ///< needs the context of initialize() current (or none ever made)
  GaitRenderer(const GaitRenderer&) = delete;
  GaitRenderer& operator=(const GaitRenderer&) = delete;

  /// Compiles the shaders and uploads the meshes (positions, normals, indices into one vertex
  /// and one index buffer) with the current OpenGL context. Call again to replace the meshes.
  /// Throws std::runtime_error if the context is not OpenGL ≥ 3.3 core or a shader does not
  /// compile (the log in the message).
  void initialize(const std::vector<LinkVisual>& visuals);
  bool isInitialized() const;
  /// Releases the GL objects; the context of initialize() must be current.
  void release();

  /// Draws one frame into the bound framebuffer (viewport 0, 0, size). Visuals are matched
  /// to frame.pose.X_W_visual by index; extra poses are ignored, missing ones not drawn.
  void render(QSize viewport_px, const Camera& camera, const FrameState& frame);

  /// "OpenGL 3.3 (Core Profile) Mesa …, llvmpipe" of the context initialize() ran in.
  QString glDescription() const;
  /// The first glGetError() code seen after a render() since initialize (0: none).
  unsigned firstGlError() const;

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
};

}  // namespace gs::ui
