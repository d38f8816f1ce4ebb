// Pictures of crowd scenes (`troupe crowd render`): the top view of the
// ground plane, or the time-track plane, as PNG, drawn on src/viz's canvas.
//
// Top view (metres, equal aspect, north up): a light grid with the metres
// on the left and bottom edges, the "before" scene's paths in light grey
// underneath (when given), obstacles filled grey, space cages (`cages`) as
// a purple outline over a translucent fill, every character's motion path
// as a thin line in its own colour (crowd::character_rgb) with a dot at its
// start, contacts (`collisions`: pairs closer than `radius` in the same
// scene frame, crowd/proximity.h) as red circles at the midpoint of their
// closest approach, a scale bar, and a title line with the counts. The view
// fits the bounding box of everything drawn, with margins.
//
// Time view (`time_view`): the time-track plane of the time cages: x = the
// reference time (seconds), y = Scene::track_row (row 0 at the top); each
// time track is a line along its row from its first to its last reference
// time with a tick every second of scene time (so a warped track shows
// uneven ticks), the before scene's tracks in grey underneath, time cages
// when `cages` is set.
//
// Errors (base::Error): an image size outside 100..8000 pixels, a radius
// that is not positive and finite, an invalid scene (SceneError), a scene
// too large to draw (beyond ±1e9 m or s), a PNG that cannot be written.
#pragma once

#include <cstddef>
#include <string>

#include "base/colour.h"
#include "crowd/scene.h"

namespace troupe::crowd_viz {

struct CrowdRenderOptions {
  int width = 1200, height = 900;  // pixels, each 100..8000
  bool time_view = false;          // the time-track plane instead of the top view
  bool cages = false;              // draw the cages of the view's domain
  bool collisions = false;         // mark contacts closer than `radius` (top view)
  double radius = 0.5;             // metres
  double path_width_px = 0;        // width of a path line; 0: automatic (thinner for many characters)
  std::string title;               // the title (default: the scene's source, else "scene")
};

// What was drawn, and where: a point (x, y) of the view (metres, or seconds
// and track row) is at pixel (ax + bx·x, ay + by·y).
struct CrowdPicture {
  int width = 0, height = 0;
  std::size_t characters = 0, path_points = 0, before_characters = 0;
  std::size_t obstacles = 0, cages = 0;           // drawn
  std::size_t contacts = 0, colliding_pairs = 0;  // when `collisions` (else 0)
  double ax = 0, bx = 1, ay = 0, by = 1;
  double pixel_x(double x) const { return ax + bx * x; }
  double pixel_y(double y) const { return ay + by * y; }
};

// The fixed colours of the picture.
inline constexpr base::Rgb kCrowdBackground{0xFF, 0xFF, 0xFF};
inline constexpr base::Rgb kCrowdBefore{0xC4, 0xC4, 0xC4};  // the before scene's paths
inline constexpr base::Rgb kCrowdObstacleFill{0x9E, 0x9E, 0x9E};
inline constexpr base::Rgb kCrowdObstacleEdge{0x6B, 0x6B, 0x6B};
inline constexpr base::Rgb kCrowdCage{0x6A, 0x3D, 0x9A};  // cage outline; its fill: this at 12 % over it
inline constexpr base::Rgb kCrowdCollision{0xD6, 0x27, 0x28};

// PNG bytes of the picture of `scene`, with `before` (may be null) underneath.
std::string render_crowd_png(const crowd::Scene& scene, const crowd::Scene* before, const CrowdRenderOptions& options,
                             CrowdPicture* picture = nullptr);

// The same, written to `path` atomically (base::write_file_atomic).
void write_crowd_png(const crowd::Scene& scene, const crowd::Scene* before, const CrowdRenderOptions& options,
                     const std::string& path, CrowdPicture* picture = nullptr);

}  // namespace troupe::crowd_viz
