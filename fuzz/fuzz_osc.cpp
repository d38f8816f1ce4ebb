// OSC packets as perf live receives them (live/osc_packet.h), each message
// then read as VMC input (live/vmc_input.h).
#include <span>
#include <vector>

#include "fuzz_support.h"
#include "live/osc_packet.h"
#include "live/vmc_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return troupe::fuzz::run([&] {
    std::vector<troupe::live::OscMessage> messages;
    troupe::live::decode_osc_packet(std::as_bytes(std::span(data, size)), messages);
    for (const auto& m : messages) (void)troupe::live::read_vmc_input(m);
  });
}
