// The crowd's glTF export checked by the Khronos glTF Validator (npm
// gltf-validator, run under Node by tools/gltf-validate/validate.mjs): the
// exports of a real scene, zara01 imported from the shared data, as .glb
// and .gltf (a few characters, one per clip the import gave, so several
// skeletons and meshes) and the whole scene as .glb, must have no error
// and no warning. The validator's messages are printed when they do.
//
// scripts/test.sh installs Node.js and the validator
// (scripts/install-test-tools.sh) and sets TROUPE_REQUIRE_GLTF_VALIDATOR=1,
// so in CI a missing validator fails the test; run elsewhere without them
// the test is skipped with a message saying how to install them.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "base/file_io.h"
#include "test_support.h"

using troupe::test::run_command;
using troupe::test::run_troupe;

namespace {

std::string q(const std::string& s) { return "'" + s + "'"; }

std::filesystem::path validator_dir() {
  return std::filesystem::path(troupe::test::corpus_dir()).parent_path().parent_path() / "tools" / "gltf-validate";
}

// "" when node and the validator are there, else what is missing.
std::string missing_validator() {
  if (run_command("node --version").exit_code != 0) return "Node.js (node) is not installed";
  if (!std::filesystem::is_regular_file(validator_dir() / "node_modules" / "gltf-validator" / "package.json"))
    return "the npm package gltf-validator is not installed in " + validator_dir().string();
  return "";
}

#define REQUIRE_VALIDATOR()                                                                                     \
  do {                                                                                                          \
    const std::string missing = missing_validator();                                                            \
    if (!missing.empty()) {                                                                                     \
      const char* required = std::getenv("TROUPE_REQUIRE_GLTF_VALIDATOR");                                      \
      if (required != nullptr && std::string(required) == "1") GTEST_FAIL() << missing;                         \
      GTEST_SKIP() << missing << ": run scripts/install-test-tools.sh (scripts/test.sh does) to run this test"; \
    }                                                                                                           \
  } while (0)

// Validates the files; expects no error and no warning in each, printing the
// validator's messages otherwise.
void expect_valid(const std::vector<std::string>& files) {
  std::string args;
  for (const auto& f : files) args += " " + q(f);
  const auto r = run_command("node " + q((validator_dir() / "validate.mjs").string()) + args);
  std::istringstream lines(r.output);
  std::set<std::string> reported;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] != '{') continue;
    const auto report = nlohmann::json::parse(line);
    const std::string file = report.at("file");
    reported.insert(file);
    std::cout << "[ gltf-validator " << report.value("validator", "") << " ] "
              << std::filesystem::path(file).filename().string() << ": " << report.at("errors") << " errors, "
              << report.at("warnings") << " warnings, " << report.at("infos") << " infos, " << report.at("hints")
              << " hints\n";
    EXPECT_EQ(report.at("errors"), 0) << file << ": " << report.at("messages").dump(1);
    EXPECT_EQ(report.at("warnings"), 0) << file << ": " << report.at("messages").dump(1);
  }
  EXPECT_EQ(reported.size(), files.size()) << r.output;
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace

TEST(CrowdGltfValidator, ZaraExportsHaveNoErrorAndNoWarning) {
  TROUPE_REQUIRE_DATA();
  REQUIRE_VALIDATOR();
  troupe::test::ScratchDir dir("crowd-gltf-validator");
  const std::string scene = dir.file("zara01.json");
  auto r =
      run_troupe("crowd import " + q(troupe::test::data_dir() + "/crowd/ucy/zara01/obsmat.txt") + " --out " + q(scene));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // One character per clip the import chose.
  const auto doc = nlohmann::json::parse(troupe::base::read_file(scene));
  std::map<std::string, long> per_clip;
  for (const auto& c : doc.at("characters")) per_clip.emplace(c.at("clip").get<std::string>(), c.at("id").get<long>());
  ASSERT_GE(per_clip.size(), 2u);
  std::string ids;
  for (const auto& [clip, id] : per_clip) ids += (ids.empty() ? "" : ",") + std::to_string(id);

  const std::string glb = dir.file("few.glb"), gltf = dir.file("few.gltf"), all = dir.file("zara01.glb");
  r = run_troupe("crowd export " + q(scene) + " --characters " + ids + " --gltf " + q(glb));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_troupe("crowd export " + q(scene) + " --characters " + ids + " --gltf " + q(gltf));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_troupe("crowd export " + q(scene) + " --gltf " + q(all));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The files hold what the validator is to see: bodies, skins, the animation.
  const auto few = nlohmann::json::parse(troupe::base::read_file(gltf));
  EXPECT_GE(few.at("meshes").size(), 1u);
  EXPECT_EQ(few.at("skins").size(), per_clip.size());
  EXPECT_GT(few.at("animations").at(0).at("channels").size(), 0u);
  expect_valid({glb, gltf, all});
}

// The validator itself reports what it should: a file with a known defect
// (two accessors of different kinds in one bufferView, as the export wrote
// before it had a bufferView per kind) is not passed.
TEST(CrowdGltfValidator, ReportsABufferViewSharedByTwoKindsOfData) {
  REQUIRE_VALIDATOR();
  troupe::test::ScratchDir dir("crowd-gltf-validator-bad");
  // A skin's inverse bind matrix and an animation's times in one bufferView.
  const nlohmann::json bad = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"name", "root"}}}},
      {"skins", {{{"joints", {0}}, {"inverseBindMatrices", 0}}}},
      {"animations",
       {{{"samplers", {{{"input", 1}, {"output", 2}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}}}}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5126}, {"count", 1}, {"type", "MAT4"}},
        {{"bufferView", 0},
         {"byteOffset", 64},
         {"componentType", 5126},
         {"count", 1},
         {"type", "SCALAR"},
         {"min", {0.0}},
         {"max", {0.0}}},
        {{"bufferView", 0}, {"byteOffset", 68}, {"componentType", 5126}, {"count", 1}, {"type", "VEC3"}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteLength", 80}}}},
      // 16 floats of the identity matrix, a time 0 and a zero translation.
      {"buffers",
       {{{"byteLength", 80},
         {"uri",
          "data:application/octet-stream;base64,AACAPwAAAAAAAAAAAAAAAAAAAAAAAIA/"
          "AAAAAAAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAAAA="}}}}};
  troupe::base::write_file_atomic(dir.file("bad.gltf"), bad.dump());
  const auto r = run_command("node " + q((validator_dir() / "validate.mjs").string()) + " " + q(dir.file("bad.gltf")));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("BUFFER_VIEW_TARGET_OVERRIDE"), std::string::npos) << r.output;
}
