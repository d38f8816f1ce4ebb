#include "live/osc_encode.h"

#include <lo/lo_lowlevel.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "base/error.h"

namespace troupe::live {

namespace {

struct MessageDeleter {
  void operator()(lo_message m) const { lo_message_free(m); }
};
using MessagePtr = std::unique_ptr<std::remove_pointer_t<lo_message>, MessageDeleter>;

MessagePtr to_lo(const OscMessage& m) {
  if (m.address.empty() || m.address[0] != '/')
    throw base::Error("osc: an address must start with '/', got '" + m.address + "'");
  MessagePtr lo(lo_message_new());
  if (!lo) throw base::Error("osc: out of memory");
  for (const OscArgument& a : m.arguments) {
    int r = 0;
    switch (a.type) {
      case 'f':
        r = lo_message_add_float(lo.get(), static_cast<float>(a.number));
        break;
      case 'd':
        r = lo_message_add_double(lo.get(), a.number);
        break;
      case 'i':
        r = lo_message_add_int32(lo.get(), static_cast<std::int32_t>(a.number));
        break;
      case 's':
        r = lo_message_add_string(lo.get(), a.text.c_str());
        break;
      default:
        throw base::Error(std::string("osc: cannot send an argument of type '") + a.type + "'");
    }
    if (r != 0) throw base::Error("osc: out of memory");
  }
  return lo;
}

std::vector<std::byte> take(void* data, std::size_t size) {
  if (data == nullptr) throw base::Error("osc: could not serialise a message");
  const auto* b = static_cast<const std::byte*>(data);
  std::vector<std::byte> out(b, b + size);
  std::free(data);
  return out;
}

}  // namespace

std::vector<std::byte> encode_osc_message(const OscMessage& message) {
  const MessagePtr lo = to_lo(message);
  std::size_t size = 0;
  void* data = lo_message_serialise(lo.get(), message.address.c_str(), nullptr, &size);
  return take(data, size);
}

std::vector<std::byte> encode_osc_bundle(std::span<const OscMessage> messages) {
  lo_bundle b = lo_bundle_new(LO_TT_IMMEDIATE);
  if (b == nullptr) throw base::Error("osc: out of memory");
  try {
    for (const OscMessage& m : messages) {
      MessagePtr lo = to_lo(m);
      if (lo_bundle_add_message(b, m.address.c_str(), lo.get()) != 0) throw base::Error("osc: out of memory");
      lo.release();  // the bundle owns it now: lo_bundle_free_recursive frees it
    }
  } catch (...) {
    lo_bundle_free_recursive(b);
    throw;
  }
  std::size_t size = 0;
  void* data = lo_bundle_serialise(b, nullptr, &size);
  lo_bundle_free_recursive(b);
  return take(data, size);
}

}  // namespace troupe::live
