#include "perf_live/tracker_playback.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "base/clock.h"
#include "base/error.h"
#include "live/faulty_link.h"

namespace troupe::perf_live {

PlaybackResult play_trackers(const perf::SensorStream& stream, const live::UdpEndpoint& to, const PlaybackOptions& o,
                             const std::function<void(long, long, long)>& progress) {
  if (stream.frame_count() < 2) throw base::Error("a stream to send needs at least 2 frames");
  if (!(o.rate_hz >= 0 && o.rate_hz <= 1000)) throw base::Error("the rate must be between 0 and 1000 Hz");
  if (o.loops < 1) throw base::Error("loops must be at least 1");
  const double span_s = stream.times.back() - stream.times.front();
  PlaybackResult r;
  r.rate_hz = o.rate_hz > 0 ? o.rate_hz : (stream.frame_count() - 1) / span_s;
  const long frames_per_loop = static_cast<long>(std::floor(span_s * r.rate_hz + 1e-9)) + 1;
  r.frames = frames_per_loop * o.loops;

  live::FaultyLink link(o.loss, o.jitter_s, o.seed);
  live::UdpSocket socket = live::UdpSocket::unbound();
  std::vector<perf::SensorSample> samples(static_cast<std::size_t>(stream.sensor_count()));
  std::vector<std::byte> datagram;
  const auto t0 = base::Clock::now();
  const auto at = [&](double s) {
    return t0 + std::chrono::duration_cast<base::Clock::duration>(std::chrono::duration<double>(s));
  };
  // Sends what the link has due by now; sleeps until `until_s`, sending what
  // falls due on the way.
  const auto deliver_until = [&](double until_s) {
    for (;;) {
      const double now = base::seconds_since(t0);
      while (link.pop_due(now, datagram)) (socket.send_to(to, datagram) ? r.sent : r.refused) += 1;
      if (now >= until_s) return;
      std::this_thread::sleep_until(at(std::min(until_s, link.next_due_s())));
    }
  };
  double last_report = 0;
  for (long k = 0; k < r.frames; ++k) {
    const double tick_s = static_cast<double>(k) / r.rate_hz;
    deliver_until(tick_s);
    const double stream_t = stream.times.front() + static_cast<double>(k % frames_per_loop) / r.rate_hz;
    perf::sample_stream_at(stream, stream_t, samples);
    link.push(tracker_bundle(stream.names, samples, tick_s, o.units_per_metre, o.address), base::seconds_since(t0));
    deliver_until(tick_s);
    if (progress && tick_s - last_report >= 1.0) {
      last_report = tick_s;
      progress(k + 1, r.frames, link.dropped());
    }
  }
  while (link.waiting() > 0) deliver_until(link.next_due_s());  // the jitter's stragglers
  r.dropped = link.dropped();
  r.seconds = base::seconds_since(t0);
  return r;
}

}  // namespace troupe::perf_live
