// Shared by the libFuzzer targets: each feeds its bytes to one of troupe's
// readers. A reader may refuse the input with troupe::base::Error (that is
// the contract); any other exception, a crash, a leak, undefined behaviour
// or a timeout is a finding.
#pragma once

#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>
#include <string_view>

#include "base/error.h"

namespace troupe::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `parse`; a base::Error is an accepted refusal.
template <class F>
int run(F&& parse) {
  try {
    parse();
  } catch (const troupe::base::Error&) {}
  return 0;
}

// For readers that only take a path: the bytes in a file of this process's
// own (one per process, rewritten for each input).
inline std::string write_temp(std::string_view bytes, const char* suffix) {
  const std::string path = "/tmp/troupe-fuzz-" + std::to_string(getpid()) + suffix;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

}  // namespace troupe::fuzz
