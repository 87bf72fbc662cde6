#pragma once
// An orbit camera about a target point in the world frame W (z up): the eye sits at
// distance d from the target, at azimuth yaw about z (from +x towards +y) and elevation pitch
// above the ground plane. No GL: it only makes matrices, so widget, offscreen renderer and
// tests share it.

#include <QMatrix4x4>
#include <QSize>

#include <Eigen/Geometry>

namespace gs::ui {

struct Camera {
  double yaw_rad =
      -1.1;  ///< eye azimuth about W's z, from +x (−1.1: front right of a robot walking along +x)
  double pitch_rad = 0.35;  ///< eye elevation above the ground plane, clamped to ±(π/2 − 0.01)
  double distance_m = 1.0;  ///< eye to target
  Eigen::Vector3d target_W_m = Eigen::Vector3d::Zero();
  double fov_y_deg = 35.0;  ///< vertical field of view

  Eigen::Vector3d eye_W_m() const;
  /// World → eye (OpenGL convention: the eye looks along its −z, W's z appears up).
  QMatrix4x4 view() const;
  /// Eye → clip for a viewport of `size_px` (near/far from the distance).
  QMatrix4x4 projection(QSize size_px) const;

  /// Turns about the target: yaw and pitch change by `radians_per_px` per pixel dragged.
  void orbit(double dx_px, double dy_px, double radians_per_px = 0.01);
  /// Moves the target in the view plane so the point under the cursor follows a drag of
  /// (dx, dy) pixels in a viewport `height_px` high.
  void pan(double dx_px, double dy_px, int height_px);
  /// Multiplies the distance by 0.85^steps (steps > 0 come closer), within [1 mm, 1 km].
  void zoom(double steps);
  /// Keeps yaw and pitch, aims at the box's centre and moves back until the box's bounding
  /// sphere fills the view with a margin (for a viewport of aspect ≥ `aspect`).
  void frame(const Eigen::AlignedBox3d& box_W_m, double aspect = 1.0);
};

}  // namespace gs::ui
