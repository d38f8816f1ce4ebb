// Mean value coordinates (thesis eq. 4.3, Floater 2003; the robust form of
// Hormann & Floater 2006): a point p inside (or on) a polygon
// v_1..v_m gets weights λ_i ≥ 0 on convex cages, Σλ_i = 1, with
// Σ λ_i v_i = p (they reproduce linear functions), smooth inside.
#pragma once

#include "crowd/scene.h"

namespace troupe::crowd {

// λ (#m) of p with respect to the closed polygon v (#m ≥ 3). A point on an
// edge gets the edge's linear interpolation, a point on a vertex that
// vertex's indicator. Points outside the polygon get the (still affine,
// Σλ = 1) extension of the same formula. No allocation.
void mean_value_coordinates(const Vec2* v, int m, Vec2 p, double* lambda);

}  // namespace troupe::crowd
