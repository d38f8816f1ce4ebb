#include "crowd/cage_transform.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/error.h"
#include "crowd/polygon.h"

namespace troupe::crowd {

long long transform_cage(Scene& scene, int cage, const GroupTransform& transform, const BindOptions& options) {
  if (cage < 0 || cage >= static_cast<int>(scene.cages.size()))
    throw base::Error("transform: no cage " + std::to_string(cage) + " (the scene has " +
                      std::to_string(scene.cages.size()) + ")");
  CageShape shape = scene.cages[static_cast<std::size_t>(cage)];
  if (signed_area2(shape.boundary) < 0) std::reverse(shape.boundary.begin(), shape.boundary.end());
  const bool space = shape.domain == CageDomain::space;
  if (!space && !transform.is_identity_in_space())
    throw base::Error("transform: cage " + std::to_string(cage) +
                      " is a time cage, which moves in time only (give time_offset or time_scale)");
  const CageBinding b = bind_cage(scene, shape, options);

  // Default pivots: the enclosed points' mean and earliest time.
  Vec2 mean;
  double first = 0;
  for (std::size_t r = 0; r < b.points.size(); ++r) {
    const PointRef p = b.points[r];
    const Character& c = scene.characters[static_cast<std::size_t>(p.character)];
    mean = mean + c.path[static_cast<std::size_t>(p.index)];
    const double t = c.time[static_cast<std::size_t>(p.index)];
    if (r == 0 || t < first) first = t;
  }
  mean = (1.0 / static_cast<double>(b.points.size())) * mean;
  const GroupTransform t = resolve_pivots(transform, mean, first);

  // New boundary and the displacement of every enclosed point.
  std::vector<Vec2> boundary = shape.boundary;
  for (Vec2& v : boundary) v = space ? transform_point(t, v) : Vec2{transform_time(t, v.x), v.y};
  std::vector<Vec2> disp(b.points.size());
  const CageDeformJob job{&b, boundary, disp, 0, {}};
  if (!job.Run()) throw base::Error("transform: the moved cage is not finite");

  Scene out = scene;
  if (space) {
    apply_cage_displacements(b, disp, out);
    if (!t.is_identity_in_time()) {
      // Times by the padding blend: t̂ = t + γ (T(t) − t).
      for (std::size_t r = 0; r < b.points.size(); ++r) {
        const PointRef p = b.points[r];
        double& x = out.characters[static_cast<std::size_t>(p.character)].time[static_cast<std::size_t>(p.index)];
        x += b.gamma[r] * (transform_time(t, x) - x);
      }
      for (std::size_t c = 0; c < out.characters.size(); ++c) {
        const Character& ch = out.characters[c];
        for (std::size_t k = 1; k < ch.time.size(); ++k)
          if (!(ch.time[k] > ch.time[k - 1]) || !std::isfinite(ch.time[k]))
            throw base::Error("transform: character " + std::to_string(c) + " (id " + std::to_string(ch.id) +
                              "): its time would stop increasing at point " + std::to_string(k) +
                              " (put the whole time track in the cage, or use less padding)");
      }
    }
  } else {
    apply_cage_displacements(b, disp, out);  // checks the times stay increasing
  }
  // Eq. 4.2's gap between two points that both moved by the full map.
  if (t.time_scale != 1)
    for (TemporalInteraction& it : out.temporal) {
      const int ra = b.row({it.a, it.i}), rb = b.row({it.b, it.j});
      if (ra >= 0 && rb >= 0 && b.gamma[static_cast<std::size_t>(ra)] == 1 &&
          b.gamma[static_cast<std::size_t>(rb)] == 1)
        it.g *= t.time_scale;
    }
  out.cages[static_cast<std::size_t>(cage)].boundary = boundary;
  if (signed_area2(scene.cages[static_cast<std::size_t>(cage)].boundary) < 0)
    std::reverse(out.cages[static_cast<std::size_t>(cage)].boundary.begin(),
                 out.cages[static_cast<std::size_t>(cage)].boundary.end());
  scene = std::move(out);
  return static_cast<long long>(b.points.size());
}

}  // namespace troupe::crowd
