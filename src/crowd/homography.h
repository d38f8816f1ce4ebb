// A plane homography that maps image pixels to ground metres, read from a
// 3×3 matrix file (the ETH and UCY datasets' H.txt): three rows of three
// numbers separated by spaces or tabs, blank lines and '#' comments
// skipped. A position (u, v) maps to
//   [X Y W]ᵀ = H · [u v 1]ᵀ,   ground = (X / W, Y / W)   (metres).
// (u, v) are the two position columns of a trajectory file as they come.
// The ETH H.txt files take (row, column) pixels in that order: mapped
// back through H⁻¹, every seq_eth observation lands inside map.png on a
// free pixel read as (row, column), 130 of 8,908 on obstacles read as
// (column, row). The UCY ones take pixels from the frame's centre.
#pragma once

#include <string>
#include <string_view>

#include "crowd/track_table.h"

namespace troupe::crowd {

struct Homography {
  double h[3][3] = {};  // row-major: h[row][column]
  std::string source;   // the file it was read from, for messages
};

// Throws base::ParseError naming the line and what was expected for a row
// that is not 3 finite numbers or a row beyond the third, and (line 0) for
// fewer than 3 rows or a singular matrix (one that maps the image onto a
// line: its determinant below 1e-12 of the product of its row lengths).
Homography parse_homography(std::string_view text, const std::string& source_name);
Homography read_homography_file(const std::string& path);

// Every position of `table` (read from `trajectory_name`) mapped through
// `H`. Throws base::ParseError naming the trajectory file's line for a
// position on or beyond the homography's horizon (W = 0, or of the other
// sign than the first position's) or that maps to a non-finite point.
void apply_homography(const Homography& H, TrackTable& table, const std::string& trajectory_name);

}  // namespace troupe::crowd
