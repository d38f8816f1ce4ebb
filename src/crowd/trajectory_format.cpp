#include "crowd/trajectory_format.h"

#include "base/error.h"
#include "base/text.h"

namespace troupe::crowd {

const char* const kTrajectoryFormatsKnown =
    "ETH/UCY obsmat (8 numbers: frame id x z y vx vz vy), frame id x y text (4 numbers separated by spaces or "
    "tabs: TrajNet, Social-GAN, OpenTraj) or CSV (commas: id,frame,x,y, or a header naming the columns)";

std::string detect_trajectory_format(std::string_view text, const std::string& source_name) {
  std::string format;
  long line_number = 0;
  std::string_view first;
  std::size_t fields = 0;
  base::for_each_line(text, [&](long number, std::string_view line) {
    if (line_number) return;
    std::string_view token[1];
    const std::size_t n = base::split_blanks(line, token, 1);
    if (n == 0 || token[0].front() == '#') return;
    line_number = number;
    first = line;
    fields = n;
    if (line.find(',') != std::string_view::npos)
      format = "csv";
    else if (n == 8)
      format = "obsmat";
    else if (n == 4)
      format = "frame-id-x-y";
  });
  if (!format.empty()) return format;
  if (line_number == 0)
    throw base::ParseError(source_name, 0,
                           text.empty() ? "no trajectory data (the file is empty)"
                                        : "no trajectory data (the file has only blank lines and # comments)");
  while (!first.empty() && (first.front() == ' ' || first.front() == '\t')) first.remove_prefix(1);
  throw base::ParseError(source_name, line_number,
                         std::string("no known trajectory format fits: expected ") + kTrajectoryFormatsKnown +
                             ", got " + base::quote_token(first, 60) + " (" + std::to_string(fields) +
                             (fields == 1 ? " field)" : " fields)"));
}

}  // namespace troupe::crowd
