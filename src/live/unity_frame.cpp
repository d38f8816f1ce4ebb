#include "live/unity_frame.h"

namespace troupe::live {

motion::Transform from_unity(const UnityPose& pose, double units_per_metre) {
  const motion::Vec3& p = pose.position_m;
  const motion::Quat& q = pose.rotation;
  return {motion::Quat{q.w, q.x, -q.y, -q.z}, motion::Vec3{-p.x, p.y, p.z} * units_per_metre};
}

UnityPose to_unity(const motion::Transform& t, double units_per_metre) {
  const motion::Vec3 p = t.translation / units_per_metre;
  const motion::Quat& q = t.rotation;
  return {motion::Vec3{-p.x, p.y, p.z}, motion::Quat{q.w, q.x, -q.y, -q.z}};
}

}  // namespace troupe::live
