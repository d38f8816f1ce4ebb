#include "crowd_viz/render.h"

#include <cmath>

#include "base/error.h"
#include "base/file_io.h"
#include "crowd/edit_ops.h"
#include "crowd_viz/views.h"
#include "viz/canvas.h"
#include "viz/text.h"

namespace troupe::crowd_viz {

namespace {

void check_options(const CrowdRenderOptions& o) {
  viz::check_size(o.width, o.height, "crowd render: image");
  if (!(std::isfinite(o.radius) && o.radius > 0 && o.radius <= crowd::kMaxCollisionRadius))
    throw base::Error("crowd render: the collision radius must be a positive number of metres up to " +
                      viz::format_general(crowd::kMaxCollisionRadius, 6) + ", got " + viz::format_general(o.radius, 6));
  if (!(std::isfinite(o.path_width_px) && o.path_width_px >= 0 && o.path_width_px <= 100))
    throw base::Error("crowd render: the path width must be 0..100 pixels, got " +
                      viz::format_general(o.path_width_px, 6));
}

}  // namespace

std::string render_crowd_png(const crowd::Scene& scene, const crowd::Scene* before, const CrowdRenderOptions& options,
                             CrowdPicture* picture) {
  check_options(options);
  crowd::validate(scene);
  if (before) crowd::validate(*before);
  CrowdPicture pic;
  pic.width = options.width, pic.height = options.height;
  pic.characters = scene.characters.size();
  pic.path_points = static_cast<std::size_t>(scene.path_points());
  pic.before_characters = before ? before->characters.size() : 0;
  std::string png =
      options.time_view ? render_time_view(scene, before, options, pic) : render_top_view(scene, before, options, pic);
  if (picture) *picture = pic;
  return png;
}

void write_crowd_png(const crowd::Scene& scene, const crowd::Scene* before, const CrowdRenderOptions& options,
                     const std::string& path, CrowdPicture* picture) {
  base::write_file_atomic(path, render_crowd_png(scene, before, options, picture));
}

}  // namespace troupe::crowd_viz
