// Strict JSON reading shared by troupe's JSON readers (scene, edit ops):
// duplicate keys and non-finite numbers are errors, and errors name the
// file, the line and the JSON location. Used by src/crowd and src/gui
// (includes nlohmann-json).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "base/error.h"

namespace troupe::base {

// How deeply arrays and objects may nest in any JSON troupe reads. Every
// troupe format needs fewer than 10 levels; the limit keeps recursive code
// (copies, dumps, readers) far from the stack's end on hostile input.
inline constexpr std::size_t kMaxJsonDepth = 256;

// Parses `text` (at most kMaxJsonDepth levels deep); throws base::ParseError naming `name`, the line and the
// JSON location of the problem.
nlohmann::json parse_json_strict(std::string_view text, const std::string& name);

// What a nlohmann::json exception says, without its "[json.exception.type_error.302] " prefix, for readers
// that turn one escaping from a library call into a ParseError of their file.
std::string json_exception_text(const nlohmann::json::exception& e);

// Runs `read` (a reader's walk over a document it parsed) and returns what it
// returns. A nlohmann::json exception that gets past the reader's own checks
// is still the file's error: a ParseError naming `name`, never the library's
// message as it is.
template <class Read>
auto read_json_checked(const std::string& name, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const nlohmann::json::exception& e) {
    throw ParseError(name, 0, "malformed JSON value: " + json_exception_text(e));
  }
}

// Line (1-based) of the value at a JSON location such as
// "characters[3].path[12]" in text that parsed; 0 when the location is
// empty or not found.
long json_line_of(std::string_view text, std::string_view where);

}  // namespace troupe::base
