// Edit-op scripts (crowd/edit_ops.h).
#include "crowd/edit_ops.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return troupe::fuzz::run([&] { troupe::crowd::parse_ops(troupe::fuzz::as_text(data, size), "fuzz.json"); });
}
