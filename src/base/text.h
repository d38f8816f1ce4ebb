// Small text helpers shared by every reader: strict number parsing and
// showing untrusted bytes in error messages.
#pragma once

#include <string>
#include <string_view>

namespace troupe::base {

// Parses the whole of `token` as a finite decimal number (std::from_chars
// syntax plus an optional leading '+'; "+-1", hex, NaN and ±inf are refused,
// and so are values that overflow or underflow a double).
bool parse_finite_double(std::string_view token, double& out);

// `s` with control bytes (below 0x20, and 0x7f) and bytes that are not
// well-formed UTF-8 written as \xNN, so binary junk cannot garble a terminal
// or cut a message short at a NUL, while UTF-8 names read normally.
std::string escape_control(std::string_view s);

// A token as it appears in a message: quoted, at most `max_chars` bytes
// (then "..."), control bytes escaped; "end of file" for an empty token.
std::string quote_token(std::string_view token, std::size_t max_chars = 32);

// A CSV field: `s` as it is, or quoted ("" for a quote) when it holds a
// comma, quote or newline.
std::string csv_field(const std::string& s);

// Splits `line` at runs of spaces and tabs: the number of fields, of which
// the first `max` are stored in out[0..max) (the rest only counted).
std::size_t split_blanks(std::string_view line, std::string_view* out, std::size_t max);

// Calls fn(line_number, line) for every line of text: 1-based numbers, the
// line without its "\n" or "\r\n". A last line without an end counts; an
// empty text has no lines.
template <typename Fn>
void for_each_line(std::string_view text, Fn&& fn) {
  long line = 1;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view l = text.substr(start, end - start);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    fn(line, l);
    ++line;
    start = end + 1;
  }
}

}  // namespace troupe::base
