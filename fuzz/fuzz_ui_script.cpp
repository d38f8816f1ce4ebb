// The crowd editor's UI scripts (gui/ui_script.h).
#include "fuzz_support.h"
#include "gui/ui_script.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return troupe::fuzz::run([&] { troupe::gui::parse_ui_script(troupe::fuzz::as_text(data, size), "fuzz.json"); });
}
