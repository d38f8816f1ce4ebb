// A fast 64-bit checksum for file integrity (not cryptographic): detects
// truncation, bit flips and partial writes of database and scene files.
#pragma once

#include <cstddef>
#include <cstdint>

namespace troupe::base {

std::uint64_t checksum64(const void* data, std::size_t size, std::uint64_t seed = 0);

}  // namespace troupe::base
