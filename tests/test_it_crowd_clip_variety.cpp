// Clip variety on the real data: the locomotion library of every walk,
// turn, run and dash in the shared mocap, and the students03 crowd given
// varied clips from it (crowd/clip_variety.h) — distinct clips, neighbours
// on different clips or phases, speeds within the tolerance, determinism —
// and `troupe crowd clips` with styles. The library and the crowd are made
// once for the file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "crowd/clip_variety.h"
#include "crowd/import.h"
#include "crowd/locomotion.h"
#include "crowd/scene_json.h"
#include "test_support.h"

using namespace troupe;
using troupe::test::parse_json;
using troupe::test::run_troupe;

namespace {

std::string q(const std::string& s) { return "'" + s + "'"; }

std::string students03() { return troupe::test::data_dir() + "/crowd/ucy/students03/obsmat.txt"; }

struct Shared {
  crowd::LocomotionLibrary library;
  crowd::Scene bare;    // students03 as imported, no clips
  crowd::Scene varied;  // with the default choice
  crowd::ClipChoiceReport report;
};

const Shared& shared() {
  static const std::unique_ptr<Shared> s = [] {
    auto x = std::make_unique<Shared>();
    x->library = crowd::load_locomotion_library(troupe::test::data_dir());
    crowd::ImportOptions io;
    io.groups_path = troupe::test::data_dir() + "/crowd/ucy/students03/groups.txt";
    x->bare = crowd::import_trajectories(students03(), io);
    x->varied = x->bare;
    x->report = crowd::choose_clips(x->varied, x->library);
    return x;
  }();
  return *s;
}

double phase_distance(double a, double b, double loop) {
  double d = std::fmod(std::fabs(a - b), loop);
  return std::min(d, loop - d);
}

}  // namespace

TEST(LocomotionLibraryOnMocap, EveryWalkTurnRunAndDashOfEveryStyleThatLoops) {
  TROUPE_REQUIRE_DATA();
  const crowd::LocomotionLibrary& lib = shared().library;
  std::map<std::string, int> per_content;
  for (const auto& c : lib.clips) ++per_content[c.content];
  std::cout << "[ library ] " << lib.clips.size() << " clips, " << lib.skipped.size() << " skipped, "
            << lib.styles().size() << " styles, loaded in " << lib.load_seconds << " s;";
  for (const auto& [content, n] : per_content) std::cout << " " << content << " " << n;
  std::cout << "\n";
  EXPECT_GE(lib.clips.size(), 300u);
  EXPECT_EQ(lib.clips.size() + lib.skipped.size(), 423u);  // every walk*, run* and dash* file of the shared data
  EXPECT_EQ(lib.styles().size(), 15u);
  for (const char* content : {"walk", "walk-turn-left", "walk-turn-right", "run", "dash"})
    EXPECT_GT(per_content[content], 0) << content;
  EXPECT_EQ(per_content.count("walk-back"), 0u);  // backwards: skipped, with the reason
  int backwards = 0;
  for (const auto& s : lib.skipped)
    backwards += s.find("walk-back") != std::string::npos && s.find("off its direction of travel") != std::string::npos;
  EXPECT_EQ(backwards, 15);
  for (std::size_t i = 0; i < lib.clips.size(); ++i) {
    const auto& c = lib.clips[i];
    EXPECT_LE(c.loop_error_cm, 20.0) << c.path;
    EXPECT_LE(std::fabs(c.facing_offset_deg), 15.0) << c.path;
    EXPECT_GE(c.loop_seconds(), 0.5) << c.path;
    EXPECT_FALSE(c.style.empty()) << c.path;
    if (i > 0) {
      EXPECT_LE(lib.clips[i - 1].speed, c.speed);
    }
    if (!crowd::content_turns(c.content)) {
      EXPECT_EQ(c.turn_deg, 0.0) << c.path;
    }
  }
  // The turns turn, most by tens of degrees a second. A turn to the body's left is clockwise in the
  // scene's convention (BVH (X, Z) is the scene's (x, y), a mirror).
  int left = 0, left_cw = 0, right = 0, right_ccw = 0;
  for (const auto& c : lib.clips) {
    if (c.content == "walk-turn-left") ++left, left_cw += c.turn_rate_deg_s() < -5;
    if (c.content == "walk-turn-right") ++right, right_ccw += c.turn_rate_deg_s() > 5;
  }
  EXPECT_GE(left_cw, 0.9 * left);
  EXPECT_GE(right_ccw, 0.9 * right);
  EXPECT_LT(lib.load_seconds, 30.0);
}

