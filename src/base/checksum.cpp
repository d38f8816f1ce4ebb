#include "base/checksum.h"

#include <cstring>

namespace troupe::base {

namespace {
inline std::uint64_t mix(std::uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}
}  // namespace

std::uint64_t checksum64(const void* data, std::size_t size, std::uint64_t seed) {
  // Four independent lanes of multiply-rotate over 8-byte words (fast on
  // large buffers), folded and finished with a murmur-style mix.
  const auto* p = static_cast<const unsigned char*>(data);
  constexpr std::uint64_t k = 0x9e3779b97f4a7c15ULL;
  std::uint64_t lane[4] = {seed ^ 0x243f6a8885a308d3ULL, seed ^ 0x13198a2e03707344ULL, seed ^ 0xa4093822299f31d0ULL,
                           seed ^ 0x082efa98ec4e6c89ULL};
  std::size_t i = 0;
  for (; i + 32 <= size; i += 32) {
    for (int l = 0; l < 4; ++l) {
      std::uint64_t w;
      std::memcpy(&w, p + i + 8 * static_cast<std::size_t>(l), 8);
      lane[l] = (lane[l] ^ w) * k;
      lane[l] = (lane[l] << 31) | (lane[l] >> 33);
    }
  }
  std::uint64_t h = mix(lane[0]) ^ (mix(lane[1]) * 3) ^ (mix(lane[2]) * 5) ^ (mix(lane[3]) * 7);
  for (; i < size; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
  return mix(h ^ size);
}

}  // namespace troupe::base
