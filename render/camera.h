#pragma once
// OrbitCamera: the viewer's camera. It circles a target point at a distance, with yaw about world z
// (z is up, as in CAD) and pitch above the xy plane. Left drag orbits, right/middle drag pans in the
// view plane, the wheel zooms (changes the distance). Pure math: no GL, so it is unit-testable.

#include "core/common/vec.h"
#include "render/math.h"

namespace prismcad::render {

struct CameraOptions {
  double fovy_degrees = 35.0;      ///< vertical field of view
  double orbit_speed = 0.008;      ///< radians per pixel of drag
  double zoom_factor = 1.15;       ///< distance multiplier per wheel step
  double min_pitch = -1.55, max_pitch = 1.55;  ///< radians, short of the poles
};

class OrbitCamera {
 public:
  explicit OrbitCamera(CameraOptions opt = {}) : opt_(opt) {}

  /// Frames the box so it fills the view; keeps the current direction.
  void fit(const Box3d& box);
  /// Drag by (dx, dy) pixels.
  void orbit(double dx, double dy);
  /// Pans by (dx, dy) pixels in a viewport `height` pixels tall.
  void pan(double dx, double dy, double height);
  /// Positive steps zoom in.
  void zoom(double steps);
  /// Standard views: sets yaw/pitch.
  void set_view(double yaw, double pitch) { yaw_ = yaw; pitch_ = pitch; }

  Vec3d eye() const;
  const Vec3d& target() const { return target_; }
  double distance() const { return distance_; }
  double yaw() const { return yaw_; }
  double pitch() const { return pitch_; }
  Mat4 view() const;
  Mat4 projection(double aspect) const;

 private:
  CameraOptions opt_;
  Vec3d target_{0, 0, 0};
  double distance_ = 3.0;
  double yaw_ = 0.785398;    // iso-like start: 45 degrees about z
  double pitch_ = 0.6155;    // and about 35 degrees up
  double radius_ = 1.0;      // of the fitted box, for clip planes
};

}  // namespace prismcad::render
