// OSC messages and bundles into packets, with liblo: what troupe sends
// (perf send's tracker messages, perf live's performer bundles) and what
// the tests feed the decoder.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "live/osc_packet.h"

namespace troupe::live {

// One message as a packet. Arguments of type 'f' (float32), 'd', 'i'
// (int32) are written from `number`, 's' from `text`; throws base::Error
// for any other type or an address that does not start with '/'.
std::vector<std::byte> encode_osc_message(const OscMessage& message);

// The messages as one bundle with the "immediately" time tag.
std::vector<std::byte> encode_osc_bundle(std::span<const OscMessage> messages);

}  // namespace troupe::live
