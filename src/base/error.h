// Errors of troupe's readers and operations. Readers throw ParseError with the
// file, the 1-based line and what was expected, so a message reads like a
// compiler diagnostic: "walk.bvh:12: expected '{' after JOINT name, got 'OFFSET'".
#pragma once

#include <stdexcept>
#include <string>

namespace troupe::base {

// An operation that cannot be done on valid input (e.g. mirroring a skeleton
// without left/right joints).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ParseError : public Error {
 public:
  ParseError(std::string file, long line, std::string what_expected)
      : Error(format(file, line, what_expected)),
        file_(std::move(file)),
        line_(line),
        detail_(std::move(what_expected)) {}

  const std::string& file() const { return file_; }
  long line() const { return line_; }  // 1-based; 0 when not tied to a line
  const std::string& detail() const { return detail_; }

 private:
  static std::string format(const std::string& file, long line, const std::string& what) {
    return line > 0 ? file + ":" + std::to_string(line) + ": " + what : file + ": " + what;
  }
  std::string file_;
  long line_;
  std::string detail_;
};

}  // namespace troupe::base
