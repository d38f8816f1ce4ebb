// Which trajectory format a file is in, told from its content (never from
// its name): the first line that is neither blank nor a '#' comment decides.
//   - a comma in it: "csv" (crowd/trajectory_csv.h), with or without a header;
//   - else 8 fields separated by spaces or tabs: "obsmat", ETH/UCY
//     frame id x z y vx vz vy (crowd/obsmat.h);
//   - else 4 such fields: "frame-id-x-y", the text of TrajNet, Social-GAN
//     and OpenTraj (crowd/trajectory_text.h).
// Only the shape is looked at here; each reader then checks every line.
#pragma once

#include <string>
#include <string_view>

namespace troupe::crowd {

// "obsmat", "frame-id-x-y" or "csv". Throws base::ParseError naming the
// deciding line, the formats known and what the line looked like (escaped,
// shortened) when none fits; line 0 when the file has no data at all.
std::string detect_trajectory_format(std::string_view text, const std::string& source_name);

// The formats known, as the error above lists them.
extern const char* const kTrajectoryFormatsKnown;

}  // namespace troupe::crowd
