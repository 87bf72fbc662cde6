#include "ui/render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gs::ui {
namespace {

QVector3D toQ(const Eigen::Vector3d& v) {
  return QVector3D(float(v.x()), float(v.y()), float(v.z()));
}
constexpr double kMaxPitch_rad = std::numbers::pi / 2 - 0.01;

}  // namespace

Eigen::Vector3d Camera::eye_W_m() const {
  const double cp = std::cos(pitch_rad);
  return target_W_m + distance_m * Eigen::Vector3d(cp * std::cos(yaw_rad), cp * std::sin(yaw_rad),
                                                   std::sin(pitch_rad));
}

QMatrix4x4 Camera::view() const {
  QMatrix4x4 m;
  m.lookAt(toQ(eye_W_m()), toQ(target_W_m), QVector3D(0, 0, 1));
  return m;
}

QMatrix4x4 Camera::projection(QSize size_px) const {
  QMatrix4x4 m;
  const double aspect = size_px.height() > 0 ? double(size_px.width()) / size_px.height() : 1.0;
  // The near plane follows the distance so the depth buffer keeps its precision near the robot.
  m.perspective(float(fov_y_deg), float(aspect), float(distance_m * 0.01),
                float(distance_m * 100.0));
  return m;
}

void Camera::orbit(double dx_px, double dy_px, double radians_per_px) {
  yaw_rad -= dx_px * radians_per_px;
  pitch_rad = std::clamp(pitch_rad + dy_px * radians_per_px, -kMaxPitch_rad, kMaxPitch_rad);
}

void Camera::pan(double dx_px, double dy_px, int height_px) {
  // Metres per pixel at the target's depth.
  const double m_per_px =
      2.0 * distance_m * std::tan(fov_y_deg * std::numbers::pi / 360.0) / std::max(1, height_px);
  const Eigen::Vector3d back = (eye_W_m() - target_W_m).normalized();
  const Eigen::Vector3d right = Eigen::Vector3d::UnitZ().cross(back).normalized();
  const Eigen::Vector3d up = back.cross(right);
  target_W_m += m_per_px * (-dx_px * right + dy_px * up);
}

void Camera::zoom(double steps) {
  distance_m = std::clamp(distance_m * std::pow(0.85, steps), 1e-3, 1e3);
}

void Camera::frame(const Eigen::AlignedBox3d& box, double aspect) {
  if (box.isEmpty()) return;
  target_W_m = box.center();
  const double radius = std::max(0.5 * box.diagonal().norm(), 1e-3);
  const double half_fov = fov_y_deg * std::numbers::pi / 360.0;
  // The narrower of the two view angles decides.
  const double half_fov_x = std::atan(std::tan(half_fov) * std::max(aspect, 1e-3));
  distance_m = std::clamp(1.0 * radius / std::sin(std::min(half_fov, half_fov_x)), 1e-3, 1e3);
}

}  // namespace gs::ui
