// Whole-file reads and atomic writes shared by every reader and writer.
#pragma once

#include <string>
#include <string_view>

namespace troupe::base {

// Reads a whole file. Throws ParseError(path, 0, reason) when it cannot be
// opened or read, or is a directory.
std::string read_file(const std::string& path);

// Writes `contents` to `path` atomically: a temporary file in the same
// folder, fsync, then rename over the target. Throws Error on failure and
// removes the temporary file; the previous target is left untouched.
void write_file_atomic(const std::string& path, std::string_view contents);

}  // namespace troupe::base
