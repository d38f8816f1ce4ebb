// The crowd engine's measurements (crowd/bench.h) as a library: the smallest
// scene of table 4.2 with one repeat gives the thesis's sizes and finite,
// non-negative times, and snapback brings every edge back within 2×; the
// fig. 4.8 crossing is resolved.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "base/error.h"
#include "crowd/bench.h"

using namespace troupe::crowd;

TEST(CrowdBench, SmallestTableSceneHasTheThesisSizesAndFiniteTimes) {
  const CageBenchRow r = bench_cage_editor(GeneratedKind::table_4_2_a, {1, 1});
  EXPECT_EQ(r.characters, 78);
  EXPECT_EQ(r.path_points, 14040);
  EXPECT_EQ(r.cage_vertices, 15);
  for (const double ms : {r.solve_ms, r.multiply_ms, r.multiply_1t_ms, r.snapback_ms, r.laplacian_ms,
                          r.laplacian_setup_ms, r.precompute_ms, r.bind_ms}) {
    EXPECT_TRUE(std::isfinite(ms));
    EXPECT_GE(ms, 0.0);
  }
  EXPECT_GT(r.bind_ms, 0.0);  // 14,040 points' coordinates take time
  EXPECT_DOUBLE_EQ(r.update_ms(), r.solve_ms + r.multiply_ms);
  EXPECT_DOUBLE_EQ(r.laplacian_full_ms(), r.laplacian_setup_ms + r.laplacian_ms);
  EXPECT_DOUBLE_EQ(r.speedup_per_move(), r.laplacian_ms / r.update_ms());
  // A whole drag: each side's setup once, then n moves.
  for (const int n : {1, 10, 100}) {
    EXPECT_DOUBLE_EQ(r.cage_drag_ms(n), r.bind_ms + r.precompute_ms + n * r.update_ms()) << n;
    EXPECT_DOUBLE_EQ(r.laplacian_drag_ms(n), r.laplacian_setup_ms + n * r.laplacian_ms) << n;
  }
  EXPECT_LE(r.snapback_max_ratio, 2.0 + 1e-3);
}

TEST(CrowdBench, TableScenesAreTheFourSizesSmallestFirst) {
  ASSERT_EQ(kTable42Scenes.size(), 4u);
  EXPECT_EQ(kTable42Scenes.front(), GeneratedKind::table_4_2_a);
  EXPECT_EQ(kTable42Scenes.back(), GeneratedKind::table_4_2_d);
}

TEST(CrowdBench, CrossingSceneIsResolved) {
  const CollisionBench b = bench_collisions();
  EXPECT_EQ(b.characters, 100);
  EXPECT_DOUBLE_EQ(b.radius_m, 0.5);
  EXPECT_GT(b.stats.collisions_before, 0);
  EXPECT_EQ(b.stats.collisions_after, 0);
  EXPECT_TRUE(b.stats.converged);
}

TEST(CrowdBench, SnapbackFigureTimesTheChosenAlgorithm) {
  CageBenchOptions o{1, 1};
  o.snapback = SnapbackAlgorithm::sdp;
  const CageBenchRow r = bench_cage_editor(GeneratedKind::table_4_2_a, o);
  EXPECT_GT(r.snapback_ms, 0.0);
  EXPECT_GT(r.snapback_violations, 0);  // the drag left the bounds before the release
  EXPECT_LE(r.snapback_max_ratio, 2.0 * (1 + 1e-5));
  EXPECT_GT(r.snapback_max_ratio, 1.9);
}

TEST(CrowdBench, SnapbackCompareRefusesBadOptionsAndAMissingDataFolder) {
  SnapbackCompareOptions o;
  o.problems = 0;
  EXPECT_THROW(bench_snapback_compare(o), troupe::base::Error);
  o.problems = 1;
  o.repeats = 0;
  EXPECT_THROW(bench_snapback_compare(o), troupe::base::Error);
  o.repeats = 1;
  o.data_dir = "/nonexistent-troupe-data";
  try {
    bench_snapback_compare(o);
    ADD_FAILURE() << "no error";
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("students03/obsmat.txt not found"), std::string::npos) << e.what();
  }
}
