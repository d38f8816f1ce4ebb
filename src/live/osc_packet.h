// OSC packets (the payload of one UDP datagram) into messages. liblo
// (Debian liblo-dev) decodes each message: its address, type tags and
// arguments. A bundle's framing ("#bundle", an 8-byte time tag, then
// elements each prefixed by its size, big-endian) is walked here, nested
// at most kMaxOscBundleDepth deep; time tags are ignored (VMC senders send
// every bundle for immediate use). Nothing here touches the network.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace troupe::live {

inline constexpr int kMaxOscBundleDepth = 8;
inline constexpr std::size_t kMaxOscPacketBytes = 65507;  // the largest UDP payload over IPv4
inline constexpr std::size_t kMaxOscMessagesPerPacket = 4096;

// One argument: OSC's numbers (i, h, f, d; T and F as 1 and 0) as a double,
// strings (s, S) as text; any other type keeps only its tag.
struct OscArgument {
  char type = 0;
  double number = 0;
  std::string text;

  bool is_number() const;
  bool is_text() const { return type == 's' || type == 'S'; }
};

struct OscMessage {
  std::string address;  // e.g. "/VMC/Ext/Tra/Pos"
  std::vector<OscArgument> arguments;
};

// Appends the packet's messages to `out` in order and returns true; returns
// false for a malformed packet (a size that is not a multiple of 4, a bad
// bundle frame, a bundle nested deeper than kMaxOscBundleDepth, more than
// kMaxOscMessagesPerPacket messages, or a message liblo refuses), keeping in
// `out` the messages before the fault. Never throws for bad bytes.
bool decode_osc_packet(std::span<const std::byte> packet, std::vector<OscMessage>& out);

}  // namespace troupe::live
