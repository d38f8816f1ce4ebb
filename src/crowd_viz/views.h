// The two views of a crowd picture (render.h): each fills in `pic` (what was
// drawn, the mapping to pixels) and returns the PNG bytes. The options are
// checked and the scenes validated by the caller. Internal to
// troupe_crowd_viz.
#pragma once

#include <string>

#include "crowd/scene.h"
#include "crowd_viz/render.h"

namespace troupe::crowd_viz {

// The ground plane from above (top_view.cpp).
std::string render_top_view(const crowd::Scene& s, const crowd::Scene* before, const CrowdRenderOptions& o,
                            CrowdPicture& pic);

// The time-track plane (time_view.cpp).
std::string render_time_view(const crowd::Scene& s, const crowd::Scene* before, const CrowdRenderOptions& o,
                             CrowdPicture& pic);

}  // namespace troupe::crowd_viz
