// Sensor CSV (perf/sensor_stream.h).
#include "fuzz_support.h"
#include "perf/sensor_stream.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return troupe::fuzz::run([&] { troupe::perf::parse_sensor_csv(troupe::fuzz::as_text(data, size), "fuzz.csv"); });
}
