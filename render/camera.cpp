#include "render/camera.h"

#include <algorithm>
#include <cmath>

namespace prismcad::render {

void OrbitCamera::fit(const Box3d& box) {
  if (box.empty()) return;
  target_ = box.center();
  radius_ = std::max(1e-9, 0.5 * norm(box.size()));
  double half = opt_.fovy_degrees * M_PI / 360.0;
  distance_ = radius_ / std::sin(half) * 1.05;
}

void OrbitCamera::orbit(double dx, double dy) {
  yaw_ -= dx * opt_.orbit_speed;
  pitch_ = std::clamp(pitch_ + dy * opt_.orbit_speed, opt_.min_pitch, opt_.max_pitch);
}

Vec3d OrbitCamera::eye() const {
  Vec3d dir{std::cos(pitch_) * std::cos(yaw_), std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_)};
  return target_ + dir * distance_;
}

void OrbitCamera::pan(double dx, double dy, double height) {
  Vec3d f = normalized(target_ - eye());
  Vec3d right = normalized(cross(f, Vec3d{0, 0, 1}));
  Vec3d up = cross(right, f);
  double world_per_pixel = 2.0 * distance_ * std::tan(opt_.fovy_degrees * M_PI / 360.0) / std::max(1.0, height);
  target_ += (right * (-dx) + up * dy) * world_per_pixel;
}

void OrbitCamera::zoom(double steps) { distance_ = std::max(1e-6, distance_ / std::pow(opt_.zoom_factor, steps)); }

Mat4 OrbitCamera::view() const { return look_at(eye(), target_, {0, 0, 1}); }

Mat4 OrbitCamera::projection(double aspect) const {
  double znear = std::max(distance_ - 4 * radius_, distance_ * 0.01);
  double zfar = distance_ + 4 * radius_;
  return perspective(opt_.fovy_degrees * M_PI / 180.0, aspect, znear, zfar);
}

}  // namespace prismcad::render
