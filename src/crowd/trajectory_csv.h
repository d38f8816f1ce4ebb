// Trajectories as CSV: one observation per row, fields separated by commas
// (spaces around them and a pair of double quotes are ignored), blank lines
// and lines starting with '#' skipped.
//
// Without a header: id,frame,x,y.
// With one (a first row none of whose fields is a number): the header names the
// columns, in any order and case (spaces and '-' read as '_'), and every row
// has as many fields as the header; other columns are ignored:
//   id     id, ped_id, pedestrian, pedestrian_id, person_id, agent, agent_id,
//          track_id, object_id
//   frame  frame, frame_id, frame_number, frame_num: frame numbers, whole
//   time   t, time, time_s, timestamp: seconds (a file with one carries its
//          rate; it is used when a frame column is there too)
//   x, y   x, pos_x, position_x; y, pos_y, position_y
// id and x, y are required, and a frame or a time column. Positions are
// metres (pixels when a homography is given, crowd/homography.h).
#pragma once

#include <string>
#include <string_view>

#include "crowd/track_table.h"

namespace troupe::crowd {

// Rows stamped with frames (TrackTable::frames) or, with a time column,
// with seconds (TrackTable::timed). Throws base::ParseError naming the line
// and what was expected: a header without the columns it needs (naming the
// header and the names it takes), a column named twice, a row of the wrong
// field count, a field that is not a finite number or not a whole one for
// id and frame, or (line 0) a file without rows.
TrackTable parse_trajectory_csv(std::string_view text, const std::string& source_name);

}  // namespace troupe::crowd
