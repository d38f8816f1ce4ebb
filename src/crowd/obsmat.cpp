#include "crowd/obsmat.h"

#include <charconv>
#include <cmath>

#include "base/error.h"
#include "base/file_io.h"
#include "base/text.h"

namespace troupe::crowd {

using base::for_each_line;
using base::ParseError;

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }

}  // namespace

std::vector<Observation> parse_obsmat(std::string_view text, const std::string& name) {
  static constexpr const char* kColumns[8] = {"frame_number", "pedestrian_id", "pos_x", "pos_z",
                                              "pos_y",        "v_x",           "v_z",   "v_y"};
  std::vector<Observation> out;
  base::for_each_line(text, [&](long line, std::string_view l) {
    std::string_view t[8];
    const std::size_t n = base::split_blanks(l, t, 8);
    if (n == 0) return;
    if (n != 8)
      throw base::ParseError(
          name, line,
          "expected 8 values (frame_number pedestrian_id pos_x pos_z pos_y v_x v_z v_y), got " + std::to_string(n));
    double v[8];
    for (int i = 0; i < 8; ++i)
      if (!base::parse_finite_double(t[i], v[i]))
        throw base::ParseError(
            name, line, std::string("expected a number for ") + kColumns[i] + ", got " + base::quote_token(t[i]));
    for (int i = 0; i < 2; ++i)
      if (v[i] != std::floor(v[i]) || std::fabs(v[i]) > 1e15)
        throw base::ParseError(
            name, line, std::string("expected a whole number for ") + kColumns[i] + ", got " + base::quote_token(t[i]));
    out.push_back({static_cast<long>(v[0]), static_cast<long>(v[1]), v[2], v[4], v[5], v[7], line});
  });
  if (out.empty()) throw base::ParseError(name, 0, "no observations: expected lines of 8 numbers");
  return out;
}

std::vector<Observation> read_obsmat_file(const std::string& path) { return parse_obsmat(base::read_file(path), path); }

std::vector<Group> parse_groups(std::string_view text, const std::string& name) {
  std::vector<Group> out;
  base::for_each_line(text, [&](long line, std::string_view l) {
    Group g;
    std::size_t i = 0;
    while (i < l.size()) {
      while (i < l.size() && is_blank(l[i])) ++i;
      if (i >= l.size()) break;
      const std::size_t s = i;
      while (i < l.size() && !is_blank(l[i])) ++i;
      const std::string_view tok = l.substr(s, i - s);
      long id = 0;
      const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), id);
      if (r.ec != std::errc() || r.ptr != tok.data() + tok.size())
        throw base::ParseError(name, line, "expected a whole-number pedestrian id, got " + base::quote_token(tok));
      g.push_back(id);
    }
    if (!g.empty()) out.push_back(std::move(g));
  });
  return out;
}

std::vector<Group> read_groups_file(const std::string& path) { return parse_groups(base::read_file(path), path); }

}  // namespace troupe::crowd
