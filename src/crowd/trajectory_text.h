// The "frame id x y" trajectory text of TrajNet, Social-GAN, TrajNet++ and
// OpenTraj: one observation per line,
//   frame_number pedestrian_id pos_x pos_y
// separated by spaces or tabs (Social-GAN's files use tabs), positions in
// metres (pixels when a homography is given, crowd/homography.h). Frame
// and id are whole numbers, often written as floats ("10.0"). No header;
// blank lines and lines starting with '#' are skipped. The file does not
// carry its frame rate (crowd/import.h says how it is found).
#pragma once

#include <string>
#include <string_view>

#include "crowd/track_table.h"

namespace troupe::crowd {

// Throws base::ParseError naming the line and what was expected for a line
// that is not 4 finite numbers or whose frame or id is not a whole number,
// and (line 0) for a file without any observation.
TrackTable parse_frame_id_xy(std::string_view text, const std::string& source_name);

}  // namespace troupe::crowd
