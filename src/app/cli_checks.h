// Range checks of number options, so that every out-of-range value ends as
// "troupe: error: --fps: expected a frame rate between 0 and 1000, got nan"
// (exit status 1, main.cpp). CLI11's own Range/PositiveNumber let NaN
// through and print the limits of double (309 digits).
#pragma once

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>

namespace troupe::app {

namespace detail {
inline std::string limit_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
}  // namespace detail

// `what` between lo and hi; `lo_open`: lo itself is refused ("above 0").
inline CLI::Validator between(double lo, double hi, const std::string& what, bool lo_open = false) {
  const std::string range =
      (lo_open ? "above " + detail::limit_text(lo) + " and at most " : "between " + detail::limit_text(lo) + " and ") +
      detail::limit_text(hi);
  return CLI::Validator(
      [lo, hi, what, range, lo_open](std::string& input) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(input.c_str(), &end);
        const bool number = !input.empty() && end == input.c_str() + input.size();
        if (!number || !std::isfinite(v) || v < lo || v > hi || (lo_open && v == lo))
          return "expected " + what + " " + range + ", got " + input;
        return {};
      },
      what + " (" + range + ")");
}

// The same, above lo (exclusive).
inline CLI::Validator above(double lo, double hi, const std::string& what) { return between(lo, hi, what, true); }

// A number option with its default shown and its range checked.
template <class T>
CLI::Option* add_number(CLI::App& cmd, const std::string& name, T& value, const std::string& help,
                        const CLI::Validator& range) {
  return cmd.add_option(name, value, help)->capture_default_str()->check(range);
}

// --width and --height of a studio window, in pixels.
inline void add_window_size_options(CLI::App& cmd, int& width, int& height) {
  add_number(cmd, "--width", width, "Window width, pixels", between(320, 8192, "a width in pixels"));
  add_number(cmd, "--height", height, "Window height, pixels", between(240, 8192, "a height in pixels"));
}

}  // namespace troupe::app
