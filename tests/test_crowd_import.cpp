// Scenes from trajectories (crowd/import.h): format detection, the CSV
// reader's errors, resampling through the observations, the
// walking-together interactions holding exactly (eq. 4.1, 4.2), and the
// scenes of the hand-made files of each format in tests/data/trajectories
// (the source rate each gets, pixels through a homography).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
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
  EXPECT_EQ(e, std::string("bad.txt:2: no known trajectory format fits: expected ") +
                   troupe::crowd::kTrajectoryFormatsKnown + ", got '1 2 3' (3 fields)");
  EXPECT_NE(e.find("obsmat (8 numbers"), std::string::npos) << e;
  EXPECT_NE(e.find("frame id x y text (4 numbers"), std::string::npos) << e;
  EXPECT_NE(e.find("CSV (commas: id,frame,x,y, or a header naming the columns)"), std::string::npos) << e;
  EXPECT_EQ(troupe::crowd::detect_trajectory_format("10.0\t1.0\t0.5\t1.0\n", "sgan.txt"), "frame-id-x-y");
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

// ---------------------------------------------------------------- the formats, imported

std::string trajectories(const std::string& name) { return troupe::test::corpus_dir() + "/trajectories/" + name; }

const Character& character(const Scene& s, long id) {
  for (const Character& c : s.characters)
    if (c.id == id) return c;
  ADD_FAILURE() << "no character " << id;
  return s.characters.at(0);
}

// The position of c at scene frame f.
Vec2 at_frame(const Character& c, long f) {
  EXPECT_GE(f, c.start_frame);
  EXPECT_LT(f - c.start_frame, static_cast<long>(c.path.size()));
  return c.path.at(static_cast<std::size_t>(f - c.start_frame));
}

TEST(CrowdImportFormats, SocialGanTextFramesEvery10AreAt25Fps) {
  troupe::crowd::ImportReport rep;
  const Scene s = troupe::crowd::import_trajectories(trajectories("valid_social_gan.txt"), ImportOptions{}, &rep);
  EXPECT_EQ(rep.format, "frame-id-x-y");
  EXPECT_EQ(rep.columns, "");
  EXPECT_FALSE(rep.times_in_seconds);
  EXPECT_DOUBLE_EQ(rep.source_fps, 25.0);  // the most common step, 10 frames, is 0.4 s
  EXPECT_EQ(rep.source_rate, "frame step 10 = 0.4 s");
  EXPECT_EQ(rep.observations, 24);
  EXPECT_EQ(rep.pedestrians, 3);
  EXPECT_EQ(rep.dropped, 0);
  ASSERT_EQ(s.characters.size(), 3u);
  // Pedestrian 1: frames 0..90 → 0..3.6 s → scene frames 0..108, x = 0.5 m per observation.
  const Character& a = character(s, 1);
  EXPECT_EQ(a.start_frame, 0);
  EXPECT_EQ(a.path.size(), 109u);
  for (int k = 0; k < 10; ++k) {
    EXPECT_NEAR(at_frame(a, 12 * k).x, 0.5 * k, 1e-9) << k;
    EXPECT_NEAR(at_frame(a, 12 * k).y, 1.0, 1e-9) << k;
    EXPECT_NEAR(a.time.at(static_cast<std::size_t>(12 * k)), 0.4 * k, 1e-12);
  }
  // Pedestrian 2: frames 30..120 → 1.2..4.8 s → scene frames 36..144.
  const Character& b = character(s, 2);
  EXPECT_EQ(b.start_frame, 36);
  EXPECT_EQ(b.path.size(), 109u);
  EXPECT_NEAR(at_frame(b, 36).x, 8.0, 1e-9);
  EXPECT_NEAR(at_frame(b, 144).x, 4.4, 1e-9);
  EXPECT_NEAR(at_frame(b, 144).y, 2.9, 1e-9);
  // Pedestrian 3: frames 50..80 → 2.0..3.2 s → scene frames 60..96.
  const Character& c = character(s, 3);
  EXPECT_EQ(c.start_frame, 60);
  EXPECT_EQ(c.path.size(), 37u);
  EXPECT_NEAR(at_frame(c, 96).y, -0.85, 1e-9);
}

