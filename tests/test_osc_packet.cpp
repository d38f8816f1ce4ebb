// OSC packets: what liblo encodes the decoder reads back, bundles nest,
// malformed bytes are refused without a crash.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <span>
#include <vector>

#include "base/error.h"
#include "live/osc_encode.h"
#include "live/osc_packet.h"

using troupe::live::decode_osc_packet;
using troupe::live::encode_osc_bundle;
using troupe::live::encode_osc_message;
using troupe::live::OscArgument;
using troupe::live::OscMessage;

namespace {

OscMessage sample_message() {
  return {"/VMC/Ext/Tra/Pos",
          {{'s', 0, "LHR-1A2B"}, {'f', 0.25, {}}, {'f', 1.5, {}}, {'f', -0.125, {}}, {'d', 0.1, {}}, {'i', -7, {}}}};
}

std::vector<OscMessage> decode(std::span<const std::byte> bytes, bool expect_ok = true) {
  std::vector<OscMessage> out;
  EXPECT_EQ(decode_osc_packet(bytes, out), expect_ok);
  return out;
}

// A bundle frame around already encoded elements, written by hand so that
// its framing can be broken on purpose.
std::vector<std::byte> bundle_of(const std::vector<std::vector<std::byte>>& elements) {
  std::vector<std::byte> b;
  for (char c : std::string("#bundle", 8)) b.push_back(static_cast<std::byte>(c));
  for (int k = 0; k < 7; ++k) b.push_back(std::byte{0});
  b.push_back(std::byte{1});  // time tag "immediately"
  for (const auto& e : elements) {
    const auto n = static_cast<std::uint32_t>(e.size());
    for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<std::byte>((n >> s) & 0xff));
    b.insert(b.end(), e.begin(), e.end());
  }
  return b;
}

}  // namespace

TEST(OscPacket, AMessageReadsBackWithItsTypesAndValues) {
  const auto bytes = encode_osc_message(sample_message());
  EXPECT_EQ(bytes.size() % 4, 0u);
  const auto m = decode(bytes);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].address, "/VMC/Ext/Tra/Pos");
  ASSERT_EQ(m[0].arguments.size(), 6u);
  EXPECT_EQ(m[0].arguments[0].type, 's');
  EXPECT_EQ(m[0].arguments[0].text, "LHR-1A2B");
  EXPECT_TRUE(m[0].arguments[0].is_text());
  EXPECT_EQ(m[0].arguments[1].type, 'f');
  EXPECT_EQ(m[0].arguments[1].number, 0.25);
  EXPECT_EQ(m[0].arguments[3].number, -0.125);
  EXPECT_EQ(m[0].arguments[4].type, 'd');
  EXPECT_EQ(m[0].arguments[4].number, 0.1);  // a double stays a double
  EXPECT_EQ(m[0].arguments[5].type, 'i');
  EXPECT_EQ(m[0].arguments[5].number, -7);
  EXPECT_TRUE(m[0].arguments[5].is_number());
}

TEST(OscPacket, BundlesKeepTheirMessagesInOrderAndNest) {
  OscMessage a = sample_message(), b{"/VMC/Ext/OK", {{'i', 1, {}}}}, c{"/troupe/calibrate", {}};
  const auto flat = decode(encode_osc_bundle(std::vector<OscMessage>{a, b, c}));
  ASSERT_EQ(flat.size(), 3u);
  EXPECT_EQ(flat[0].address, a.address);
  EXPECT_EQ(flat[1].address, "/VMC/Ext/OK");
  EXPECT_EQ(flat[2].address, "/troupe/calibrate");
  EXPECT_TRUE(flat[2].arguments.empty());
  // A bundle inside a bundle, by hand.
  const auto nested = bundle_of({encode_osc_message(b), bundle_of({encode_osc_message(a), encode_osc_message(c)})});
  const auto n = decode(nested);
  ASSERT_EQ(n.size(), 3u);
  EXPECT_EQ(n[0].address, "/VMC/Ext/OK");
  EXPECT_EQ(n[1].address, a.address);
  EXPECT_EQ(n[2].address, "/troupe/calibrate");
  // An empty bundle is well formed and says nothing.
  EXPECT_TRUE(decode(bundle_of({})).empty());
  // Appends: what was in `out` stays.
  std::vector<OscMessage> out(1);
  ASSERT_TRUE(decode_osc_packet(encode_osc_message(b), out));
  EXPECT_EQ(out.size(), 2u);
}

