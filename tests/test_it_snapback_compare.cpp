// `troupe crowd bench --snapback-compare` on the shared data: cages of 40
// boundary vertices and interior vertices over students03 and zara01,
// dragged out of the bounds, solved by ADMM and by the SDP relaxation; both
// meet every bound, neither lies below the relaxation's bound, and the
// figures of the JSON agree with each other.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "test_support.h"

TEST(SnapbackCompare, TwoRealCagesBothSolversMeetTheBoundsAboveTheRelaxation) {
  TROUPE_REQUIRE_DATA();
  const auto r = troupe::test::run_troupe("crowd bench --snapback-compare --problems 2 --repeats 1 --json --data " +
                                          troupe::test::data_dir());
  ASSERT_EQ(r.exit_code, 0) << r.output.substr(0, 2000);
  const auto j = troupe::test::parse_json(r.output);
  ASSERT_EQ(j.at("problems"), 2);
  ASSERT_EQ(j.at("rows").size(), 2u);
  const double tol = j.at("tolerance").get<double>();
  EXPECT_EQ(j.at("admm_bounds_met"), 2);
  EXPECT_EQ(j.at("sdp_bounds_met"), 2);
  EXPECT_EQ(j.at("sdp_solved"), 2);
  EXPECT_EQ(j.at("thesis_sdp_matlab_ms").at(0), 176);
  const char* scenes[] = {"students03", "zara01"};
  int k = 0;
  for (const auto& row : j.at("rows")) {
    const std::string at = "row " + std::to_string(k);
    EXPECT_EQ(row.at("scene"), scenes[k++]) << at;
    EXPECT_EQ(row.at("boundary_vertices"), 40) << at;
    EXPECT_GT(row.at("interior_vertices").get<int>(), 0) << at;
    EXPECT_GT(row.at("edges").get<int>(), 3 * 40) << at;
    EXPECT_GT(row.at("enclosed_points").get<int>(), 500) << at;
    EXPECT_GT(row.at("violated_edges").get<int>(), 0) << at;
    EXPECT_TRUE(row.at("min_ratio_before").get<double>() < 0.5 || row.at("max_ratio_before").get<double>() > 2) << at;
    EXPECT_LE(row.at("admm_max_violation").get<double>(), tol) << at;
    EXPECT_LE(row.at("sdp_max_violation").get<double>(), tol) << at;
    EXPECT_EQ(row.at("sdp_status"), 0) << at;
    const double bound = row.at("sdp_lower_bound").get<double>(), admm = row.at("admm_objective").get<double>(),
                 sdp = row.at("sdp_objective").get<double>();
    EXPECT_GE(admm, bound * (1 - 1e-6)) << at;
    EXPECT_GE(sdp, bound * (1 - 1e-6)) << at;
    EXPECT_NEAR(row.at("admm_gap").get<double>(), (admm - bound) / std::abs(bound), 1e-12) << at;
    EXPECT_NEAR(row.at("sdp_gap").get<double>(), (sdp - bound) / std::abs(bound), 1e-12) << at;
    EXPECT_LT(row.at("sdp_gap").get<double>(), 1e-3) << at;  // measured: 1e-6 or less (docs/crowd.md)
    EXPECT_GT(row.at("admm_ms").get<double>(), 0) << at;
    EXPECT_GT(row.at("sdp_ms").get<double>(), row.at("admm_ms").get<double>()) << at;
  }
  EXPECT_LE(j.at("admm_ms").at("min").get<double>(), j.at("admm_ms").at("median").get<double>());
  EXPECT_LE(j.at("sdp_ms").at("median").get<double>(), j.at("sdp_ms").at("max").get<double>());
}
