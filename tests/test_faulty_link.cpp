// The lossy, jittery link of perf send: drops at the rate asked, delays
// within the jitter (reordering), the same for the same seed.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "base/error.h"
#include "live/faulty_link.h"

using troupe::live::FaultyLink;

namespace {

std::vector<std::byte> tagged(int k) { return {static_cast<std::byte>(k & 0xff), static_cast<std::byte>(k >> 8)}; }
int tag(const std::vector<std::byte>& b) { return std::to_integer<int>(b[0]) | (std::to_integer<int>(b[1]) << 8); }

// Pushes n datagrams 10 ms apart and drains the link; the tags in arrival order.
std::vector<int> run(FaultyLink& link, int n) {
  std::vector<int> order;
  std::vector<std::byte> out;
  for (int k = 0; k < n; ++k) {
    const double now = k * 0.01;
    link.push(tagged(k), now);
    while (link.pop_due(now, out)) order.push_back(tag(out));
  }
  while (link.pop_due(1e9, out)) order.push_back(tag(out));
  return order;
}

}  // namespace

TEST(FaultyLink, APerfectLinkDeliversEverythingAtOnceInOrder) {
  FaultyLink link(0, 0, 1);
  std::vector<std::byte> out;
  link.push(tagged(1), 5.0);
  EXPECT_EQ(link.next_due_s(), 5.0);
  EXPECT_FALSE(link.pop_due(4.999, out));
  ASSERT_TRUE(link.pop_due(5.0, out));
  EXPECT_EQ(tag(out), 1);
  EXPECT_TRUE(std::isinf(link.next_due_s()));
  const auto order = run(link, 100);
  ASSERT_EQ(order.size(), 100u);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(order[static_cast<std::size_t>(k)], k);
}

TEST(FaultyLink, LossRateAndJitterReordering) {
  FaultyLink link(0.25, 0.05, 42);
  const auto order = run(link, 4000);
  EXPECT_EQ(link.pushed(), 4000);
  EXPECT_EQ(static_cast<long>(order.size()) + link.dropped(), 4000);
  EXPECT_NEAR(static_cast<double>(link.dropped()) / 4000, 0.25, 0.03);
  int overtaken = 0;
  for (std::size_t k = 1; k < order.size(); ++k) overtaken += order[k] < order[k - 1];
  EXPECT_GT(overtaken, 100);  // 50 ms of jitter over 10 ms spacing reorders often
  // The same seed, the same faults.
  FaultyLink again(0.25, 0.05, 42);
  EXPECT_EQ(run(again, 4000), order);
}

TEST(FaultyLink, RefusesRatesOutsideTheirRange) {
  EXPECT_THROW(FaultyLink(-0.1, 0, 1), troupe::base::Error);
  EXPECT_THROW(FaultyLink(1.5, 0, 1), troupe::base::Error);
  EXPECT_THROW(FaultyLink(0, std::nan(""), 1), troupe::base::Error);
  EXPECT_THROW(FaultyLink(0, 11, 1), troupe::base::Error);
}
