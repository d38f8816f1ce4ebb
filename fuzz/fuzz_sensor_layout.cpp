// Sensor layout JSON (perf/sensor_layout.h).
#include "fuzz_support.h"
#include "perf/sensor_layout.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return troupe::fuzz::run([&] { troupe::perf::parse_layout_json(troupe::fuzz::as_text(data, size), "fuzz.json"); });
}
