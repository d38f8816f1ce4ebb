// Resampling a clip to another frame rate: rotations by slerp, translations
// linearly, between the two input frames around each output time.
#pragma once

#include "motion/clip.h"

namespace troupe::motion {

// Output frame i is at time i/fps; the output covers the input's duration
// (floor(duration·fps) + 1 frames). Throws Error for fps ≤ 0 or not finite,
// or an empty clip.
Clip resample(const Clip& clip, double fps);

}  // namespace troupe::motion