TEST(ClipVarietyOnStudents03, AtLeastTwentyDistinctClipsOfManyStyles) {
  TROUPE_REQUIRE_DATA();
  const Shared& s = shared();
  const crowd::ClipSummary sum = crowd::summarize_clips(s.varied, &s.library);
  std::cout << "[ students03 ] " << sum.with_clip << " characters, " << sum.distinct() << " distinct clips, "
            << sum.per_style.size() << " styles; " << s.report.neighbour_pairs << " neighbour pairs, "
            << s.report.same_clip_pairs << " with the same clip, " << s.report.same_phase_pairs
            << " at the same phase; speed off " << s.report.mean_speed_off << " on average\n";
  EXPECT_EQ(s.report.assigned, 428);
  EXPECT_EQ(sum.with_clip, 428);
  EXPECT_GE(sum.distinct(), 20);
  EXPECT_GE(sum.per_style.size(), 8u);
  std::string most;
  for (const auto& [clip, n] : sum.per_clip)
    if (most.empty() || n > sum.per_clip.at(most)) most = clip;
  std::cout << "[ students03 ] the most used clip: " << most << " x" << sum.per_clip.at(most) << "\n";
  EXPECT_LE(sum.per_clip.at(most), 428 / 6);  // the nearest-speed choice: one clip for 339 of them

  // Before: the four-gait library and the nearest speed gave students03 three clips.
  crowd::LocomotionOptions classic;
  classic.library = crowd::LocomotionLibraryKind::classic;
  crowd::Scene old = s.bare;
  crowd::ClipChoiceOptions nearest;
  nearest.vary = false;
  crowd::choose_clips(old, crowd::load_locomotion_library(troupe::test::data_dir(), classic), nearest);
  EXPECT_LE(crowd::summarize_clips(old).distinct(), 4);
}

TEST(ClipVarietyOnStudents03, NeighboursAndGroupMembersPlayDifferentClipsOrPhases) {
  TROUPE_REQUIRE_DATA();
  const Shared& s = shared();
  const auto pairs = crowd::neighbour_pairs(s.varied, crowd::ClipChoiceOptions{}.neighbour_distance_m);
  ASSERT_GT(pairs.size(), 1000u);  // a dense crowd
  int same = 0, groups = 0, group_same = 0, walking_groups = 0, walking_group_same = 0;
  double closest = 1e9;
  std::set<std::pair<int, int>> tied;
  for (const auto& it : s.varied.spatial) tied.insert({std::min(it.a, it.b), std::max(it.a, it.b)});
  for (const auto& p : pairs) {
    const auto &ca = s.varied.characters[p.a], &cb = s.varied.characters[p.b];
    const bool group = tied.count({p.a, p.b}) > 0;
    EXPECT_EQ(group, p.tied);
    groups += group;
    // Members that both walk, at least 0.4 m/s: several clips fit them (a standing one only the slowest few).
    const bool walking =
        group && std::min(crowd::character_speed(ca, s.varied.fps), crowd::character_speed(cb, s.varied.fps)) >= 0.4;
    walking_groups += walking;
    if (ca.clip != cb.clip) continue;
    ++same;
    group_same += group;
    walking_group_same += walking;
    const crowd::LocomotionClip* l = s.library.find(ca.clip);
    ASSERT_NE(l, nullptr);
    closest = std::min(closest, phase_distance(ca.clip_phase_s, cb.clip_phase_s, l->loop_seconds()));
  }
  std::cout << "[ students03 ] neighbour pairs " << pairs.size() << ", " << same << " on the same clip (closest "
            << closest << " s apart in phase); group pairs " << groups << ", " << group_same
            << " on the same clip; walking group pairs " << walking_groups << ", " << walking_group_same
            << " on the same clip\n";
  EXPECT_EQ(same, s.report.same_clip_pairs);
  EXPECT_EQ(group_same, s.report.tied_same_clip_pairs);
  EXPECT_LT(same, 0.1 * static_cast<double>(pairs.size()));  // the nearest-speed choice: 76 % of them
  EXPECT_GE(closest, 1 / s.varied.fps);                      // sharing a clip: at least a frame apart
  EXPECT_GT(walking_groups, 50);
  EXPECT_LE(walking_group_same, 0.02 * walking_groups);
}

TEST(ClipVarietyOnStudents03, SpeedAndTurnWithinTheToleranceWhereTheLibraryHasAClip) {
  TROUPE_REQUIRE_DATA();
  const Shared& s = shared();
  const crowd::ClipChoiceOptions o;
  int checked = 0, without = 0;
  for (const auto& c : s.varied.characters) {
    const double v = std::max(crowd::character_speed(c, s.varied.fps), 0.1);
    const double w = crowd::character_turn_rate(c, s.varied.fps);
    const auto fits = [&](const crowd::LocomotionClip& l) {
      return std::fabs(std::log(l.speed / v)) <= std::log(1 + o.speed_tolerance) + 1e-12 &&
             std::fabs(l.turn_rate_deg_s() * v / l.speed - w) <= o.turn_tolerance_deg_s + 1e-12;
    };
    bool any = false;
    for (const auto& l : s.library.clips) any = any || fits(l);
    if (!any) {
      ++without;
      continue;
    }
    const crowd::LocomotionClip* l = s.library.find(c.clip);
    ASSERT_NE(l, nullptr);
    EXPECT_TRUE(fits(*l)) << "id " << c.id << " at " << v << " m/s, " << w << " deg/s got " << l->path << " at "
                          << l->speed << " m/s, " << l->turn_rate_deg_s() << " deg/s";
    ++checked;
  }
  std::cout << "[ students03 ] " << checked << " within the tolerance, " << without
            << " with no clip within it (nearly standing or turning hard)\n";
  EXPECT_EQ(without, s.report.outside_tolerance);
  EXPECT_GT(checked, 350);
}

