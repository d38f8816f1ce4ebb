// An orbit camera for the studio's 3D views (`troupe view`, the crowd
// editor's 3D view) and the 4×4 matrices it makes. Plain math, no OpenGL;
// lengths in centimetres, angles in radians, Y up.
#pragma once

#include <array>

#include "motion/vec.h"

namespace troupe::gui {

// 4×4 matrix, column-major as OpenGL reads it: element (row r, column c) is m[4c + r].
using Mat4 = std::array<double, 16>;
Mat4 multiply(const Mat4& a, const Mat4& b);
// a · (p, 1): homogeneous (x, y, z, w).
std::array<double, 4> transform_point(const Mat4& a, const motion::Vec3& p);

// A camera circling a target point: the eye sits `distance` from `target`
// in the direction given by yaw (about +Y) and pitch (above the horizontal).
// yaw 0, pitch 0: the eye on the +Z side, looking towards −Z, +X to the right.
struct OrbitCamera {
  motion::Vec3 target{0, 90, 0};  // the point looked at, cm
  double yaw = 0;                 // radians about +Y (right-handed: +90° moves the eye from +Z to +X)
  double pitch = 0.3;             // radians above the horizontal, |pitch| ≤ kMaxPitch (> 0: looking down)
  double distance = 500;          // eye to target, cm, in [kMinDistance, kMaxDistance]
  double fov_y = 0.785398;        // vertical field of view, radians (45°)

  static constexpr double kMaxPitch = 1.55;                       // radians, just under 90° (the view never flips)
  static constexpr double kMinDistance = 10, kMaxDistance = 1e5;  // cm

  motion::Vec3 eye() const;                   // cm
  motion::Vec3 forward() const;               // unit, eye → target
  motion::Vec3 right() const;                 // unit, horizontal, to the right on screen
  motion::Vec3 up() const;                    // unit, up on screen (right × up = −forward)
  Mat4 view() const;                          // world → eye coordinates
  Mat4 projection(double aspect) const;       // eye → clip space; aspect = width ÷ height
  Mat4 view_projection(double aspect) const;  // projection · view
  // Normalised device coordinates of a world point: x right, y up, both in
  // [−1, 1] inside the view, z depth in [−1, 1]. False when the point is
  // behind the eye (ndc is then not set).
  bool project(const motion::Vec3& world, double aspect, motion::Vec3& ndc) const;
  // Pixels of the view's viewport per cm at one cm in front of the eye
  // (a point d cm away and s cm wide covers s · pixels_per_cm_at_unit(h) / d pixels).
  double pixels_per_cm_at_unit(double viewport_height_px) const;

  void orbit(double dyaw, double dpitch);  // radians; pitch clamped to ±kMaxPitch
  void zoom(double factor);                // distance ÷ factor (> 1: closer), clamped
  // How far the target moves for a mouse motion of (dx, dy) pixels in a
  // viewport `viewport_height_px` pixels high, so the scene follows the mouse.
  motion::Vec3 pan_delta(double dx, double dy, double viewport_height_px) const;
};

}  // namespace troupe::gui
