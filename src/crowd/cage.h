// A cage (thesis §4.3, docs/crowd.md): a simple polygon around part of the
// crowd — on the ground plane (space cage, metres) or in the time-track
// plane (time cage: x = reference time in seconds, y = track row) — and its
// constrained Delaunay triangulation, on which the deformation energy
// lives. The boundary vertices come first; optional interior (Steiner)
// vertices on a regular grid follow. By default there are none: the thesis
// counts cage vertices as the polygon's (table 4.2), and the deformation,
// the snapback QCQP and their cost live on those alone.
#pragma once

#include <array>
#include <vector>

#include "crowd/scene.h"

namespace troupe::crowd {

struct CageMesh {
  std::vector<Vec2> vertices;                 // #N rest positions: #m boundary (CCW) then interior
  int boundary_count = 0;                     // #m
  std::vector<std::array<int, 3>> triangles;  // #T counter-clockwise triangles (vertex indices)
  std::vector<std::array<int, 2>> edges;      // #E unique triangle edges (i < j), boundary and interior
};

struct TriangulateOptions {
  // Spacing of the interior grid of Steiner vertices (same unit as the
  // boundary); 0 = automatic (about the mean boundary edge length), at
  // most two per boundary vertex. Negative (the default) adds none.
  double interior_spacing = -1;
};

// Constrained Delaunay triangulation of the cage polygon (CGAL). Throws
// base::Error when the polygon has fewer than 3 vertices, a non-finite
// or repeated vertex, intersecting edges (naming them) or no area. A
// clockwise polygon is accepted and reversed in the result.
CageMesh triangulate_cage(const std::vector<Vec2>& boundary, const TriangulateOptions& options = {});

// Per-edge length ratios ‖v̂_i − v̂_j‖ / ‖v_i − v_j‖ of a deformed mesh
// (#E, in edge order). `deformed` has #N vertices.
std::vector<double> edge_ratios(const CageMesh& mesh, const std::vector<Vec2>& deformed);

}  // namespace troupe::crowd
