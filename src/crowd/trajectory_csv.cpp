#include "crowd/trajectory_csv.h"

#include <array>
#include <cmath>
#include <vector>

#include "base/error.h"
#include "base/text.h"

namespace troupe::crowd {

namespace {

enum Role { kId, kFrame, kTime, kX, kY, kRoles };

constexpr const char* kRoleNames[kRoles] = {"id", "frame", "time", "x", "y"};

// The names a header may give each column, after normalising (below).
const std::vector<std::vector<std::string_view>> kAliases = {
    {"id", "ped_id", "pedestrian", "pedestrian_id", "person_id", "agent", "agent_id", "track_id", "object_id"},
    {"frame", "frame_id", "frame_number", "frame_num"},
    {"t", "time", "time_s", "timestamp"},
    {"x", "pos_x", "position_x"},
    {"y", "pos_y", "position_y"},
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// A field without the spaces and the pair of double quotes around it.
std::string_view field_text(std::string_view s) {
  s = trim(s);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t end = s.find(',', pos);
    out.push_back(field_text(s.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos)));
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  return out;
}

// Lower case, spaces and '-' as '_': "Frame ID" and "frame-id" read as "frame_id".
std::string normalise(std::string_view name) {
  std::string s(name);
  for (char& c : s) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c == ' ' || c == '-') c = '_';
  }
  return s;
}

int role_of(std::string_view name) {
  const std::string n = normalise(name);
  for (int r = 0; r < kRoles; ++r)
    for (std::string_view a : kAliases[static_cast<std::size_t>(r)])
      if (n == a) return r;
  return -1;
}

std::string aliases(int role) {
  std::string s;
  for (std::string_view a : kAliases[static_cast<std::size_t>(role)]) s += (s.empty() ? "" : ", ") + std::string(a);
  return s;
}

std::string got(std::string_view field) { return field.empty() ? "an empty field" : base::quote_token(field); }

bool whole_number(double v, long& out) {
  if (!(std::fabs(v) < 9e15) || v != std::floor(v)) return false;
  out = static_cast<long>(v);
  return true;
}

}  // namespace

TrackTable parse_trajectory_csv(std::string_view text, const std::string& name) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a spreadsheet's UTF-8 byte order mark
  TrackTable out;
  bool first = true;
  long header_line = 0;
  std::size_t header_fields = 4;
  std::array<int, kRoles> column{0, 1, -1, 2, 3};  // without a header: id,frame,x,y
  std::array<std::string, kRoles> column_name;
  bool seconds = false;
  base::for_each_line(text, [&](long number, std::string_view raw) {
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') return;
    const auto f = split(line);
    if (first) {
      first = false;
      bool any_number = false;
      double v = 0;
      for (std::size_t k = 0; !any_number && k < f.size(); ++k) any_number = base::parse_finite_double(f[k], v);
      if (!any_number) {  // a header: no field of it is a number
        header_line = number;
        header_fields = f.size();
        column.fill(-1);
        for (std::size_t k = 0; k < f.size(); ++k) {
          const int r = role_of(f[k]);
          if (r < 0) continue;
          auto& c = column[static_cast<std::size_t>(r)];
          if (c >= 0)
            throw base::ParseError(name, number,
                                   std::string("the header names two ") + kRoleNames[r] + " columns, " +
                                       base::quote_token(f[static_cast<std::size_t>(c)]) + " (column " +
                                       std::to_string(c + 1) + ") and " + base::quote_token(f[k]) + " (column " +
                                       std::to_string(k + 1) + ")");
          c = static_cast<int>(k);
          column_name[static_cast<std::size_t>(r)] = std::string(f[k]);
        }
        std::string missing;
        auto need = [&](const std::string& what) { missing += (missing.empty() ? "no " : ", no ") + what; };
        if (column[kId] < 0) need("id column (one of " + aliases(kId) + ")");
        if (column[kFrame] < 0 && column[kTime] < 0)
          need("frame column (" + aliases(kFrame) + ": frame numbers) or time column (" + aliases(kTime) +
               ": seconds)");
        if (column[kX] < 0) need("x column (" + aliases(kX) + ")");
        if (column[kY] < 0) need("y column (" + aliases(kY) + ")");
        if (!missing.empty())
          throw base::ParseError(name, number,
                                 "the header " + base::quote_token(line, 80) + " names " + missing +
                                     "; names are matched in any case and order, other columns are ignored");
        seconds = column[kTime] >= 0;
        out.columns = column_name[kId] + "," + column_name[seconds ? kTime : kFrame] + "," + column_name[kX] + "," +
                      column_name[kY];
        return;
      }
    }
    if (f.size() != header_fields)
      throw base::ParseError(
          name, number,
          header_line ? "expected " + std::to_string(header_fields) + " comma-separated fields as the header on line " +
                            std::to_string(header_line) + " has, got " + std::to_string(f.size())
                      : "expected 4 comma-separated fields id,frame,x,y, got " + std::to_string(f.size()));
    double v[kRoles] = {};
    for (int r = 0; r < kRoles; ++r) {
      if (column[static_cast<std::size_t>(r)] < 0 || (r == kFrame && seconds)) continue;
      const std::string_view field = f[static_cast<std::size_t>(column[static_cast<std::size_t>(r)])];
      if (!base::parse_finite_double(field, v[r]))
        throw base::ParseError(name, number,
                               std::string("expected a finite number for ") + kRoleNames[r] +
                                   (header_line ? " (column '" + column_name[static_cast<std::size_t>(r)] + "')" : "") +
                                   (r == kTime ? " of seconds" : "") + ", got " + got(field));
    }
    long id = 0, frame = 0;
    if (!whole_number(v[kId], id))
      throw base::ParseError(name, number,
                             "expected a whole number for id, got " + got(f[static_cast<std::size_t>(column[kId])]));
    if (seconds) {
      out.timed.push_back({id, v[kTime], v[kX], v[kY], number});
      return;
    }
    if (!whole_number(v[kFrame], frame))
      throw base::ParseError(
          name, number, "expected a whole number for frame, got " + got(f[static_cast<std::size_t>(column[kFrame])]));
    out.frames.push_back({id, frame, v[kX], v[kY], number});
  });
  if (out.empty())
    throw base::ParseError(name, 0,
                           header_line ? "no trajectory rows below the header on line " + std::to_string(header_line)
                                       : std::string("no trajectory rows (expected id,frame,x,y)"));
  return out;
}

}  // namespace troupe::crowd
