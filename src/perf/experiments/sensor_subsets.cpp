#include "perf/experiments/sensor_subsets.h"

#include <fmt/core.h>

#include <cmath>

#include "perf/experiments/driver.h"
#include "perf/experiments/finding_text.h"

namespace troupe::perf::experiments {

namespace {

// The thesis's names of the default layout's sensors, in layout order.
const std::array<const char*, kSensors> kSensorNames = {"pelvis", "hand_l", "hand_r", "ankle_l", "ankle_r"};
const std::array<const char*, kSensors> kThesisNames = {"PEL", "LH", "RH", "LA", "RA"};

}  // namespace

int count_of(Mask m) {
  int c = 0;
  for (int i = 0; i < kSensors; ++i) c += (m >> i) & 1u ? 1 : 0;
  return c;
}

std::string label_of(Mask m) {
  std::string s;
  for (int i = 0; i < kSensors; ++i)
    if ((m >> i) & 1u) s += (s.empty() ? "" : "+") + std::string(kThesisNames[static_cast<std::size_t>(i)]);
  return s;
}

Mask mask_of(const std::string& label) {
  Mask m = 0;
  std::size_t start = 0;
  while (start <= label.size()) {
    const std::size_t end = std::min(label.find('+', start), label.size());
    const std::string name = label.substr(start, end - start);
    for (int i = 0; i < kSensors; ++i)
      if (name == kThesisNames[static_cast<std::size_t>(i)]) m |= 1u << i;
    start = end + 1;
  }
  return m;
}

std::vector<std::string> names_of(Mask m) {
  std::vector<std::string> out;
  for (int i = 0; i < kSensors; ++i)
    if ((m >> i) & 1u) out.emplace_back(kSensorNames[static_cast<std::size_t>(i)]);
  return out;
}

int motion_of(const std::string& file) {
  const std::string t = content_type(file);
  if (t.rfind("walk", 0) == 0) return kWalking;
  if (t == "punch" || t == "slash") return kStriking;
  return -1;
}

std::vector<SubsetResult> subset_results(const Outcome& o) {
  std::vector<SubsetResult> rs;
  const Table& t = o.tables[0];
  for (const Row& row : t.rows) {
    SubsetResult r;
    r.label = row.label;
    r.mask = mask_of(row.label);
    r.count = count_of(r.mask);
    r.mjae_deg = t.real(row, "mjae_deg");
    r.mpjpe_cm = t.real(row, "mpjpe_cm");
    if (o.tables.size() > 1) {
      const Table& m = o.tables[1];
      for (const Row& mr : m.rows) {
        if (mr.label != row.label) continue;
        for (std::size_t u = 0; u < kMotions; ++u)
          if (m.field(mr, "motion") == kMotionNames[u]) {
            r.motion_mjae[u] = m.real(mr, "mjae_deg");
            r.motion_mpjpe[u] = m.real(mr, "mpjpe_cm");
            r.motion_frames[u] = static_cast<long long>(m.real(mr, "frames"));
            r.motion_clips[u] = static_cast<long long>(m.real(mr, "clips"));
          }
      }
    }
    rs.push_back(std::move(r));
  }
  return rs;
}

namespace {

// Index of the lowest joint angle error among results with `count` sensors
// (count 0: all), over all clips or one kind of motion; -1 when none.
int best_of(const std::vector<SubsetResult>& rs, int count, int motion = -1) {
  int best = -1;
  auto err = [&](const SubsetResult& r) {
    return motion < 0 ? r.mjae_deg : r.motion_mjae[static_cast<std::size_t>(motion)];
  };
  for (std::size_t i = 0; i < rs.size(); ++i) {
    if (count > 0 && rs[i].count != count) continue;
    if (best < 0 || err(rs[i]) < err(rs[static_cast<std::size_t>(best)])) best = static_cast<int>(i);
  }
  return best;
}

const SubsetResult* find_mask(const std::vector<SubsetResult>& rs, Mask m) {
  for (const auto& r : rs)
    if (r.mask == m) return &r;
  return nullptr;
}

// "The thesis (15 setups) found ...": its picks per kind of motion, ranked among the subsets of three here.
std::string thesis_picks(const std::vector<SubsetResult>& rs) {
  struct Pick {
    int motion;
    Mask mask;
    const char* thesis;
  };
  const std::array<Pick, 2> picks = {Pick{kWalking, kPelvis | kAnkles, "RA+LA+PEL for walking"},
                                     Pick{kStriking, kPelvis | kHands, "RH+LH+PEL for boxing"}};
  std::string f = "The thesis (15 setups) found three well-placed sensors about as good as more";
  for (std::size_t p = 0; p < picks.size(); ++p) {
    const Pick& pk = picks[p];
    f += std::string(p ? "; " : ": ") + pk.thesis;
    const int m = pk.motion;
    const int b = best_of(rs, 3, m);
    const SubsetResult* t = find_mask(rs, pk.mask);
    if (b < 0 || !t || t->motion_frames[static_cast<std::size_t>(m)] == 0) {
      f += fmt::format(" (no {} clip or that subset here)", kMotionNames[static_cast<std::size_t>(m)]);
      continue;
    }
    const auto u = static_cast<std::size_t>(m);
    int rank = 1, rank_cm = 1, of = 0;
    for (const auto& r : rs)
      if (r.count == 3) {
        ++of;
        if (r.motion_mjae[u] < t->motion_mjae[u]) ++rank;
        if (r.motion_mpjpe[u] < t->motion_mpjpe[u]) ++rank_cm;
      }
    const auto& rb = rs[static_cast<std::size_t>(b)];
    f += fmt::format(
        ": on the {} {} clips here the best three are {} ({}, {:.2f} cm); {} ranks {} of {} by joint "
        "angle ({}) and {} by joint position ({:.2f} cm)",
        t->motion_clips[u], kMotionNames[u], rb.label, deg(rb.motion_mjae[u]), rb.motion_mpjpe[u], t->label, rank, of,
        deg(t->motion_mjae[u]), rank_cm, t->motion_mpjpe[u]);
  }
  return f;
}

}  // namespace

std::string sensors_finding(const std::vector<SubsetResult>& rs, const Context& ctx, const Outcome& o,
                            const std::string& database) {
  const int max_frames = frames_per_clip(ctx);
  std::string f = fmt::format(
      "Sensor subsets (thesis fig. 3.6), kcca, {} subsets on {} held-out clips ({} test frames{}), each subset with "
      "its own database of {} clips ({} frames: {}){}. ",
      rs.size(), o.test_clips, o.test_frames, max_frames > 0 ? fmt::format(", at most {} per clip", max_frames) : "",
      static_cast<long long>(o.numbers.at("db_clip_count")), static_cast<long long>(o.numbers.at("db_clip_frames")),
      database, ctx.quick ? " (--quick: a tiny database, few clips and subsets; not the experiment's result)" : "");
  // Best of each size and the mean of each size.
  std::string best, means;
  for (int c = 1; c <= kSensors; ++c) {
    const int b = best_of(rs, c);
    if (b < 0) continue;
    const auto& r = rs[static_cast<std::size_t>(b)];
    best += fmt::format("{}{}: {} ({}, {:.2f} cm)", best.empty() ? "" : "; ", c, r.label, deg(r.mjae_deg), r.mpjpe_cm);
    double sum = 0;
    int n = 0;
    for (const auto& x : rs)
      if (x.count == c) {
        sum += x.mjae_deg;
        ++n;
      }
    means += fmt::format("{}{} with {} sensor{}", means.empty() ? "" : ", ", deg(sum / n), c, c == 1 ? "" : "s");
  }
  f += "Best subset of each size (joint angle, joint position error): " + best + ". ";
  f += "Averaged over the subsets of each size the joint angle error goes " + means + ". ";
  const SubsetResult* all = find_mask(rs, kAll);
  const int best3 = best_of(rs, 3);
  if (all && best3 >= 0) {
    const auto& r3 = rs[static_cast<std::size_t>(best3)];
    const double d = r3.mjae_deg - all->mjae_deg;
    f += fmt::format("The best three ({}) are {:.2f}° {} than all five ({}). ", r3.label, std::fabs(d),
                     d >= 0 ? "worse" : "better", deg(all->mjae_deg));
  }
  int no_pelvis = -1;
  for (std::size_t i = 0; i < rs.size(); ++i)
    if (!(rs[i].mask & kPelvis) && (no_pelvis < 0 || rs[i].mjae_deg < rs[static_cast<std::size_t>(no_pelvis)].mjae_deg))
      no_pelvis = static_cast<int>(i);
  const SubsetResult* pel = find_mask(rs, kPelvis);
  if (pel && no_pelvis >= 0)
    f += fmt::format("The pelvis alone gives {}; the best subset without it is {} ({}). ", deg(pel->mjae_deg),
                     rs[static_cast<std::size_t>(no_pelvis)].label,
                     deg(rs[static_cast<std::size_t>(no_pelvis)].mjae_deg));
  f += thesis_picks(rs);
  f += ". ee_cm is the world-space error of both hands and both ankles whether or not they carry a sensor "
       "(it includes the calibration's drift with distance walked); sensors.csv and sensors_motions.csv hold every "
       "number.";
  return f;
}

}  // namespace troupe::perf::experiments
