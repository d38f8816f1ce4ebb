// Scenes from trajectories (crowd/import.h): format detection, the CSV
// reader's errors, resampling through the observations, and the
// walking-together interactions holding exactly (eq. 4.1, 4.2).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "base/error.h"
#include "crowd/import.h"
#include "crowd/polygon.h"
#include "test_support.h"

namespace {

using troupe::test::error_of;

using troupe::crowd::Character;
using troupe::crowd::ImportOptions;
using troupe::crowd::Scene;
using troupe::crowd::TrackPoint;
using troupe::crowd::Vec2;

TEST(CrowdImport, TellsTheFormatFromTheContent) {
  EXPECT_EQ(troupe::crowd::detect_trajectory_format("\n# comment\n1,2,3.5,4\n", "a.txt"), "csv");
  EXPECT_EQ(troupe::crowd::detect_trajectory_format("id,frame,x,y\n1,2,3,4\n", "a.txt"), "csv");
  EXPECT_EQ(troupe::crowd::detect_trajectory_format("  7.8e+02 1 8.4 0 3.5 1.6 0 0.17\n", "b.csv"), "obsmat");
  const std::string e = error_of([] { troupe::crowd::detect_trajectory_format("\n1 2 3\n", "bad.txt"); });
  EXPECT_NE(e.find("bad.txt:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("obsmat line (8 numbers) or CSV id,frame,x,y"), std::string::npos) << e;
  EXPECT_NE(error_of([] { troupe::crowd::detect_trajectory_format("", "empty.txt"); }).find("empty"),
            std::string::npos);
}

TEST(CrowdImport, CsvErrorsNameTheLine) {
  using troupe::crowd::parse_trajectory_csv;
  EXPECT_EQ(parse_trajectory_csv("id,frame,x,y\n1,0,0.5,1\n1,1,0.6,1\n", "t.csv").size(), 2u);
  std::string e = error_of([] { parse_trajectory_csv("1,0,0,0\n1,1,nan,0\n", "t.csv"); });
  EXPECT_NE(e.find("t.csv:2: expected a finite number for x"), std::string::npos) << e;
  e = error_of([] { parse_trajectory_csv("1,0,0,0\n1,1,0\n", "t.csv"); });
  EXPECT_NE(e.find("t.csv:2: expected 4 comma-separated fields"), std::string::npos) << e;
  e = error_of([] { parse_trajectory_csv("1.5,0,0,0\n", "t.csv"); });
  EXPECT_NE(e.find("t.csv:1: expected a whole number for id"), std::string::npos) << e;
  e = error_of([] { parse_trajectory_csv("id,frame,x,y\n", "t.csv"); });
  EXPECT_NE(e.find("no trajectory rows"), std::string::npos) << e;
}

TEST(CrowdImport, ResamplesThroughTheObservations) {
  // Observations every 10 source frames at 25 fps (0.4 s): a curve.
  std::vector<TrackPoint> pts;
  for (int k = 0; k < 10; ++k) pts.push_back({7, 10 * k, 1.2 * k, std::sin(0.5 * k)});
  ImportOptions o;
  o.fps = 30;
  troupe::crowd::ImportReport rep;
  const Scene s = troupe::crowd::scene_from_tracks(pts, 25, {}, o, &rep);
  ASSERT_EQ(s.characters.size(), 1u);
  const Character& c = s.characters[0];
  EXPECT_EQ(c.id, 7);
  EXPECT_EQ(c.start_frame, 0);
  // 3.6 s at 30 fps: frames 0..108.
  ASSERT_EQ(c.path.size(), 109u);
  ASSERT_EQ(c.time.size(), c.path.size());
  for (int k = 0; k < 10; ++k) {  // at every observation time (frame 12k) the observed position
    const Vec2 p = c.path[static_cast<std::size_t>(12 * k)];
    EXPECT_NEAR(p.x, 1.2 * k, 1e-9) << k;
    EXPECT_NEAR(p.y, std::sin(0.5 * k), 1e-9) << k;
    EXPECT_NEAR(c.time[static_cast<std::size_t>(12 * k)], 0.4 * k, 1e-12);
  }
  for (std::size_t i = 1; i < c.path.size(); ++i) {
    EXPECT_GT(c.time[i], c.time[i - 1]);
    EXPECT_NEAR(c.path[i].x - c.path[i - 1].x, 0.1, 0.02) << i;  // 3 m/s, smooth: 0.1 m per frame
  }
  EXPECT_EQ(rep.pedestrians, 1);
  EXPECT_EQ(rep.dropped, 0);
}

TEST(CrowdImport, DropsPedestriansSeenTooBriefly) {
  std::vector<TrackPoint> pts = {{1, 0, 0, 0}, {1, 10, 1, 0}, {2, 3, 5, 5}};
  troupe::crowd::ImportReport rep;
  const Scene s = troupe::crowd::scene_from_tracks(pts, 25, {}, ImportOptions{}, &rep);
  EXPECT_EQ(s.characters.size(), 1u);
  EXPECT_EQ(rep.dropped, 1);
  EXPECT_NE(error_of([&] {
              troupe::crowd::scene_from_tracks({{2, 3, 5, 5}}, 25, {}, ImportOptions{});
            }).find("no pedestrian"),
            std::string::npos);
  ImportOptions bad;
  bad.fps = 0;
  EXPECT_NE(error_of([&] { troupe::crowd::scene_from_tracks(pts, 25, {}, bad); }).find("fps must be a positive"),
            std::string::npos);
}

TEST(CrowdImport, GroupsBecomeInteractionsThatHoldExactly) {
  // Two walking side by side (1 m apart) on a gentle curve, a third alone.
  std::vector<TrackPoint> pts;
  for (int k = 0; k < 20; ++k) {
    const double x = 1.3 * 0.4 * k, y = 0.05 * k * k * 0.16;
    pts.push_back({1, 10 * k, x, y});
    pts.push_back({2, 10 * k, x + 0.1, y + 1.0});
    pts.push_back({3, 10 * k + 4, -x, 3.0});
  }
  ImportOptions o;
  o.interaction_interval_s = 1.0;
  troupe::crowd::ImportReport rep;
  const Scene s = troupe::crowd::scene_from_tracks(pts, 25, {{1, 2}, {3, 99}}, o, &rep);
  ASSERT_EQ(s.characters.size(), 3u);
  EXPECT_EQ(rep.group_members_missing, 1);  // id 99
  // 7.6 s together: interactions at 0, 1, ... 7 s.
  ASSERT_EQ(s.spatial.size(), 8u);
  ASSERT_EQ(s.temporal.size(), 8u);
  for (const auto& it : s.spatial) {
    const Character &a = s.characters[static_cast<std::size_t>(it.a)],
                    &b = s.characters[static_cast<std::size_t>(it.b)];
    EXPECT_EQ(a.id, 1);
    EXPECT_EQ(b.id, 2);
    const Vec2 pa = a.path[static_cast<std::size_t>(it.i)], pb = b.path[static_cast<std::size_t>(it.j)];
    const Vec2 tb = troupe::crowd::path_tangent(b, it.j), ta = troupe::crowd::path_tangent(a, it.i);
    // eq. 4.1 both ways
    EXPECT_NEAR(pa.x, pb.x + it.cx * tb.x - it.cy * tb.y, 1e-9);
    EXPECT_NEAR(pa.y, pb.y + it.cx * tb.y + it.cy * tb.x, 1e-9);
    EXPECT_NEAR(pb.x, pa.x + it.dx * ta.x - it.dy * ta.y, 1e-9);
    EXPECT_NEAR(pb.y, pa.y + it.dx * ta.y + it.dy * ta.x, 1e-9);
    EXPECT_EQ(a.start_frame + it.i, b.start_frame + it.j);  // simultaneous
  }
  EXPECT_EQ(rep.apart, 0);
  EXPECT_EQ(rep.standing, 0);
  for (const auto& it : s.temporal) {
    const double ta = s.characters[static_cast<std::size_t>(it.a)].time[static_cast<std::size_t>(it.i)];
    const double tb = s.characters[static_cast<std::size_t>(it.b)].time[static_cast<std::size_t>(it.j)];
    EXPECT_NEAR(ta, tb + it.g, 1e-12);  // eq. 4.2
  }
}

TEST(CrowdImport, GroupMembersApartOrStandingGetNoInteraction) {
  // A pair of a group over 12 s (observations every 0.4 s at 25 fps):
  // 0–4 s side by side walking 1 m/s, 4–8 s standing together, 8–12 s
  // the second walks away to 8 m ahead while the first keeps walking.
  std::vector<TrackPoint> pts;
  for (int k = 0; k <= 30; ++k) {
    const double t = 0.4 * k;
    const double x1 = t < 4 ? t : t < 8 ? 4 : 4 + (t - 8);
    const double x2 = t < 8 ? x1 : 4 + 3 * (t - 8);
    pts.push_back({1, 10 * k, x1, 0});
    pts.push_back({2, 10 * k, x2, 1});
  }
  ImportOptions o;
  troupe::crowd::ImportReport rep;
  const Scene s = troupe::crowd::scene_from_tracks(pts, 25, {{1, 2}}, o, &rep);
  // Interactions every 1 s at 0…12 s: walking together at 0–3 s (4), at
  // 8–9 s (1 and 2 m apart); standing at 5–7 s, plus 4 s where they stop;
  // 10–12 s over 3 m apart.
  EXPECT_EQ(rep.apart, 3);
  EXPECT_GE(rep.standing, 3);
  EXPECT_EQ(static_cast<long>(s.spatial.size()) + rep.apart + rep.standing, 13);
  EXPECT_EQ(s.spatial.size(), s.temporal.size());
  for (const auto& it : s.spatial) {
    const Character &a = s.characters[static_cast<std::size_t>(it.a)],
                    &b = s.characters[static_cast<std::size_t>(it.b)];
    EXPECT_LE(norm(a.path[static_cast<std::size_t>(it.i)] - b.path[static_cast<std::size_t>(it.j)]), 3.0);
    EXPECT_GT(norm(troupe::crowd::path_tangent(a, it.i)), 0.2 / 30);
  }
  // Both thresholds can be opened up.
  o.together_within_m = 100;
  o.min_walking_speed = 0;
  troupe::crowd::ImportReport all;
  const Scene t = troupe::crowd::scene_from_tracks(pts, 25, {{1, 2}}, o, &all);
  EXPECT_EQ(all.apart + all.standing, 0);
  EXPECT_GT(t.spatial.size(), s.spatial.size());
  o.together_within_m = 0;
  EXPECT_NE(error_of([&] {
              troupe::crowd::scene_from_tracks(pts, 25, {{1, 2}}, o);
            }).find("walking-together distance"),
            std::string::npos);
}

}  // namespace
