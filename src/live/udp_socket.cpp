#include "live/udp_socket.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <utility>

#include "base/error.h"
#include "base/text.h"

namespace troupe::live {

namespace {

sockaddr_in address_of(const UdpEndpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(e.port);
  if (inet_pton(AF_INET, e.host.c_str(), &a.sin_addr) != 1)
    throw base::Error("'" + e.host + "' is not an IPv4 address such as 127.0.0.1");
  return a;
}

[[noreturn]] void fail(const std::string& where) { throw base::Error(where + ": " + std::strerror(errno)); }

}  // namespace

UdpEndpoint parse_endpoint(std::string_view text, std::string_view what) {
  const auto bad = [&]() -> base::Error {
    return base::Error(std::string(what) + ": expected HOST:PORT (e.g. 127.0.0.1:39540) or a port, got " +
                       (text.empty() ? std::string("nothing") : base::quote_token(text)));
  };
  UdpEndpoint e;
  std::string_view port = text;
  if (const auto colon = text.rfind(':'); colon != std::string_view::npos) {
    if (colon > 0) e.host = std::string(text.substr(0, colon));
    port = text.substr(colon + 1);
  }
  unsigned value = 0;
  const auto r = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || r.ec != std::errc() || r.ptr != port.data() + port.size() || value > 65535) throw bad();
  e.port = static_cast<std::uint16_t>(value);
  in_addr probe{};
  if (inet_pton(AF_INET, e.host.c_str(), &probe) != 1) throw bad();
  return e;
}

std::string to_string(const UdpEndpoint& e) { return e.host + ":" + std::to_string(e.port); }

UdpSocket UdpSocket::unbound() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) fail("udp socket");
  return UdpSocket(fd);
}

UdpSocket UdpSocket::bind(const UdpEndpoint& local) {
  UdpSocket s = unbound();
  const sockaddr_in a = address_of(local);
  if (::bind(s.fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) fail(to_string(local));
  return s;
}

UdpSocket::UdpSocket(UdpSocket&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(o.fd_, -1);
  }
  return *this;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

std::uint16_t UdpSocket::port() const {
  sockaddr_in a{};
  socklen_t n = sizeof a;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n) != 0) return 0;
  return ntohs(a.sin_port);
}

std::size_t UdpSocket::receive(std::span<std::byte> buffer, int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeout_ms < 0 ? 0 : timeout_ms);
  if (ready < 0) {
    if (errno == EINTR) return 0;  // a signal (Ctrl+C): the caller looks at its flags
    fail("udp receive");
  }
  if (ready == 0) return 0;
  const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), MSG_TRUNC | MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR || errno == ECONNREFUSED) return 0;
    fail("udp receive");
  }
  return static_cast<std::size_t>(n);
}

bool UdpSocket::send_to(const UdpEndpoint& to, std::span<const std::byte> datagram) {
  const sockaddr_in a = address_of(to);
  const ssize_t n =
      ::sendto(fd_, datagram.data(), datagram.size(), MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  return n == static_cast<ssize_t>(datagram.size());
}

}  // namespace troupe::live
