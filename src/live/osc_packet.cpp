#include "live/osc_packet.h"

#include <lo/lo_lowlevel.h>

#include <cstdint>
#include <cstring>
#include <memory>

namespace troupe::live {

namespace {

constexpr char kBundleTag[8] = {'#', 'b', 'u', 'n', 'd', 'l', 'e', '\0'};

std::uint32_t big_endian_u32(const std::byte* p) {
  return (std::to_integer<std::uint32_t>(p[0]) << 24) | (std::to_integer<std::uint32_t>(p[1]) << 16) |
         (std::to_integer<std::uint32_t>(p[2]) << 8) | std::to_integer<std::uint32_t>(p[3]);
}

struct MessageDeleter {
  void operator()(lo_message m) const { lo_message_free(m); }
};

bool decode_message(std::span<const std::byte> bytes, std::vector<OscMessage>& out) {
  if (bytes.empty() || std::to_integer<char>(bytes[0]) != '/') return false;
  // liblo reads from a mutable buffer; it gets a copy.
  std::vector<std::byte> copy(bytes.begin(), bytes.end());
  int result = 0;
  const std::unique_ptr<std::remove_pointer_t<lo_message>, MessageDeleter> m(
      lo_message_deserialise(copy.data(), copy.size(), &result));
  if (!m || result != 0) return false;
  OscMessage msg;
  // The address is the packet's first string, which liblo has checked is
  // terminated inside the message.
  msg.address.assign(reinterpret_cast<const char*>(copy.data()),
                     strnlen(reinterpret_cast<const char*>(copy.data()), copy.size()));
  const char* types = lo_message_get_types(m.get());
  const int argc = lo_message_get_argc(m.get());
  lo_arg** argv = lo_message_get_argv(m.get());
  if (argc < 0 || (argc > 0 && (types == nullptr || argv == nullptr))) return false;
  msg.arguments.resize(static_cast<std::size_t>(argc));
  for (int k = 0; k < argc; ++k) {
    OscArgument& a = msg.arguments[static_cast<std::size_t>(k)];
    a.type = types[k];
    // liblo's arguments sit at 4-byte offsets in its buffer while lo_arg
    // (a union with 8-byte members) wants 8: read them by copying bytes.
    const auto* v = reinterpret_cast<const unsigned char*>(argv[k]);
    const auto read = [v](auto value) {
      std::memcpy(&value, v, sizeof value);
      return value;
    };
    switch (a.type) {
      case LO_INT32:
        a.number = read(std::int32_t{});
        break;
      case LO_INT64:
        a.number = static_cast<double>(read(std::int64_t{}));
        break;
      case LO_FLOAT:
        a.number = read(float{});
        break;
      case LO_DOUBLE:
        a.number = read(double{});
        break;
      case LO_TRUE:
        a.number = 1;
        break;
      case LO_FALSE:
        a.number = 0;
        break;
      case LO_STRING:
      case LO_SYMBOL:
        a.text = reinterpret_cast<const char*>(v);
        break;
      default:
        break;
    }
  }
  out.push_back(std::move(msg));
  return true;
}

bool decode(std::span<const std::byte> bytes, int depth, std::size_t limit, std::vector<OscMessage>& out) {
  if (bytes.empty() || bytes.size() % 4 != 0) return false;
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kBundleTag, 8) == 0) {
    if (depth >= kMaxOscBundleDepth || bytes.size() < 16) return false;
    std::size_t at = 16;  // the tag, then the time tag
    while (at < bytes.size()) {
      if (bytes.size() - at < 4) return false;
      const std::uint32_t size = big_endian_u32(bytes.data() + at);
      at += 4;
      if (size == 0 || size % 4 != 0 || size > bytes.size() - at) return false;
      if (!decode(bytes.subspan(at, size), depth + 1, limit, out)) return false;
      at += size;
    }
    return true;
  }
  if (out.size() >= limit) return false;
  return decode_message(bytes, out);
}

}  // namespace

bool OscArgument::is_number() const {
  return type == LO_INT32 || type == LO_INT64 || type == LO_FLOAT || type == LO_DOUBLE || type == LO_TRUE ||
         type == LO_FALSE;
}

bool decode_osc_packet(std::span<const std::byte> packet, std::vector<OscMessage>& out) {
  if (packet.size() > kMaxOscPacketBytes) return false;
  return decode(packet, 0, out.size() + kMaxOscMessagesPerPacket, out);
}

}  // namespace troupe::live
