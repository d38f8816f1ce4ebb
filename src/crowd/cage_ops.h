// Editing operations on the scene's cages (thesis §4.3.1: "The cut
// operation allows the user to draw a cutting curve across any cage to
// divide it into two local cages. The user can also merge two cages,
// append a region to the selection, and crop to reduce the selection").
//
// Every operation works in the cage's own plane (ground plane in metres,
// or time-track plane in (seconds, row)), validates its input first and
// throws base::Error naming the problem; on error the scene is left
// unchanged. The enclosed points of a cage are those bind_cage finds
// (cage_binding.h: even-odd rule, boundary inside). The cages an operation
// produces are simple counter-clockwise polygons.
#pragma once

#include <array>
#include <vector>

#include "crowd/concave_hull.h"
#include "crowd/scene.h"

namespace troupe::crowd {

// The two sides of a simple polygon (≥ 3 vertices, either orientation)
// split by a polyline (#L ≥ 2 vertices) that enters and leaves it: the
// seam is the part of the polyline between the two boundary crossings.
// [0] lies on the polyline's left (seen walking from its first vertex to
// its last), [1] on its right; both are counter-clockwise and share the
// seam's vertices exactly. Parts of the polyline outside the polygon are
// ignored, and so are stretches inside shorter than 1e-4 of the polygon's
// size (the polyline grazing a corner); a crossing within 1e-9 of the
// polygon's size of a vertex uses that vertex. A polyline running along
// an edge does not cross it. Throws base::Error when the polyline has a non-finite
// vertex, does not cross the polygon (naming how often it meets the
// boundary), crosses it into more than two pieces, or runs along the
// boundary or crosses itself inside so a side is not a simple polygon.
std::array<std::vector<Vec2>, 2> split_polygon(const std::vector<Vec2>& polygon, const std::vector<Vec2>& polyline);

// Cuts cage `cage` along `polyline` into its two sides: the left side
// replaces the cage, the right one is inserted after it; returns their
// indices {cage, cage + 1}. Each enclosed point ends up in exactly one of
// them: where the seam passes within 1e-9 (of the cage's size) of a path
// point the seam is shifted by at most 1e-5 of the cage's size to that
// point's right, so it stays in the left cage. Throws for a cage index out
// of range, a cage that is not simple, a cut that misses (see
// split_polygon), or a side that encloses no point.
std::array<int, 2> cut_cage(Scene& scene, int cage, const std::vector<Vec2>& polyline);

// Replaces cages a and b (same domain, a ≠ b) by one: the concave hull of
// every point either encloses. It takes the lower index of the two, the
// other is removed; returns its index. Throws for indices out of range,
// a == b, different domains, or a cage that encloses no point.
int merge_cages(Scene& scene, int a, int b, const HullOptions& hull);

// Grows cage `cage` to the concave hull of its points and the points the
// lasso selects (selection.h; the lasso is in the cage's plane). Throws for
// an index out of range, a bad lasso, or a lasso that selects no point
// the cage does not already enclose.
void append_to_cage(Scene& scene, int cage, const std::vector<Vec2>& lasso, const HullOptions& hull);

// Shrinks cage `cage` to the concave hull of its points minus those the
// lasso selects. A hull closes gaps, so a removed point lying between kept
// ones may still be inside: the margin is halved (up to three times) until
// no removed point is, and the hull with the fewest removed points inside
// is kept; returns how many removed points it still encloses (0 = all
// removed). Throws for an index out of range, a bad
// lasso, a lasso that selects none of the cage's points, or one that
// selects all of them (delete the cage instead).
int crop_cage(Scene& scene, int cage, const std::vector<Vec2>& lasso, const HullOptions& hull);

// Removes cage `cage`; the later cages move down by one. Throws for an
// index out of range.
void delete_cage(Scene& scene, int cage);

// Unties what cage `cage` encloses from the rest of the scene (a group cut
// out to walk on its own): removes every spatial and temporal interaction
// between a point the cage encloses and one it does not. Returns how many
// it removed. Throws for an index out of range.
int untie_cage(Scene& scene, int cage);

}  // namespace troupe::crowd
