// The crowd editor's 3D view bodies (gui/crowd_bodies.h) on real data: the
// students03 crowd with its locomotion clips from the shared mocap. Every
// character alive at a time gets a full body whose pelvis stands on its path
// point; an edited character's body follows the edit, the others are kept.
#include <gtest/gtest.h>

#include <cmath>

#include "crowd/import.h"
#include "crowd/locomotion.h"
#include "gui/crowd_bodies.h"
#include "motion/data_folder.h"
#include "test_support.h"

namespace {

using troupe::crowd::Scene;
using troupe::motion::Vec3;

Scene students_with_clips(const std::string& data) {
  troupe::crowd::ImportOptions o;
  o.groups_path = data + "/crowd/ucy/students03/groups.txt";
  Scene s = troupe::crowd::import_trajectories(data + "/crowd/ucy/students03/obsmat.txt", o);
  troupe::crowd::assign_clips(s, troupe::crowd::load_locomotion_library(data));
  return s;
}

// Horizontal distance (cm) between the skeleton's root joint and the path point at `time`.
double root_offset_cm(const Scene& s, int c, double time, const std::vector<Vec3>& joints) {
  const auto& ch = s.characters[static_cast<std::size_t>(c)];
  const auto k = static_cast<std::size_t>(std::lround(time * s.fps - ch.start_frame));
  return std::hypot(joints[0].x - 100 * ch.path[k].x, joints[0].z - 100 * ch.path[k].y);
}

}  // namespace

TEST(CrowdBodies, EveryLivingCharacterStandsOnItsPathAndFollowsEdits) {
  TROUPE_REQUIRE_DATA();
  const std::string data = troupe::test::data_dir();
  Scene s = students_with_clips(data);
  troupe::gui::CrowdBodies bodies(data);
  const double t = 60;  // seconds
  int alive = 0;
  for (const auto& ch : s.characters) {
    const double k = t * s.fps - ch.start_frame;
    alive += k >= 0 && k <= static_cast<double>(ch.path.size()) - 1;
  }
  ASSERT_GT(alive, 10);
  // A few at a time: the first call leaves some to do.
  EXPECT_EQ(bodies.update(s, 1, t, 4), alive - 4);
  EXPECT_EQ(bodies.update(s, 1, t, 1000), 0) << bodies.error();
  EXPECT_EQ(bodies.ready(), alive);
  std::vector<Vec3> joints;
  std::vector<int> parents;
  int checked = 0, edited = -1;
  for (int c = 0; c < static_cast<int>(s.characters.size()); ++c) {
    if (!bodies.joints_at(s, c, t, joints, parents)) continue;
    ASSERT_EQ(joints.size(), parents.size());
    EXPECT_EQ(parents[0], -1);
    EXPECT_LT(root_offset_cm(s, c, t, joints), 1.0) << "character " << c;
    ++checked;
    if (edited < 0) edited = c;
  }
  EXPECT_EQ(checked, alive);
  // Nobody alive at the start of time is drawn then unless alive.
  EXPECT_FALSE(bodies.joints_at(s, edited, -100, joints, parents));

  // Move one character 1 m east: until the update its old body is not
  // shown; after it, the body stands on the moved path.
  std::vector<Vec3> before;
  ASSERT_TRUE(bodies.joints_at(s, edited, t, before, parents));
  for (auto& p : s.characters[static_cast<std::size_t>(edited)].path) p.x += 1.0;
  EXPECT_EQ(bodies.update(s, 2, t, 0), 1);  // one out of date, none made
  EXPECT_FALSE(bodies.joints_at(s, edited, t, joints, parents));
  EXPECT_EQ(bodies.update(s, 2, t, 1000), 0);
  ASSERT_TRUE(bodies.joints_at(s, edited, t, joints, parents));
  EXPECT_NEAR(joints[0].x - before[0].x, 100.0, 1e-6);
  EXPECT_LT(root_offset_cm(s, edited, t, joints), 1.0);
}
