// Stick figures: joint positions (cm, y up) joined to their parents by
// bones, seen from the front or the side and drawn at a scale in pixels per
// cm. Figure 0 of a group is the "truth", drawn thicker in grey; figure
// k >= 1 in series_colour(k - 1). Joints that are not finite are skipped,
// with their bones.
#pragma once

#include <cairo.h>

#include <cstddef>
#include <string>
#include <vector>

#include "base/colour.h"
#include "motion/vec.h"
#include "viz/style.h"

namespace troupe::viz {

// The view plane: front: x right, y up; side: z right, y up.
enum class View { front, side };

// A stick figure: joint positions (cm, y up) and, per joint, the index of its
// parent joint (-1 for the root). Bones join each joint to its parent.
struct StickFigure {
  std::vector<motion::Vec3> joints;
  std::vector<int> parents;  // parents.size() == joints.size()
};

// Throws base::Error ("<name>: …") when the parent list is not one index in
// -1..joints-1 (not the joint itself) per joint or has no root.
void check_figure(const StickFigure& f, const std::string& name);

bool has_finite_joint(const StickFigure& f);

// A joint in the view plane: h to the right, v up (cm).
struct Flat {
  double h, v;
};

Flat project(const motion::Vec3& p, View view);

// The horizontal coordinate a figure is centred on (cm): its root's, or the
// mean of its joints when the root is not finite. The figure must have a
// finite joint.
double figure_centre(const StickFigure& f, View view);

// The colour of figure k of a group: truth_colour() for 0, else series_colour(k - 1).
base::Rgb figure_colour(std::size_t k);

// Maps a figure's joints to pixels: the figure's centre (cm) at x_mid, the
// height `ground` (cm) at y_ground, `scale` pixels per cm.
struct FigureMap {
  double x_mid, y_ground, ground, scale, centre;
  View view;
  Flat operator()(const motion::Vec3& p) const {
    const Flat q = project(p, view);
    return {x_mid + (q.h - centre) * scale, y_ground - (q.v - ground) * scale};
  }
};

// Bones and joint dots of figure k of a group.
void draw_figure(cairo_t* cr, const StickFigure& f, const FigureMap& map, std::size_t k, const Style& st);

}  // namespace troupe::viz
