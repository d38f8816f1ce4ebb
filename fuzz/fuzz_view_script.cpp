// The performance viewer's scripts (gui/perf_viewer.h).
#include "fuzz_support.h"
#include "gui/perf_viewer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return troupe::fuzz::run([&] { troupe::gui::parse_view_script(troupe::fuzz::as_text(data, size), "fuzz.json"); });
}
