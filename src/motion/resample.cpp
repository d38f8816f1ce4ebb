#include "motion/resample.h"

#include <cmath>
#include <string>

#include "base/error.h"
#include "motion/quat.h"

namespace troupe::motion {

Clip resample(const Clip& clip, double fps) {
  if (!std::isfinite(fps) || fps <= 0)
    throw base::Error("resample: frame rate must be positive, got " + std::to_string(fps));
  if (clip.frame_count() == 0) throw base::Error("resample: the clip has no frames");
  const double duration = clip.duration();
  // A tolerance of a thousandth of a frame: files store rounded frame times
  // (0.0333333 for 1/30 s), and 30 frames at 30 fps must still become 59 at 60.
  const auto out_frames = static_cast<long long>(std::floor(duration * fps + 1e-3)) + 1;
  if (out_frames > 100000000LL)
    throw base::Error("resample: " + std::to_string(out_frames) + " output frames is too many");

  Clip out;
  out.skeleton = clip.skeleton;
  out.frame_time = 1.0 / fps;
  const int J = clip.joint_count();
  const int last = clip.frame_count() - 1;
  out.rotations.reserve(static_cast<std::size_t>(out_frames) * static_cast<std::size_t>(J));
  out.translations.reserve(out.rotations.capacity());
  for (long long i = 0; i < out_frames; ++i) {
    const double src = std::min(static_cast<double>(i) / fps / clip.frame_time, static_cast<double>(last));
    const int f0 = static_cast<int>(std::floor(src));
    const int f1 = f0 < last ? f0 + 1 : last;
    const double t = src - f0;
    for (int j = 0; j < J; ++j) {
      out.rotations.push_back(slerp(clip.rotation(f0, j), clip.rotation(f1, j), t));
      out.translations.push_back(clip.translation(f0, j) * (1 - t) + clip.translation(f1, j) * t);
    }
  }
  return out;
}

}  // namespace troupe::motion
