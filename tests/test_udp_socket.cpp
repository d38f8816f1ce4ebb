// UDP on loopback: a datagram arrives whole, waiting is bounded, endpoints
// are parsed or refused with what was expected. Loopback only (127.0.0.1).
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "base/error.h"
#include "live/udp_socket.h"

using troupe::live::parse_endpoint;
using troupe::live::UdpEndpoint;
using troupe::live::UdpSocket;

namespace {

std::string error_of(std::string_view text) {
  try {
    parse_endpoint(text, "--listen");
  } catch (const troupe::base::Error& e) {
    return e.what();
  }
  return "no error";
}

std::vector<std::byte> bytes(const std::string& s) {
  std::vector<std::byte> b;
  for (char c : s) b.push_back(static_cast<std::byte>(c));
  return b;
}

}  // namespace

TEST(UdpEndpoint, ParsesHostAndPortOrAPortAlone) {
  const UdpEndpoint a = parse_endpoint("127.0.0.1:39540", "--listen");
  EXPECT_EQ(a.host, "127.0.0.1");
  EXPECT_EQ(a.port, 39540);
  EXPECT_EQ(parse_endpoint("39539", "--send").port, 39539);
  EXPECT_EQ(parse_endpoint("39539", "--send").host, "127.0.0.1");
  EXPECT_EQ(parse_endpoint(":9000", "--send").port, 9000);
  EXPECT_EQ(parse_endpoint("0.0.0.0:9000", "--listen").host, "0.0.0.0");
  EXPECT_EQ(troupe::live::to_string(a), "127.0.0.1:39540");
  const std::string expected = "--listen: expected HOST:PORT (e.g. 127.0.0.1:39540) or a port, got ";
  EXPECT_EQ(error_of("127.0.0.1:70000"), expected + "'127.0.0.1:70000'");
  EXPECT_EQ(error_of("localhost:9000"), expected + "'localhost:9000'");
  EXPECT_EQ(error_of("127.0.0.1:"), expected + "'127.0.0.1:'");
  EXPECT_EQ(error_of("1.2.3:80"), expected + "'1.2.3:80'");
  EXPECT_EQ(error_of("12x"), expected + "'12x'");
  EXPECT_EQ(error_of(""), expected + "nothing");
}

TEST(UdpSocket, ADatagramArrivesWholeOnLoopback) {
  UdpSocket rx = UdpSocket::bind({"127.0.0.1", 0});
  ASSERT_GT(rx.port(), 0);
  UdpSocket tx = UdpSocket::unbound();
  const auto msg = bytes(std::string("/troupe/calibrate\0\0\0,\0\0\0", 24));
  ASSERT_TRUE(tx.send_to({"127.0.0.1", rx.port()}, msg));
  std::vector<std::byte> buffer(2048);
  const std::size_t n = rx.receive(buffer, 2000);
  ASSERT_EQ(n, msg.size());
  EXPECT_TRUE(std::equal(msg.begin(), msg.end(), buffer.begin()));
  // Nothing more: returns 0 without waiting, or after the timeout.
  EXPECT_EQ(rx.receive(buffer, 0), 0u);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(rx.receive(buffer, 50), 0u);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(40));
  // A datagram larger than the buffer: cut, reported at its full size.
  const std::vector<std::byte> big(3000, std::byte{'x'});
  ASSERT_TRUE(tx.send_to({"127.0.0.1", rx.port()}, big));
  EXPECT_EQ(rx.receive(std::span(buffer).first(100), 2000), 3000u);
}

TEST(UdpSocket, ATakenPortIsAClearError) {
  UdpSocket first = UdpSocket::bind({"127.0.0.1", 0});
  try {
    UdpSocket::bind({"127.0.0.1", first.port()});
    FAIL() << "bound twice";
  } catch (const troupe::base::Error& e) {
    EXPECT_EQ(std::string(e.what()), "127.0.0.1:" + std::to_string(first.port()) + ": Address already in use");
  }
}
