#include "live/faulty_link.h"

#include <limits>
#include <string>

#include "base/error.h"

namespace troupe::live {

FaultyLink::FaultyLink(double loss, double jitter_s, std::uint64_t seed)
    : loss_(loss), jitter_s_(jitter_s), rng_(seed) {
  if (!(loss >= 0 && loss <= 1)) throw base::Error("packet loss must be between 0 and 1, got " + std::to_string(loss));
  if (!(jitter_s >= 0 && jitter_s <= 10))
    throw base::Error("jitter must be between 0 and 10 s, got " + std::to_string(jitter_s));
}

void FaultyLink::push(std::vector<std::byte> datagram, double now_s) {
  ++pushed_;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  if (loss_ > 0 && unit(rng_) < loss_) {
    ++dropped_;
    return;
  }
  const double delay = jitter_s_ > 0 ? unit(rng_) * jitter_s_ : 0.0;
  queue_.emplace(now_s + delay, std::move(datagram));
}

bool FaultyLink::pop_due(double now_s, std::vector<std::byte>& out) {
  if (queue_.empty() || queue_.begin()->first > now_s) return false;
  out = std::move(queue_.begin()->second);
  queue_.erase(queue_.begin());
  return true;
}

double FaultyLink::next_due_s() const {
  return queue_.empty() ? std::numeric_limits<double>::infinity() : queue_.begin()->first;
}

}  // namespace troupe::live
