// Cage conversion space ↔ time (crowd/cage_convert.h, thesis fig. 4.2): a
// space cage around two of three characters becomes a time cage enclosing
// exactly those frames, and back; tracks that are not adjacent are made
// adjacent by reordering; bad conversions are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "base/error.h"
#include "crowd/cage.h"
#include "crowd/cage_binding.h"
#include "crowd/cage_convert.h"
#include "crowd/polygon.h"
#include "crowd/scene.h"
#include "crowd/track_order.h"

namespace troupe::crowd {
namespace {

// Three characters walking along x at 1 m/s for 10 s (301 points at 30 fps)
// at y = y0, y1, y2; the second starts 1 s later in reference time.
Scene three(double y0, double y1, double y2) {
  Scene s;
  const double ys[3] = {y0, y1, y2};
  for (int c = 0; c < 3; ++c) {
    Character ch;
    ch.id = c + 1;
    for (int k = 0; k <= 300; ++k) {
      ch.path.push_back({k / 30.0, ys[c]});
      ch.time.push_back(k / 30.0 + (c == 1 ? 1.0 : 0.0));
    }
    s.characters.push_back(ch);
  }
  return s;
}

CageShape space_rect(double x0, double x1, double y0, double y1) {
  CageShape c;
  c.domain = CageDomain::space;
  c.boundary = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return c;
}

std::vector<PointRef> enclosed(const Scene& s, const CageShape& c) { return bind_cage(s, c, BindOptions{0}).points; }

double nearest(const Scene& s, const std::vector<PointRef>& among, PointRef p) {
  double d = 1e300;
  const Vec2 q = s.characters[p.character].path[p.index];
  for (const PointRef& r : among) {
    const Vec2 a = s.characters[r.character].path[r.index];
    d = std::min(d, std::hypot(a.x - q.x, a.y - q.y));
  }
  return d;
}

TEST(CageConvert, SpaceCageToTimeCageEnclosesExactlyTheSelectedFrames) {
  const Scene s = three(0, 1, 10);
  const CageShape space = space_rect(3, 6, -0.5, 1.5);  // characters 0 and 1, x in [3, 6]
  const std::vector<PointRef> selected = enclosed(s, space);
  ASSERT_EQ(selected.size(), 2u * 91);
  HullOptions hull;
  hull.margin = 0.3;
  const CageShape time = convert_cage(s, space, CageDomain::time, hull);
  EXPECT_EQ(time.domain, CageDomain::time);
  EXPECT_GT(signed_area2(time.boundary), 0);
  EXPECT_EQ(enclosed(s, time), selected);
  // The time cage is a cage: it triangulates.
  EXPECT_NO_THROW(triangulate_cage(time.boundary));

  // And back: a space cage around the same frames (plus, at their ends, a
  // few more close to them: the hull reaches about a margin past them).
  const CageShape back = convert_cage(s, time, CageDomain::space, hull);
  EXPECT_EQ(back.domain, CageDomain::space);
  const std::vector<PointRef> again = enclosed(s, back);
  for (const PointRef& p : selected) EXPECT_NE(std::find(again.begin(), again.end(), p), again.end());
  for (const PointRef& p : again) {
    EXPECT_NE(p.character, 2);
    EXPECT_LE(nearest(s, selected, p), 1.5 * hull.margin);
  }
  EXPECT_LE(again.size(), selected.size() + 2 * 2 * 14);  // ≤ 0.45 m = 13.5 frames past each end
}

TEST(CageConvert, TracksThatAreNotAdjacentAreJoinedAfterReordering) {
  Scene s = three(0, 10, 1);  // the selected characters 0 and 2 are rows 0 and 2
  const CageShape space = space_rect(3, 6, -0.5, 1.5);
  const std::vector<PointRef> selected = enclosed(s, space);
  HullOptions hull;
  hull.margin = 0.3;
  // Rows 0 and 2: the hull over the gap also takes row 1's frames there.
  const std::vector<PointRef> hulled = enclosed(s, convert_cage(s, space, CageDomain::time, hull));
  for (const PointRef& p : selected) EXPECT_NE(std::find(hulled.begin(), hulled.end(), p), hulled.end());
  EXPECT_TRUE(std::any_of(hulled.begin(), hulled.end(), [](PointRef p) { return p.character == 1; }));
  // Sorted by y, the two are adjacent and the band is exact.
  sort_tracks(s, TrackSort::y);
  EXPECT_EQ(s.track_order, (std::vector<int>{0, 2, 1}));
  EXPECT_EQ(enclosed(s, convert_cage(s, space, CageDomain::time, hull)), selected);
}

TEST(CageConvert, TimeCageSelectionBecomesASpaceCage) {
  // A time cage over the first two seconds of rows 0 and 1 in a crowd
  // packed 0.2 m apart: the space cage holds those frames and no frame of
  // the third character.
  Scene s = three(0, 0.2, 0.4);
  CageShape time;
  time.domain = CageDomain::time;
  time.boundary = {{-0.5, -0.4}, {2.0, -0.4}, {2.0, 1.4}, {-0.5, 1.4}};
  const std::vector<PointRef> selected = enclosed(s, time);
  ASSERT_EQ(selected.size(), 61u + 31u);  // row 0: 0..2 s; row 1 starts at 1 s
  HullOptions hull;
  hull.margin = 0.05;
  const CageShape space = convert_cage(s, time, CageDomain::space, hull);
  const std::vector<PointRef> got = enclosed(s, space);
  for (const PointRef& p : selected) EXPECT_NE(std::find(got.begin(), got.end(), p), got.end());
  for (const PointRef& p : got) {
    EXPECT_NE(p.character, 2);
    EXPECT_LE(nearest(s, selected, p), 1.5 * hull.margin);
  }
}

TEST(CageConvert, RefusesSameDomainEmptyCagesAndBadMargins) {
  const Scene s = three(0, 1, 10);
  const auto message = [&](const CageShape& c, CageDomain to, double margin) {
    try {
      HullOptions h;
      h.margin = margin;
      convert_cage(s, c, to, h);
    } catch (const troupe::base::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const CageShape space = space_rect(3, 6, -0.5, 1.5);
  EXPECT_NE(message(space, CageDomain::space, 0.3).find("already a space cage"), std::string::npos);
  EXPECT_NE(message(space_rect(50, 60, 50, 60), CageDomain::time, 0.3).find("encloses no path point"),
            std::string::npos);
  EXPECT_NE(message(space, CageDomain::time, std::nan("")).find("margin"), std::string::npos);
  EXPECT_NE(message(space, CageDomain::time, -1).find("margin"), std::string::npos);
}

}  // namespace
}  // namespace troupe::crowd
