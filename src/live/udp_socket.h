// A UDP socket for OSC datagrams (POSIX, IPv4): bound to one address
// (perf live --listen 127.0.0.1:39540), or unbound for sending only.
// Receiving waits at most a timeout; nothing blocks longer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace troupe::live {

struct UdpEndpoint {
  std::string host = "127.0.0.1";  // a dotted IPv4 address ("0.0.0.0": every interface, for --listen)
  std::uint16_t port = 0;          // 0 when binding: the system picks one (tests)
};

// "HOST:PORT" or ":PORT" (host 127.0.0.1) or "PORT"; `what` names the option
// in the error. Throws base::Error for anything else, naming what was expected.
UdpEndpoint parse_endpoint(std::string_view text, std::string_view what);
std::string to_string(const UdpEndpoint& e);

class UdpSocket {
 public:
  // Throws base::Error when the socket cannot be made or bound (e.g. the
  // port is taken: "127.0.0.1:39540: Address already in use").
  static UdpSocket bind(const UdpEndpoint& local);
  static UdpSocket unbound();
  UdpSocket(UdpSocket&& o) noexcept;
  UdpSocket& operator=(UdpSocket&& o) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket();

  // The port it is bound to (after bind with port 0: the one chosen).
  std::uint16_t port() const;

  // Waits up to timeout_ms (0: does not wait) for one datagram and copies
  // it into `buffer`; returns its size, 0 when none came (or an empty one
  // came: no OSC packet is empty). A datagram larger
  // than the buffer is cut to it and reported as its full size (the caller
  // counts it malformed). Throws base::Error only for a broken socket.
  std::size_t receive(std::span<std::byte> buffer, int timeout_ms);

  // Sends one datagram to an endpoint from parse_endpoint; false (never
  // throws) when the system refuses it (no receiver yet is not an error on
  // UDP).
  bool send_to(const UdpEndpoint& to, std::span<const std::byte> datagram);

 private:
  explicit UdpSocket(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace troupe::live
