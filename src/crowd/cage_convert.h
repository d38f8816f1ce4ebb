// Cage conversion between the ground plane and the time-track plane
// (thesis §4.3.1, fig. 4.2): the points a cage encloses in one domain,
// wrapped by a cage in the other, so a selection made where the crowd is
// untangled (often in time) can be edited where it is tangled (in space),
// and back.
#pragma once

#include "crowd/concave_hull.h"
#include "crowd/scene.h"

namespace troupe::crowd {

// A cage in domain `to` around the path points `from` encloses.
//  - to space: the concave hull (concave_hull.h, `hull`, metres) of the
//    enclosed points' path positions. It encloses every selected point
//    with at least margin/2 clearance, and also any other point that walks
//    through that area (a cluttered crowd may put some there).
//  - to time: when the selection is one run of frames per track on
//    adjacent rows whose time spans overlap row to row (what a space cage
//    usually selects once the tracks are sorted, track_order.h), a band
//    polygon: on each row r the time span of its run, widened by
//    min(margin, half the gap to the next unselected frame) seconds at
//    either end, between the rows' midlines (r ± 0.5; 0.4 above the top
//    row and below the bottom one). It encloses exactly the selected
//    points. Otherwise, the concave hull of the points (time, row) with
//    `hull` (the margin then in seconds and rows alike), which may also
//    enclose tracks between the selected rows.
// Throws base::Error when `from` already lies in `to`, encloses no
// point, or the hull cannot be made.
CageShape convert_cage(const Scene& scene, const CageShape& from, CageDomain to, const HullOptions& hull = {});

}  // namespace troupe::crowd
