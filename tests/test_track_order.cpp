// Time-track ordering (crowd/track_order.h): every sort key with its ties
// broken by index, manual moves (drag and drop of a row), the rows that
// time cages then see, and refused input.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "base/error.h"
#include "crowd/cage_binding.h"
#include "crowd/scene.h"
#include "crowd/track_order.h"

namespace troupe::crowd {
namespace {

Character character(long id, std::vector<Vec2> path, double t0) {
  Character c;
  c.id = id;
  c.path = std::move(path);
  for (std::size_t k = 0; k < c.path.size(); ++k) c.time.push_back(t0 + static_cast<double>(k) / 30);
  return c;
}

// Five characters with distinct ids and deliberate ties in x, y and timing.
Scene five() {
  Scene s;
  s.characters.push_back(character(40, {{4, 0}, {6, 0}}, 2.0));               // mean (5, 0),  start 2.0, end 2.033
  s.characters.push_back(character(10, {{1, 3}, {1, 5}}, 1.0));               // mean (1, 4),  start 1.0
  s.characters.push_back(character(30, {{5, -2}, {5, -2.5}, {5, -3}}, 1.0));  // mean (5, −2.5), start 1.0, end 1.067
  s.characters.push_back(character(20, {{-2, 4}, {-2, 4}}, 0.5));             // mean (−2, 4), start 0.5
  s.characters.push_back(character(50, {{0, 1}, {2, 1}}, 3.0));               // mean (1, 1),  start 3.0
  s.characters[1].start_frame = 30;
  s.characters[2].start_frame = 30;
  return s;
}

TEST(TrackOrder, SortsByEveryKeyWithTiesByIndex) {
  const Scene s = five();
  EXPECT_EQ(sorted_track_order(s, TrackSort::index), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(sorted_track_order(s, TrackSort::id), (std::vector<int>{1, 3, 2, 0, 4}));
  // x: −2 (3), 1 (1), 1 (4), 5 (0), 5 (2): ties 1/4 and 0/2 by index.
  EXPECT_EQ(sorted_track_order(s, TrackSort::x), (std::vector<int>{3, 1, 4, 0, 2}));
  // y: −2.5 (2), 0 (0), 1 (4), 4 (1), 4 (3).
  EXPECT_EQ(sorted_track_order(s, TrackSort::y), (std::vector<int>{2, 0, 4, 1, 3}));
  // axis (1, −1) (not unit): x − y = 5, −3, 7.5, −6, 0.
  EXPECT_EQ(sorted_track_order(s, TrackSort::axis, {1, -1}), (std::vector<int>{3, 1, 4, 0, 2}));
  // axis (0, −2): −y → 0, −8, 5, −8, −2: ties 1/3 by index.
  EXPECT_EQ(sorted_track_order(s, TrackSort::axis, {0, -2}), (std::vector<int>{1, 3, 4, 0, 2}));
  // timing: 0.5 (3), 1.0 (1), 1.0 (2) (same start frame: index), 2.0 (0), 3.0 (4).
  EXPECT_EQ(sorted_track_order(s, TrackSort::timing), (std::vector<int>{3, 1, 2, 0, 4}));
  // end: 0.533 (3), 1.033 (1), 1.067 (2), 2.033 (0), 3.033 (4).
  EXPECT_EQ(sorted_track_order(s, TrackSort::end), (std::vector<int>{3, 1, 2, 0, 4}));
}

TEST(TrackOrder, TimingTiesFallBackToStartFrame) {
  Scene s = five();
  s.characters[1].start_frame = 60;  // same start time as 2, later frame
  EXPECT_EQ(sorted_track_order(s, TrackSort::timing), (std::vector<int>{3, 2, 1, 0, 4}));
}

TEST(TrackOrder, SortedOrderIsValidAndDrivesTheRows) {
  Scene s = five();
  sort_tracks(s, TrackSort::id);
  EXPECT_NO_THROW(validate(s));
  EXPECT_EQ(s.track_row(1), 0);
  EXPECT_EQ(s.track_row(4), 4);
  // A time cage around row 0 now holds character 1 (id 10).
  CageShape cage;
  cage.domain = CageDomain::time;
  cage.boundary = {{0, -0.4}, {10, -0.4}, {10, 0.4}, {0, 0.4}};
  const CageBinding b = bind_cage(s, cage, BindOptions{0});
  ASSERT_EQ(b.enclosed(), 2);
  EXPECT_EQ(b.points[0].character, 1);
}

TEST(TrackOrder, MoveTrackShiftsTheRowsBetween) {
  Scene s = five();
  move_track(s, 4, 1);  // from the identity: 0 4 1 2 3
  EXPECT_EQ(s.track_order, (std::vector<int>{0, 4, 1, 2, 3}));
  move_track(s, 0, 4);  // 4 1 2 3 0
  EXPECT_EQ(s.track_order, (std::vector<int>{4, 1, 2, 3, 0}));
  move_track(s, 2, 2);  // already there
  EXPECT_EQ(s.track_order, (std::vector<int>{4, 1, 2, 3, 0}));
  EXPECT_EQ(s.track_row(0), 4);
  EXPECT_NO_THROW(validate(s));
}

TEST(TrackOrder, RefusesBadInputAndLeavesTheSceneUnchanged) {
  Scene s = five();
  s.track_order = {4, 3, 2, 1, 0};
  const Scene before = s;
  const auto message = [&](auto&& f) {
    try {
      f();
    } catch (const troupe::base::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] { move_track(s, 5, 0); }).find("character 5 does not exist"), std::string::npos);
  EXPECT_NE(message([&] { move_track(s, 1, -1); }).find("row -1 is out of range"), std::string::npos);
  EXPECT_NE(message([&] { sorted_track_order(s, TrackSort::axis, {0, 0}); }).find("axis"), std::string::npos);
  EXPECT_EQ(s, before);
  s.track_order = {0, 1, 1, 3, 4};
  EXPECT_NE(message([&] { move_track(s, 0, 2); }).find("listed twice"), std::string::npos);
  EXPECT_EQ(s.track_order, (std::vector<int>{0, 1, 1, 3, 4}));
  s.track_order = {0, 1};
  EXPECT_NE(message([&] { track_order_of(s); }).find("2 tracks for 5 characters"), std::string::npos);
}

}  // namespace
}  // namespace troupe::crowd