TEST(CrowdImportFormats, TrajNetTextFramesEvery6AreAt15FpsUnlessSourceFpsSaysOtherwise) {
  troupe::crowd::ImportReport rep;
  const Scene s = troupe::crowd::import_trajectories(trajectories("valid_trajnet.txt"), ImportOptions{}, &rep);
  EXPECT_DOUBLE_EQ(rep.source_fps, 15.0);
  EXPECT_EQ(rep.source_rate, "frame step 6 = 0.4 s");
  EXPECT_EQ(rep.pedestrians, 3);
  EXPECT_EQ(rep.dropped, 1);  // pedestrian 9, seen once
  ASSERT_EQ(s.characters.size(), 2u);
  // Pedestrian 5: frames 780..834 → 52..55.6 s → scene frames 1560..1668.
  const Character& a = character(s, 5);
  EXPECT_EQ(a.start_frame, 1560);
  EXPECT_EQ(a.path.size(), 109u);
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(at_frame(a, 1560 + 12 * k).x, 1.0 + 0.6 * k, 1e-9) << k;
  const Character& b = character(s, 7);
  EXPECT_EQ(b.start_frame, 1584);  // frame 792 of 15 fps: 52.8 s
  EXPECT_NEAR(at_frame(b, 1584 + 12 * 8).y, 4.0, 1e-9);
  // The same file with its frame numbers at 25 fps: 780 → 31.2 s.
  ImportOptions o;
  o.source_fps = 25;
  const Scene t = troupe::crowd::import_trajectories(trajectories("valid_trajnet.txt"), o, &rep);
  EXPECT_DOUBLE_EQ(rep.source_fps, 25.0);
  EXPECT_EQ(rep.source_rate, "--source-fps");
  EXPECT_EQ(character(t, 5).start_frame, 936);
  EXPECT_EQ(character(t, 5).path.size(), 65u);  // to frame 834 = 33.36 s: scene frames 936..1000
}

TEST(CrowdImportFormats, CsvHeaderFramesAreAtTheSceneFpsUnlessSourceFpsIsGiven) {
  troupe::crowd::ImportReport rep;
  const Scene s = troupe::crowd::import_trajectories(trajectories("valid_header_frames.csv"), ImportOptions{}, &rep);
  EXPECT_EQ(rep.format, "csv");
  EXPECT_EQ(rep.columns, "Agent_ID,Frame_ID,pos_x,pos_y");
  EXPECT_DOUBLE_EQ(rep.source_fps, 30.0);
  EXPECT_EQ(rep.source_rate, "--fps");
  ASSERT_EQ(s.characters.size(), 2u);
  const Character& a = character(s, 11);
  EXPECT_EQ(a.start_frame, 0);
  EXPECT_EQ(a.path.size(), 106u);  // frames 0..105
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(at_frame(a, 15 * k).x, 0.75 * k, 1e-9) << k;
  const Character& b = character(s, 12);
  EXPECT_EQ(b.start_frame, 30);
  EXPECT_NEAR(at_frame(b, 135).x, 10 - 1.5 * 7, 1e-9);
  EXPECT_NEAR(at_frame(b, 135).y, 2.0, 1e-9);
  ImportOptions o;
  o.source_fps = 15;  // frame 15 is then 1 s: scene frame 30
  const Scene t = troupe::crowd::import_trajectories(trajectories("valid_header_frames.csv"), o, &rep);
  EXPECT_EQ(rep.source_rate, "--source-fps");
  EXPECT_NEAR(at_frame(character(t, 11), 30).x, 0.75, 1e-9);
  EXPECT_EQ(character(t, 11).path.size(), 211u);
}