TEST(ClipVarietyOnStudents03, TheSameSeedGivesTheSameClipsAnotherSeedOthers) {
  TROUPE_REQUIRE_DATA();
  const Shared& s = shared();
  crowd::Scene again = s.bare, other = s.bare;
  crowd::choose_clips(again, s.library);
  crowd::ClipChoiceOptions o;
  o.seed = 2;
  crowd::choose_clips(other, s.library, o);
  EXPECT_TRUE(again == s.varied);
  int differ = 0;
  for (std::size_t i = 0; i < other.characters.size(); ++i)
    differ += other.characters[i].clip != s.varied.characters[i].clip;
  EXPECT_GT(differ, 100);
}

TEST(CrowdClipsCli, StylesFilterTheClipsAndAnUnknownStyleIsRefusedListingTheStyles) {
  TROUPE_REQUIRE_DATA();
  troupe::test::ScratchDir dir("crowd-clips");
  const std::string bare = dir.file("zara01.json");
  auto r = run_troupe("crowd import --no-clips " + q(troupe::test::data_dir() + "/crowd/ucy/zara01/obsmat.txt") +
                      " --out " + q(bare));
  ASSERT_EQ(r.exit_code, 0) << r.output;

  r = run_troupe("crowd clips " + q(bare) + " --style tired,happy --json --out " + q(dir.file("styled.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto j = parse_json(r.output);
  std::set<std::string> styles;
  for (const auto& [style, n] : j.at("clips").at("per_style").items()) styles.insert(style);
  EXPECT_EQ(styles, (std::set<std::string>{"happy", "tired"}));
  EXPECT_EQ(j.at("clips").at("assigned").get<int>(), 148);
  EXPECT_GE(j.at("clips").at("distinct").get<int>(), 5);
  for (const auto& c : crowd::load_scene(dir.file("styled.json")).characters) {
    const std::string name = std::filesystem::path(c.clip).filename().string();
    EXPECT_TRUE(name.find("_tired_") != std::string::npos || name.find("_happy_") != std::string::npos) << name;
  }

  r = run_troupe("crowd clips " + q(bare) + " --style tired,cheerful --out " + q(dir.file("no.json")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no clip of the locomotion library has the style \"cheerful\" (its styles: active, angry, "
                          "childish, chimpira, feminine, giant, happy, masculinity, musical, normal, not-confident, "
                          "old, proud, sad, tired)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("no.json")));
  r = run_troupe("crowd import --style cheerful " + q(troupe::test::data_dir() + "/crowd/ucy/zara01/obsmat.txt") +
                 " --out " + q(dir.file("no.json")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("\"cheerful\""), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("no.json")));

  // Per region and per character: the characters mostly in the left half old, two ids childish.
  const crowd::Scene scene = crowd::load_scene(bare);
  const long a = scene.characters[0].id, b = scene.characters[1].id;
  r = run_troupe("crowd clips " + q(bare) + " --style-region=-100,-100,0,100:old --style-ids " + std::to_string(a) +
                 "," + std::to_string(b) + ":childish --out " + q(dir.file("rules.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const crowd::Scene ruled = crowd::load_scene(dir.file("rules.json"));
  int old = 0;
  for (std::size_t i = 0; i < ruled.characters.size(); ++i) {
    const auto& c = ruled.characters[i];
    const std::string name = std::filesystem::path(c.clip).filename().string();
    if (c.id == a || c.id == b) {
      EXPECT_NE(name.find("_childish_"), std::string::npos) << name;
      continue;
    }
    int left = 0;
    for (const auto& p : c.path) left += p.x <= 0;
    if (2 * left > static_cast<int>(c.path.size())) {
      EXPECT_NE(name.find("_old_"), std::string::npos) << "id " << c.id << ": " << name;
      ++old;
    }
  }
  EXPECT_GT(old, 10);
  r = run_troupe("crowd clips " + q(bare) + " --style-region 1,2,3:old");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--style-region: expected two corners (4 numbers) or a polygon of at least 3 points, got 3"),
            std::string::npos)
      << r.output;

  // The library listed.
  r = run_troupe("crowd clips --list --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = parse_json(r.output);
  EXPECT_EQ(j.at("library").size(), shared().library.clips.size());
  EXPECT_EQ(j.at("skipped").size(), shared().library.skipped.size());
}
