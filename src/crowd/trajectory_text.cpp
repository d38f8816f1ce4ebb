#include "crowd/trajectory_text.h"

#include <cmath>

#include "base/error.h"
#include "base/text.h"

namespace troupe::crowd {

TrackTable parse_frame_id_xy(std::string_view text, const std::string& name) {
  static constexpr const char* kColumns[4] = {"frame", "pedestrian id", "x", "y"};
  TrackTable out;
  bool first = true;
  base::for_each_line(text, [&](long line, std::string_view l) {
    std::string_view t[4];
    const std::size_t n = base::split_blanks(l, t, 4);
    if (n == 0 || t[0].front() == '#') return;
    const bool was_first = first;
    first = false;
    if (n != 4)
      throw base::ParseError(
          name, line,
          "expected 4 values separated by spaces or tabs (frame pedestrian_id x y), got " + std::to_string(n));
    double v[4];
    for (int i = 0; i < 4; ++i)
      if (!base::parse_finite_double(t[i], v[i]))
        throw base::ParseError(
            name, line,
            std::string("expected a number for ") + kColumns[i] + ", got " + base::quote_token(t[i]) +
                (was_first && i == 0 ? " (frame id x y text has no header line; a CSV file can have one)" : ""));
    for (int i = 0; i < 2; ++i)
      if (v[i] != std::floor(v[i]) || std::fabs(v[i]) > 1e15)
        throw base::ParseError(
            name, line, std::string("expected a whole number for ") + kColumns[i] + ", got " + base::quote_token(t[i]));
    out.frames.push_back({static_cast<long>(v[1]), static_cast<long>(v[0]), v[2], v[3], line});
  });
  if (out.empty())
    throw base::ParseError(name, 0, "no observations: expected lines of 4 numbers, frame pedestrian_id x y");
  return out;
}

}  // namespace troupe::crowd
