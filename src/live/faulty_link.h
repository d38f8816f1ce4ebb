// A network that loses and delays datagrams, for senders that test a
// receiver (perf send --loss --jitter-ms): each datagram pushed is dropped
// with probability `loss`, else delivered after a delay drawn uniformly
// from [0, jitter] seconds, so a later datagram may overtake it (reordering,
// as on Wi-Fi). Deterministic for a seed. Times are the caller's clock, s.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <random>
#include <vector>

namespace troupe::live {

class FaultyLink {
 public:
  // Throws base::Error for a loss outside [0, 1] or a jitter outside [0, 10] s.
  FaultyLink(double loss, double jitter_s, std::uint64_t seed);

  void push(std::vector<std::byte> datagram, double now_s);
  // The earliest datagram due at or before now_s, into `out`; false when none is.
  bool pop_due(double now_s, std::vector<std::byte>& out);
  // When the next one is due (infinity when none waits).
  double next_due_s() const;

  long pushed() const { return pushed_; }
  long dropped() const { return dropped_; }
  std::size_t waiting() const { return queue_.size(); }

 private:
  double loss_, jitter_s_;
  std::mt19937_64 rng_;
  std::multimap<double, std::vector<std::byte>> queue_;  // due time → datagram
  long pushed_ = 0, dropped_ = 0;
};

}  // namespace troupe::live
