// Readers for the ETH/UCY pedestrian trajectory files (BIWI "obsmat" layout).
//
// obsmat.txt: one observation per line,
//   frame_number pedestrian_id pos_x pos_z pos_y v_x v_z v_y
// in metres and metres per second (pos_z and v_z are unused by the datasets).
// groups.txt: one line per group, the ids of pedestrians walking together.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace troupe::crowd {

struct Observation {
  long frame = 0;         // video frame number
  long id = 0;            // pedestrian id
  double x = 0, y = 0;    // ground position, metres (pos_x, pos_y)
  double vx = 0, vy = 0;  // ground velocity, metres per second
  long line = 0;          // the file's line it was read from (1-based)
};

// Throws base::ParseError naming the line and what was expected for a line
// that is not 8 finite numbers or whose frame or id is not a whole number.
std::vector<Observation> parse_obsmat(std::string_view text, const std::string& source_name);
std::vector<Observation> read_obsmat_file(const std::string& path);

using Group = std::vector<long>;
// Throws base::ParseError for a token that is not a whole number.
std::vector<Group> parse_groups(std::string_view text, const std::string& source_name);
std::vector<Group> read_groups_file(const std::string& path);

}  // namespace troupe::crowd
