// Scene JSON reader (crowd/scene_json.h).
#include "crowd/scene_json.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return troupe::fuzz::run([&] { troupe::crowd::scene_from_json(troupe::fuzz::as_text(data, size), "fuzz.json"); });
}
