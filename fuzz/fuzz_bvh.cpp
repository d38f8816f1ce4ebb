// BVH reader (motion/bvh.h).
#include "fuzz_support.h"
#include "motion/bvh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return troupe::fuzz::run([&] { troupe::motion::parse_bvh(troupe::fuzz::as_text(data, size), "fuzz.bvh"); });
}