TEST(OscPacket, MalformedPacketsAreRefusedKeepingWhatCameBefore) {
  const auto good = encode_osc_message(sample_message());
  // Not a multiple of 4, empty, not starting with '/'.
  EXPECT_TRUE(decode(std::span(good).first(good.size() - 1), false).empty());
  EXPECT_TRUE(decode({}, false).empty());
  auto no_slash = good;
  no_slash[0] = std::byte{'V'};
  EXPECT_TRUE(decode(no_slash, false).empty());
  // A string argument cut short: liblo refuses it.
  EXPECT_TRUE(decode(std::span(good).first(good.size() - 8), false).empty());
  // A bundle whose second element claims more bytes than there are: the
  // first element is kept.
  auto broken = bundle_of({good, good});
  broken[16 + 4 + good.size() + 3] = std::byte{0x7f};
  EXPECT_EQ(decode(broken, false).size(), 1u);
  // A zero-sized element, a truncated size.
  EXPECT_TRUE(decode(bundle_of({{}}), false).empty());
  auto cut = bundle_of({good});
  cut.resize(18);
  cut.resize(20);  // 4 bytes of an element size that says 0
  EXPECT_TRUE(decode(cut, false).empty());
}

TEST(OscPacket, BundlesNestedTooDeeplyAreRefused) {
  std::vector<std::byte> b = encode_osc_message({"/troupe/calibrate", {}});
  for (int depth = 1; depth <= troupe::live::kMaxOscBundleDepth; ++depth) b = bundle_of({b});
  EXPECT_EQ(decode(b).size(), 1u);  // at the limit
  EXPECT_TRUE(decode(bundle_of({b}), false).empty());
}

TEST(OscPacket, TooManyMessagesOrBytesAreRefused) {
  const auto small = encode_osc_message({"/a", {}});
  std::vector<std::vector<std::byte>> many(troupe::live::kMaxOscMessagesPerPacket + 1, small);
  const auto b = bundle_of(many);
  EXPECT_EQ(decode(b, false).size(), troupe::live::kMaxOscMessagesPerPacket);
  std::vector<std::byte> huge(troupe::live::kMaxOscPacketBytes + 1, std::byte{0});
  EXPECT_TRUE(decode(huge, false).empty());
}

TEST(OscPacket, RandomAndMutatedBytesNeverCrash) {
  std::mt19937 rng(12345);
  const auto good = encode_osc_bundle(std::vector<OscMessage>{sample_message(), {"/VMC/Ext/OK", {{'i', 1, {}}}}});
  long accepted = 0;
  for (int n = 0; n < 20000; ++n) {
    std::vector<std::byte> b = good;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < flips; ++k) b[rng() % b.size()] = static_cast<std::byte>(rng() & 0xff);
    if (rng() % 3 == 0) b.resize(rng() % (b.size() + 1));
    std::vector<OscMessage> out;
    if (decode_osc_packet(b, out)) ++accepted;
    for (const auto& m : out) EXPECT_FALSE(m.address.empty());
  }
  EXPECT_GT(accepted, 0);  // some mutants only change a value
}

TEST(OscEncode, RefusesWhatOscCannotSay) {
  EXPECT_THROW(encode_osc_message({"no-slash", {}}), troupe::base::Error);
  EXPECT_THROW(encode_osc_message({"/a", {{'b', 0, {}}}}), troupe::base::Error);
  EXPECT_THROW(encode_osc_bundle(std::vector<OscMessage>{{"/a", {}}, {"", {}}}), troupe::base::Error);
}
