// Varied locomotion clips (crowd/clip_variety.h) on hand-built libraries
// and crowds: speed and turn matching within the tolerances, neighbours and
// group members on different clips or phases, styles for the scene, a list
// of characters or a region, determinism for a seed.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "base/error.h"
#include "crowd/clip_variety.h"
#include "crowd/locomotion.h"
#include "test_support_crowd.h"

using namespace troupe;
using crowd::Character;
using crowd::ClipChoiceOptions;
using crowd::LocomotionClip;
using crowd::LocomotionLibrary;
using crowd::Scene;
using crowd::Vec2;

namespace {

constexpr double kFps = 30;

// A library clip with only what the choice reads: speed, style, a loop of
// `loop_s` seconds and its turn over it.
LocomotionClip fake_clip(const std::string& style, double speed, double turn_deg_s = 0, double loop_s = 1.0,
                         const std::string& content = "walk") {
  LocomotionClip c;
  c.gait = crowd::locomotion_gait(content);
  c.content = content;
  c.style = style;
  c.speed = speed;
  c.clip.frame_time = 1 / kFps;
  c.loop_first = 0;
  c.loop_last = static_cast<int>(std::lround(loop_s * kFps));
  c.turn_deg = turn_deg_s * loop_s;
  c.facing_offset_deg = speed;  // to see that the chosen clip's offset was copied
  char name[96];
  std::snprintf(name, sizeof name, "mocap/fake/dataset-1_%s_%s_%03d.bvh", content.c_str(), style.c_str(),
                static_cast<int>(std::lround(speed * 100 + std::fabs(turn_deg_s))));
  c.path = name;
  return c;
}

LocomotionLibrary library_of(std::vector<LocomotionClip> clips) {
  LocomotionLibrary lib;
  lib.clips = std::move(clips);
  return lib;
}

// Walks of three styles at 0.5 … 1.6 m/s (0.1 apart) and a run.
LocomotionLibrary styled_library() {
  std::vector<LocomotionClip> clips;
  const char* styles[] = {"normal", "tired", "happy"};
  for (int s = 0; s < 3; ++s)
    for (int k = 0; k < 12; ++k) clips.push_back(fake_clip(styles[s], 0.5 + 0.1 * k + 0.01 * s));
  clips.push_back(fake_clip("normal", 2.6, 0, 0.8, "run"));
  return library_of(clips);
}

// `n` characters side by side 1 m apart, walking +x at `speed` for 4 s.
Scene side_by_side(int n, double speed) {
  Scene s;
  s.fps = kFps;
  for (int i = 0; i < n; ++i) s.characters.push_back(test::walker(i + 1, {0, 1.0 * i}, {speed / kFps, 0}, 121));
  return s;
}

// A character on a circle turning at `deg_s` (counter-clockwise for > 0) at `speed`.
Character circling(long id, double speed, double deg_s, Vec2 centre) {
  Character c;
  c.id = id;
  const double omega = deg_s * std::numbers::pi / 180, r = speed / std::fabs(omega);
  for (int k = 0; k < 181; ++k) {
    const double a = omega * k / kFps;
    c.path.push_back({centre.x + r * std::sin(std::fabs(a)), centre.y + (omega > 0 ? r : -r) * (1 - std::cos(a))});
    c.time.push_back(k / kFps);
  }
  return c;
}

const LocomotionClip& clip_of(const LocomotionLibrary& lib, const Character& c) {
  const LocomotionClip* l = lib.find(c.clip);
  EXPECT_NE(l, nullptr) << c.clip;
  static const LocomotionClip none;
  return l ? *l : none;
}

ClipChoiceOptions replacing() {
  ClipChoiceOptions o;
  o.replace = true;
  return o;
}

ClipChoiceOptions seeded(std::uint64_t seed) {
  ClipChoiceOptions o;
  o.seed = seed;
  return o;
}

std::string error_of(Scene s, const LocomotionLibrary& lib, const ClipChoiceOptions& o) {
  try {
    crowd::choose_clips(s, lib, o);
  } catch (const base::Error& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(ClipVariety, EveryCharacterGetsAClipWithinTheSpeedTolerance) {
  const LocomotionLibrary lib = styled_library();
  Scene s;
  s.fps = kFps;
  const double speeds[] = {0.55, 0.8, 1.0, 1.2, 1.45, 2.5};
  for (int i = 0; i < 6; ++i) s.characters.push_back(test::walker(i + 1, {0, 10.0 * i}, {speeds[i] / kFps, 0}, 91));
  const crowd::ClipChoiceReport rep = crowd::choose_clips(s, lib);
  EXPECT_EQ(rep.assigned, 6);
  EXPECT_EQ(rep.outside_tolerance, 0);
  for (int i = 0; i < 6; ++i) {
    const LocomotionClip& l = clip_of(lib, s.characters[i]);
    EXPECT_LE(std::fabs(std::log(l.speed / speeds[i])), std::log(1.25) + 1e-12) << speeds[i] << " got " << l.speed;
    EXPECT_EQ(s.characters[i].heading_offset_deg, l.facing_offset_deg);
  }
  EXPECT_EQ(clip_of(lib, s.characters[5]).gait, "run");
  EXPECT_LE(rep.max_speed_off, 0.25 + 1e-12);

  // Tighter: only the nearest few (the clips are 0.1 m/s apart in each style).
  ClipChoiceOptions tight;
  tight.speed_tolerance = 0.02;
  tight.replace = true;
  crowd::choose_clips(s, lib, tight);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(clip_of(lib, s.characters[i]).speed, speeds[i], 0.045) << speeds[i];
}

TEST(ClipVariety, NoClipWithinTheToleranceGivesTheNearestBand) {
  const LocomotionLibrary lib = library_of(
      {fake_clip("normal", 1.0), fake_clip("normal", 1.1), fake_clip("normal", 2.0), fake_clip("normal", 3.0)});
  Scene s = side_by_side(1, 0.05);  // nearly standing: matched as 0.1 m/s
  const crowd::ClipChoiceReport rep = crowd::choose_clips(s, lib);
  EXPECT_EQ(rep.outside_tolerance, 1);
  EXPECT_LE(clip_of(lib, s.characters[0]).speed, 1.1);  // the slowest ones, not a run
}

TEST(ClipVariety, NeighboursGetDifferentClipsWhenThereAreEnough) {
  const LocomotionLibrary lib = styled_library();
  Scene s = side_by_side(6, 1.2);  // 1 m apart: each the neighbour of the next
  const crowd::ClipChoiceReport rep = crowd::choose_clips(s, lib);
  std::set<std::string> clips;
  for (const auto& c : s.characters) clips.insert(c.clip);
  EXPECT_EQ(clips.size(), 6u);
  EXPECT_EQ(rep.same_clip_pairs, 0);
  EXPECT_GE(rep.neighbour_pairs, 5);
  for (const auto& p : crowd::neighbour_pairs(s, 2.0)) {
    EXPECT_EQ(p.b, p.a + 1);  // 1 m apart: the next one only (2 m is not closer than 2 m)
    EXPECT_EQ(p.frames_close, 121);
  }
  for (const auto& c : s.characters) EXPECT_EQ(c.clip_phase_s, 0);  // no neighbour shares its clip

  // The nearest-speed assignment gives them all one clip: what the variety is for.
  Scene nearest = side_by_side(6, 1.2);
  ClipChoiceOptions o;
  o.vary = false;
  const crowd::ClipChoiceReport same = crowd::choose_clips(nearest, lib, o);
  EXPECT_EQ(same.same_clip_pairs, same.neighbour_pairs);
}

TEST(ClipVariety, NeighboursSharingTheOnlyClipGetPhasesApart) {
  const LocomotionLibrary lib = library_of({fake_clip("normal", 1.2, 0, 1.2)});
  Scene s = side_by_side(4, 1.2);
  for (auto& c : s.characters) c.start_frame = 0;
  crowd::choose_clips(s, lib);
  const double loop = 1.2;
  std::vector<double> phases;
  for (const auto& c : s.characters) {
    EXPECT_GE(c.clip_phase_s, 0);
    EXPECT_LT(c.clip_phase_s, loop);
    phases.push_back(c.clip_phase_s);
  }
  // Each neighbour pair (next to each other) at least a quarter of the loop apart.
  for (int i = 0; i + 1 < 4; ++i) {
    double d = std::fmod(std::fabs(phases[i] - phases[i + 1]), loop);
    d = std::min(d, loop - d);
    EXPECT_GE(d, 0.25 * loop - 1e-9) << i << ": " << phases[i] << " and " << phases[i + 1];
  }
  const crowd::ClipChoiceReport rep = crowd::choose_clips(s, lib, replacing());
  EXPECT_EQ(rep.same_clip_pairs, rep.neighbour_pairs);
  EXPECT_EQ(rep.same_phase_pairs, 0);
}

TEST(ClipVariety, GroupMembersFarApartStillDiffer) {
  const LocomotionLibrary lib = styled_library();
  Scene s;
  s.fps = kFps;
  s.characters.push_back(test::walker(1, {0, 0}, {1.2 / kFps, 0}, 61));
  s.characters.push_back(test::walker(2, {0, 50}, {1.2 / kFps, 0}, 61));  // far apart, never neighbours by distance
  EXPECT_TRUE(crowd::neighbour_pairs(s, 2.0).empty());
  s.temporal.push_back({0, 10, 1, 10, 0.0});  // but tied: a group
  const auto pairs = crowd::neighbour_pairs(s, 2.0);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].a, 0);
  EXPECT_EQ(pairs[0].b, 1);
  EXPECT_TRUE(pairs[0].tied);
  EXPECT_EQ(pairs[0].frames_close, 0);
  EXPECT_EQ(pairs[0].weight, 61);  // the frames they are both in the scene
  const crowd::ClipChoiceReport rep = crowd::choose_clips(s, lib);
  EXPECT_EQ(rep.neighbour_pairs, 1);
  EXPECT_EQ(rep.tied_pairs, 1);
  EXPECT_EQ(rep.tied_same_clip_pairs, 0);
  EXPECT_NE(s.characters[0].clip, s.characters[1].clip);
}

TEST(ClipVariety, ATurningPathGetsATurningClipAndAStraightOneNot) {
  std::vector<LocomotionClip> clips;
  for (int k = 0; k < 4; ++k) clips.push_back(fake_clip("normal", 1.0 + 0.02 * k));
  clips.push_back(fake_clip("normal", 1.0, 40, 2.0, "walk-turn-left"));
  clips.push_back(fake_clip("normal", 1.0, -40, 2.0, "walk-turn-right"));
  const LocomotionLibrary lib = library_of(clips);
  Scene s;
  s.fps = kFps;
  s.characters.push_back(circling(1, 1.0, 40, {0, 0}));
  s.characters.push_back(circling(2, 1.0, -40, {30, 0}));
  s.characters.push_back(test::walker(3, {60, 0}, {1.0 / kFps, 0}, 181));
  EXPECT_NEAR(crowd::character_turn_rate(s.characters[0], kFps), 40, 1);
  EXPECT_NEAR(crowd::character_turn_rate(s.characters[1], kFps), -40, 1);
  EXPECT_NEAR(crowd::character_turn_rate(s.characters[2], kFps), 0, 1e-9);
  const crowd::ClipChoiceReport rep = crowd::choose_clips(s, lib);
  EXPECT_EQ(rep.outside_tolerance, 0);
  EXPECT_NEAR(clip_of(lib, s.characters[0]).turn_rate_deg_s(), 40, 1e-9);
  EXPECT_NEAR(clip_of(lib, s.characters[1]).turn_rate_deg_s(), -40, 1e-9);
  EXPECT_EQ(clip_of(lib, s.characters[2]).turn_rate_deg_s(), 0);
  EXPECT_LE(rep.max_turn_off_deg_s, 10);
}

TEST(ClipVariety, StylesRestrictTheChoiceAndAnUnknownStyleIsRefusedWithTheStylesThereAre) {
  const LocomotionLibrary lib = styled_library();
  EXPECT_EQ(lib.styles(), (std::vector<std::string>{"happy", "normal", "tired"}));
  Scene s = side_by_side(8, 1.0);
  ClipChoiceOptions o;
  o.styles = {"tired", "happy"};
  crowd::choose_clips(s, lib, o);
  std::set<std::string> styles;
  for (const auto& c : s.characters) styles.insert(clip_of(lib, c).style);
  EXPECT_EQ(styles, (std::set<std::string>{"happy", "tired"}));

  o.styles = {"tired", "cheerful"};
  EXPECT_EQ(error_of(side_by_side(2, 1.0), lib, o),
            "no clip of the locomotion library has the style \"cheerful\" (its styles: happy, normal, tired)");
  // A style with no clip near the speed: its nearest clips, still of that style.
  ClipChoiceOptions run_tired;
  run_tired.styles = {"tired"};
  Scene runner = side_by_side(1, 2.6);
  const crowd::ClipChoiceReport rep = crowd::choose_clips(runner, lib, run_tired);
  EXPECT_EQ(rep.outside_tolerance, 1);
  EXPECT_EQ(clip_of(lib, runner.characters[0]).style, "tired");
}

TEST(ClipVariety, StyleRulesForCharactersByIdAndByRegion) {
  const LocomotionLibrary lib = styled_library();
  Scene s = side_by_side(6, 1.0);  // y = 0 … 5
  ClipChoiceOptions o;
  o.styles = {"normal"};
  crowd::StyleRule region;
  region.styles = {"happy"};
  region.region = test::box(-1, 2.5, 10, 10);  // characters 4, 5, 6 (y = 3, 4, 5)
  crowd::StyleRule ids;
  ids.styles = {"tired"};
  ids.ids = {2, 5};
  o.rules = {region, ids};  // the later rule wins for id 5
  crowd::choose_clips(s, lib, o);
  const char* want[] = {"normal", "tired", "normal", "happy", "tired", "happy"};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(clip_of(lib, s.characters[i]).style, want[i]) << "id " << i + 1;

  crowd::StyleRule missing;
  missing.styles = {"tired"};
  missing.ids = {99};
  o.rules = {missing};
  EXPECT_EQ(error_of(side_by_side(2, 1.0), lib, o), "style rule 1: the scene has no character with id 99");
  crowd::StyleRule unknown = region;
  unknown.styles = {"grumpy"};
  o.rules = {unknown};
  EXPECT_NE(error_of(side_by_side(2, 1.0), lib, o)
                .find("style rule 1: no clip of the locomotion library has the "
                      "style \"grumpy\""),
            std::string::npos);
  crowd::StyleRule nowhere;
  nowhere.styles = {"tired"};
  o.rules = {nowhere};
  EXPECT_EQ(error_of(side_by_side(2, 1.0), lib, o),
            "style rule 1: names neither characters nor a region of at least 3 points");
}

TEST(ClipVariety, TheSameSeedGivesTheSameClipsAndAnotherSeedOthers) {
  const LocomotionLibrary lib = styled_library();
  Scene a = side_by_side(12, 1.0), b = a, c = a;
  crowd::choose_clips(a, lib, seeded(7));
  crowd::choose_clips(b, lib, seeded(7));
  crowd::choose_clips(c, lib, seeded(8));
  EXPECT_TRUE(a == b);
  int differ = 0;
  for (std::size_t i = 0; i < a.characters.size(); ++i) differ += a.characters[i].clip != c.characters[i].clip;
  EXPECT_GT(differ, 0);
}

TEST(ClipVariety, KeepsTheClipsCharactersHaveUnlessToldToReplaceThem) {
  const LocomotionLibrary lib = styled_library();
  Scene s = side_by_side(3, 1.0);
  s.characters[1].clip = "mocap/mine/dataset-1_walk_proud_001.bvh";
  s.characters[1].clip_phase_s = 0.2;
  const crowd::ClipChoiceReport rep = crowd::choose_clips(s, lib);
  EXPECT_EQ(rep.assigned, 2);
  EXPECT_EQ(s.characters[1].clip, "mocap/mine/dataset-1_walk_proud_001.bvh");
  EXPECT_EQ(s.characters[1].clip_phase_s, 0.2);
  EXPECT_EQ(crowd::choose_clips(s, lib).assigned, 0);
  EXPECT_EQ(crowd::choose_clips(s, lib, replacing()).assigned, 3);
  EXPECT_NE(lib.find(s.characters[1].clip), nullptr);
  EXPECT_THROW(crowd::choose_clips(s, LocomotionLibrary{}, replacing()), base::Error);
}

TEST(ClipVariety, SummaryCountsClipsGaitsAndStyles) {
  const LocomotionLibrary lib = styled_library();
  Scene s = side_by_side(4, 1.0);
  s.characters[0].clip = lib.clips[0].path;                       // a normal walk of the library
  s.characters[1].clip = lib.clips[0].path;                       // the same
  s.characters[2].clip = "mocap/x/dataset-2_run_active_003.bvh";  // not in it: from the name
  const crowd::ClipSummary sum = crowd::summarize_clips(s, &lib);
  EXPECT_EQ(sum.characters, 4);
  EXPECT_EQ(sum.with_clip, 3);
  EXPECT_EQ(sum.distinct(), 2);
  EXPECT_EQ(sum.per_gait, (std::map<std::string, int>{{"run", 1}, {"walk", 2}}));
  EXPECT_EQ(sum.per_style, (std::map<std::string, int>{{"active", 1}, {"normal", 2}}));
  const crowd::ClipSummary two = crowd::summarize_clips(s, &lib, {2, 3});
  EXPECT_EQ(two.characters, 2);
  EXPECT_EQ(two.distinct(), 1);
}