TEST(CrowdImportFormats, CsvTimeColumnInSeconds) {
  troupe::crowd::ImportReport rep;
  const Scene s = troupe::crowd::import_trajectories(trajectories("valid_header_seconds.csv"), ImportOptions{}, &rep);
  EXPECT_EQ(rep.columns, "track_id,t,x,y");
  EXPECT_TRUE(rep.times_in_seconds);
  EXPECT_DOUBLE_EQ(rep.source_fps, 0.0);
  EXPECT_EQ(rep.source_rate, "");
  EXPECT_EQ(rep.observations, 12);
  ASSERT_EQ(s.characters.size(), 2u);
  // Track 3: 0..2 s every 0.4 s; the second row at 2.0 s (9.99, 9.99) is a repeat, the first kept.
  const Character& a = character(s, 3);
  EXPECT_EQ(a.start_frame, 0);
  EXPECT_EQ(a.path.size(), 61u);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(at_frame(a, 12 * k).x, 1.0 + 0.5 * k, 1e-9) << k;
    EXPECT_NEAR(at_frame(a, 12 * k).y, -1.0, 1e-9) << k;
  }
  // Track 4: 1..3 s every 0.5 s → scene frames 30..90.
  const Character& b = character(s, 4);
  EXPECT_EQ(b.start_frame, 30);
  EXPECT_EQ(b.path.size(), 61u);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(at_frame(b, 30 + 15 * k).y, 0.6 * k, 1e-9) << k;
  EXPECT_NEAR(b.time.front(), 1.0, 1e-12);
  // A rate for frame numbers makes no sense here: refused, saying why.
  ImportOptions o;
  o.source_fps = 25;
  EXPECT_EQ(error_of([&] { troupe::crowd::import_trajectories(trajectories("valid_header_seconds.csv"), o); }),
            "import: --source-fps does not apply to " + trajectories("valid_header_seconds.csv") +
                ": its header (track_id,t,x,y) has a time column in seconds");
}

TEST(CrowdImportFormats, HeaderlessCsvIsIdFrameXYAtTheSceneFps) {
  troupe::crowd::ImportReport rep;
  const Scene s = troupe::crowd::import_trajectories(trajectories("valid_headerless.csv"), ImportOptions{}, &rep);
  EXPECT_EQ(rep.format, "csv");
  EXPECT_EQ(rep.columns, "");
  EXPECT_EQ(rep.source_rate, "--fps");
  ASSERT_EQ(s.characters.size(), 2u);
  EXPECT_EQ(character(s, 1).start_frame, 0);
  EXPECT_EQ(character(s, 1).path.size(), 51u);
  EXPECT_NEAR(at_frame(character(s, 1), 50).x, 2.0, 1e-9);
  EXPECT_EQ(character(s, 2).start_frame, 5);
  EXPECT_NEAR(at_frame(character(s, 2), 55).y, 3.0, 1e-9);
}

TEST(CrowdImportFormats, PixelsThroughAHomographyBecomeMetres) {
  ImportOptions o;
  o.homography_path = trajectories("valid_pixels_H.txt");
  troupe::crowd::ImportReport rep;
  const Scene s = troupe::crowd::import_trajectories(trajectories("valid_pixels.txt"), o, &rep);
  EXPECT_EQ(rep.homography, o.homography_path);
  EXPECT_DOUBLE_EQ(rep.source_fps, 25.0);
  ASSERT_EQ(s.characters.size(), 2u);
  // H = [[0.01 0 0] [0 0.01 0] [0.001 0 1]]: (u, v) → (0.01 u, 0.01 v) / (1 + 0.001 u).
  const double u[5] = {0, 250, 500, 750, 1000};
  const Character& a = character(s, 21);
  for (int k = 0; k < 5; ++k) {
    const double w = 1 + 0.001 * u[k];
    EXPECT_NEAR(at_frame(a, 12 * k).x, 0.01 * u[k] / w, 1e-12) << k;
    EXPECT_NEAR(at_frame(a, 12 * k).y, 1.0 / w, 1e-12) << k;
  }
  EXPECT_NEAR(at_frame(a, 48).x, 5.0, 1e-12);
  EXPECT_NEAR(at_frame(a, 48).y, 0.5, 1e-12);
  const Character& b = character(s, 22);  // u = 400: W = 1.4, v = 0, 140, 280, 420 → y = 0, 1, 2, 3
  EXPECT_EQ(b.start_frame, 24);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(at_frame(b, 24 + 12 * k).x, 4.0 / 1.4, 1e-12) << k;
    EXPECT_NEAR(at_frame(b, 24 + 12 * k).y, 1.0 * k, 1e-12) << k;
  }
  // A homography applies to every format: the seconds CSV through the identity scaled by 2.
  troupe::test::ScratchDir dir("import-homography");
  std::ofstream(dir.file("H2.txt")) << "2 0 0\n0 2 0\n0 0 1\n";
  o.homography_path = dir.file("H2.txt");
  const Scene t = troupe::crowd::import_trajectories(trajectories("valid_header_seconds.csv"), o);
  EXPECT_NEAR(at_frame(character(t, 3), 60).x, 7.0, 1e-12);
  EXPECT_NEAR(at_frame(character(t, 3), 60).y, -2.0, 1e-12);
}

}  // namespace
