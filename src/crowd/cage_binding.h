// A cage bound to the scene (thesis §4.3.2): the path points (space cage)
// or time-track points (time cage) it encloses, each with its mean value
// coordinates λ with respect to the cage's boundary vertices and its
// padding blend γ, so a deformation of the boundary moves them:
//   p̂_k = p_k + γ_k Σ_i λ_ki (v̂_i − v_i)            (eq. 4.4 with padding)
// which equals γ_k Σ λ_ki v̂_i + (1 − γ_k) p_k because Σλ = 1, Σλv = p.
// Time cages move time only: t̂_k = t_k + γ_k Σ_i μ_ki (û_i − u_i)_x.
#pragma once

#include <span>
#include <vector>

#include "crowd/scene.h"

namespace troupe::crowd {

struct BindOptions {
  // Padding depth L (metres along the path for space cages, seconds along
  // the time track for time cages): points closer than L (along their own
  // path) to where it crosses the cage boundary blend out with an
  // ease-in/out of L′/L. Negative = half of each path's own arc length
  // (duration for time cages), the thesis's default. 0 = no padding.
  double padding = -1;
};

struct CageBinding {
  CageDomain domain = CageDomain::space;
  std::vector<Vec2> rest;              // #m boundary vertices at bind time (space: metres; time: (s, row))
  std::vector<PointRef> points;        // #E enclosed points, by character then index
  std::vector<Vec2> base;              // #E their positions at bind time (time cages: (t, row))
  std::vector<double> gamma;           // #E padding blend in [0, 1]
  std::vector<float> weights;          // #E × #m row-major: γ_k λ_ki
  std::vector<long long> char_offset;  // #C + 1 offsets into row_of
  std::vector<int> row_of;             // #P: row in `points` of each scene path point, −1 when not enclosed

  int boundary_count() const { return static_cast<int>(rest.size()); }
  int enclosed() const { return static_cast<int>(points.size()); }
  // Row of a path point, or −1 when the cage does not enclose it.
  int row(PointRef p) const { return row_of[static_cast<std::size_t>(char_offset[p.character] + p.index)]; }
  // λ·γ of one enclosed point (#m).
  const float* weights_of(int row) const { return weights.data() + static_cast<std::size_t>(row) * rest.size(); }
};

// Finds the enclosed points of `shape` in the scene and their coordinates.
// Throws base::Error when the cage encloses no point or the padding is
// not finite.
CageBinding bind_cage(const Scene& scene, const CageShape& shape, const BindOptions& options = {});

// Displacement (or, for time cages, time shift in its x) of every enclosed
// point for a new boundary v̂ (#m): d_k = Σ_i γ_k λ_ki (v̂_i − v_i).
// Rows are split over `threads` workers (0 = all cores); the result does
// not depend on the split. The job contract (docs/architecture.md): spans in
// and out, Validate() says whether they fit, Run() validates first and
// allocates nothing, for any cage size.
struct CageDeformJob {
  const CageBinding* binding = nullptr;
  std::span<const Vec2> deformed;  // input: #m new boundary positions (finite)
  std::span<Vec2> out;             // output: #E displacements
  int threads = 0;
  // Optional (space cages): also write base + displacement straight into
  // these path points (#E, row order; cage_point_slots), in the same pass.
  // Empty = do not write.
  std::span<Vec2* const> write_to;

  // A binding, #m finite boundary vertices, #E outputs and #E or no slots.
  bool Validate() const;
  // Returns false (and writes nothing) when Validate() fails.
  bool Run() const;
};

// Where each enclosed point of a space cage lives in `scene` (#E, row
// order), for CageDeformJob::write_to. Valid while the scene's paths are
// not resized or reallocated.
std::vector<Vec2*> cage_point_slots(const CageBinding& binding, Scene& scene);

// Writes base + displacement into the scene's paths (space) or time tracks
// (time). Throws base::Error if a time track would stop increasing
// (the scene is then unchanged).
void apply_cage_displacements(const CageBinding& binding, const std::vector<Vec2>& displacement, Scene& scene);

// Where a point lies in the cage's plane: its path position (space) or
// (time, track row) (time).
Vec2 cage_plane_position(const Scene& scene, CageDomain domain, PointRef p);

}  // namespace troupe::crowd
