// The parts of a scene drawn in both views, through the picture's mapping
// from view points (metres, or seconds and track rows) to pixels: polylines,
// obstacles and cages. Internal to troupe_crowd_viz.
#pragma once

#include <cairo.h>

#include <cstddef>
#include <vector>

#include "base/vec2.h"
#include "crowd/scene.h"
#include "crowd_viz/frame.h"
#include "crowd_viz/render.h"

namespace troupe::crowd_viz {

// Strokes the polyline through `path` in the current colour and line width.
void stroke_path(cairo_t* cr, const CrowdPicture& pic, const std::vector<base::Vec2>& path);

// The closed polygon `poly` as the current path (not drawn).
void polygon_path(cairo_t* cr, const CrowdPicture& pic, const std::vector<base::Vec2>& poly);

// The obstacles of `s`, filled grey with a darker edge.
void draw_obstacles(cairo_t* cr, const CrowdPicture& pic, const crowd::Scene& s, const Style& st);

// The cages of `domain`: translucent fills first (fill = true), outlines and vertices after the paths.
void draw_cages(cairo_t* cr, const CrowdPicture& pic, const crowd::Scene& s, crowd::CageDomain domain, bool fill,
                const Style& st);

std::size_t count_cages(const crowd::Scene& s, crowd::CageDomain d);

}  // namespace troupe::crowd_viz
