#include "gui/orbit_camera.h"
#include "base/math.h"

#include <algorithm>
#include <cmath>

namespace troupe::gui {

using motion::Vec3;

namespace {
using base::kPi;
}  // namespace

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k)
        s += a[static_cast<std::size_t>(4 * k + row)] * b[static_cast<std::size_t>(4 * c + k)];
      r[static_cast<std::size_t>(4 * c + row)] = s;
    }
  return r;
}

std::array<double, 4> transform_point(const Mat4& a, const Vec3& p) {
  std::array<double, 4> r{};
  for (std::size_t row = 0; row < 4; ++row) r[row] = a[row] * p.x + a[4 + row] * p.y + a[8 + row] * p.z + a[12 + row];
  return r;
}

Vec3 OrbitCamera::eye() const {
  const double cp = std::cos(pitch);
  return target + Vec3{cp * std::sin(yaw), std::sin(pitch), cp * std::cos(yaw)} * distance;
}

Vec3 OrbitCamera::forward() const {
  const double cp = std::cos(pitch);
  return -Vec3{cp * std::sin(yaw), std::sin(pitch), cp * std::cos(yaw)};
}

Vec3 OrbitCamera::right() const { return {std::cos(yaw), 0, -std::sin(yaw)}; }

Vec3 OrbitCamera::up() const { return motion::cross(right(), forward()); }

Mat4 OrbitCamera::view() const {
  const Vec3 r = right(), u = up(), f = forward(), e = eye();
  return {r.x,
          u.x,
          -f.x,
          0,  //
          r.y,
          u.y,
          -f.y,
          0,  //
          r.z,
          u.z,
          -f.z,
          0,  //
          -motion::dot(r, e),
          -motion::dot(u, e),
          motion::dot(f, e),
          1};
}

Mat4 OrbitCamera::projection(double aspect) const {
  const double near = std::max(1.0, 0.02 * distance), far = 10 * distance + 5000;
  const double f = 1 / std::tan(0.5 * fov_y);
  const double a = aspect > 0 && std::isfinite(aspect) ? aspect : 1;
  Mat4 m{};
  m[0] = f / a;
  m[5] = f;
  m[10] = (far + near) / (near - far);
  m[11] = -1;
  m[14] = 2 * far * near / (near - far);
  return m;
}

Mat4 OrbitCamera::view_projection(double aspect) const { return multiply(projection(aspect), view()); }

bool OrbitCamera::project(const Vec3& world, double aspect, Vec3& ndc) const {
  const auto c = transform_point(view_projection(aspect), world);
  if (!(c[3] > 1e-9)) return false;
  ndc = {c[0] / c[3], c[1] / c[3], c[2] / c[3]};
  return true;
}

double OrbitCamera::pixels_per_cm_at_unit(double viewport_height_px) const {
  return viewport_height_px / (2 * std::tan(0.5 * fov_y));
}

void OrbitCamera::orbit(double dyaw, double dpitch) {
  if (!std::isfinite(dyaw) || !std::isfinite(dpitch)) return;
  yaw = std::remainder(yaw + dyaw, 2 * kPi);
  pitch = std::clamp(pitch + dpitch, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::zoom(double factor) {
  if (!(factor > 0) || !std::isfinite(factor)) return;
  distance = std::clamp(distance / factor, kMinDistance, kMaxDistance);
}

Vec3 OrbitCamera::pan_delta(double dx, double dy, double viewport_height_px) const {
  if (!(viewport_height_px > 0) || !std::isfinite(dx) || !std::isfinite(dy)) return {};
  const double cm_per_px = 2 * distance * std::tan(0.5 * fov_y) / viewport_height_px;
  return (right() * -dx + up() * dy) * cm_per_px;
}

}  // namespace troupe::gui
