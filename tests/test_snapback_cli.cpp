// --snapback admm|sdp on the commands that run edits: `troupe crowd edit`
// runs the chosen solver and its JSON report says which, with the sdp
// relaxation's bound, and the scene it writes has every cage edge within
// [0.5, 2]; an unknown algorithm is refused by every command with one clear
// message; --help explains the two.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "crowd/cage.h"
#include "crowd/edit_ops.h"
#include "crowd/edit_session.h"
#include "crowd/scene_json.h"
#include "test_support.h"

using namespace troupe::crowd;

namespace {

// Two characters walking side by side along +x for 3 s.
Scene two_walkers() {
  Scene s;
  for (int c = 0; c < 2; ++c) {
    Character ch;
    ch.id = 1 + c;
    for (int k = 0; k < 90; ++k) {
      ch.path.push_back({0.1 * k, 1.2 * c});
      ch.time.push_back(k / 30.0);
    }
    s.characters.push_back(ch);
  }
  validate(s);
  return s;
}

// A cage around both, vertex 0 pinned, a point of the second walker dragged
// 10 m: seven edges end outside [0.5, 2] before snapback.
const char* kOps = R"({"format": "troupe-ops", "version": 1, "ops": [
  {"op": "make_cage", "characters": [1, 2], "margin": 0.8},
  {"op": "pin", "cage": 0, "vertex": 0},
  {"op": "drag", "cage": 0, "handles": [{"point": [2, 60], "by": [8, 6]}], "steps": 5}
]})";

}  // namespace

TEST(SnapbackCli, CrowdEditRunsTheSdpSolverAndReportsIt) {
  troupe::test::ScratchDir dir("snapback-cli");
  save_scene(two_walkers(), dir.file("scene.json"));
  std::ofstream(dir.file("ops.json")) << kOps;
  // The cage at rest: the same make_cage in this process.
  EditSession rest(two_walkers());
  rest.apply(parse_ops(kOps, "ops.json")[0].op);
  const CageMesh mesh = triangulate_cage(rest.scene().cages.at(0).boundary);

  double objective[2] = {0, 0};
  for (const std::string algorithm : {"admm", "sdp"}) {
    const auto r =
        troupe::test::run_troupe("crowd edit " + dir.file("scene.json") + " --ops " + dir.file("ops.json") + " --out " +
                                 dir.file(algorithm + ".json") + " --snapback " + algorithm + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto j = troupe::test::parse_json(r.output);
    const auto& drag = j.at("ops").at(2);
    ASSERT_EQ(drag.at("op"), "drag");
    ASSERT_TRUE(drag.at("snapback").get<bool>()) << algorithm;
    EXPECT_EQ(drag.at("snapback_algorithm"), algorithm);
    EXPECT_TRUE(j.at("ops").at(0).at("snapback_algorithm").is_null()) << "make_cage runs no snapback";
    objective[algorithm == "sdp"] = drag.at("snapback_objective").get<double>();
    if (algorithm == "sdp") {
      ASSERT_TRUE(drag.at("snapback_lower_bound").is_number()) << r.output;
      const double bound = drag.at("snapback_lower_bound").get<double>();
      EXPECT_GT(bound, 0);
      EXPECT_GE(objective[1], bound * (1 - 1e-6));
    } else {
      EXPECT_TRUE(drag.at("snapback_lower_bound").is_null()) << "ADMM gives no bound";
    }
    // The scene written: every edge of the cage within [0.5, 2] of its rest length.
    const Scene out = load_scene(dir.file(algorithm + ".json"));
    const std::vector<double> ratios = edge_ratios(mesh, out.cages.at(0).boundary);
    for (double q : ratios) {
      EXPECT_GE(q, 0.5 * (1 - 1e-5)) << algorithm;
      EXPECT_LE(q, 2.0 * (1 + 1e-5)) << algorithm;
    }
    EXPECT_GT(*std::max_element(ratios.begin(), ratios.end()), 1.9) << algorithm;
  }
  EXPECT_LE(objective[1], objective[0] * (1 + 1e-5)) << "the relaxation is tight here: sdp gives the optimum";

  // The text report names the algorithm too.
  const auto text = troupe::test::run_troupe("crowd edit " + dir.file("scene.json") + " --ops " + dir.file("ops.json") +
                                             " --out " + dir.file("t.json") + " --snapback sdp");
  ASSERT_EQ(text.exit_code, 0) << text.output;
  EXPECT_NE(text.output.find("snapback (sdp): "), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("relaxation bound "), std::string::npos) << text.output;
}

TEST(SnapbackCli, UnknownAlgorithmsAreRefusedByEveryCommand) {
  for (const std::string command : {"crowd edit s.json --ops o.json --out x.json", "edit s.json", "crowd bench"}) {
    const auto r = troupe::test::run_troupe(command + " --snapback foo");
    EXPECT_EQ(r.exit_code, 1) << command << ": " << r.output;
    EXPECT_NE(r.output.find("troupe: error: --snapback: expected admm or sdp, got 'foo'"), std::string::npos)
        << command << ": " << r.output;
  }
  const auto r = troupe::test::run_troupe("crowd bench --snapback-compare --snapback sdp");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--snapback-compare excludes --snapback"), std::string::npos) << r.output;
}

TEST(SnapbackCli, HelpExplainsTheTwoAlgorithms) {
  for (const std::string command : {"crowd edit", "edit", "crowd bench"}) {
    const auto r = troupe::test::run_troupe(command + " --help");
    ASSERT_EQ(r.exit_code, 0) << command;
    EXPECT_NE(r.output.find("--snapback"), std::string::npos) << command;
    EXPECT_NE(r.output.find("admm solves the QCQP directly by ADMM"), std::string::npos) << command << r.output;
    EXPECT_NE(r.output.find("sdp solves the thesis's SDP relaxation with CSDP"), std::string::npos) << command;
  }
}
