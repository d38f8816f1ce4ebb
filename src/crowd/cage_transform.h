// Moving a cage's contents as a whole (the Small Town scene's "translating,
// rotating" of group motion clips, thesis §4.6): the cage's boundary is
// mapped by a similarity in space and an affine map in time
// (group_clip.h's GroupTransform) and the enclosed points follow through
// their cage coordinates, so the points deep inside move exactly and the
// padding blends into the parts of the paths outside (eq. 4.4 with
// padding). Eq. 4.1 holds between points that move exactly: rotation and
// uniform scale keep it.
#pragma once

#include "crowd/cage_binding.h"
#include "crowd/group_clip.h"
#include "crowd/scene.h"

namespace troupe::crowd {

// A space cage: positions by the similarity (no pivot: the mean of the
// enclosed points), times by t̂ = t + γ·(T(t) − t) (no time pivot:
// the earliest enclosed time). A time cage moves in time only: its
// boundary's x (seconds) by T, and a space part other than the identity is
// an error. Eq. 4.2's gaps between two enclosed points scale with
// time_scale. Returns the number of points moved. Throws base::Error for
// a cage index out of range, a bad transform, or a time track that would
// stop increasing; the scene is then unchanged.
long long transform_cage(Scene& scene, int cage, const GroupTransform& transform, const BindOptions& options = {});

}  // namespace troupe::crowd
