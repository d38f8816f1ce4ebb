// The crowd editor's window under Xvfb with Mesa: a scripted
// session on the real students03 crowd — a lasso, a pin, a vertex dragged
// with real mouse events, release with snapback, undo and redo — gives the
// scene that `troupe crowd edit` gives from the session's edit script, and
// a screenshot that shows the crowd and the cage. Autosave survives a
// SIGKILL and is recovered on the next start.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

#include "base/file_io.h"
#include "crowd/edit_ops.h"
#include "crowd/scene_json.h"
#include "test_support.h"
#include "test_support_png.h"

namespace fs = std::filesystem;
using troupe::test::data_dir;
using troupe::test::run_command;
using troupe::test::run_troupe;
using troupe::test::ScratchDir;

namespace {

// Every test here needs a virtual display; CI installs xvfb.
#define TROUPE_REQUIRE_XVFB()                                                                       \
  do {                                                                                              \
    if (run_command("command -v xvfb-run").exit_code != 0)                                          \
      GTEST_FAIL() << "xvfb-run not found: install the Debian packages xvfb xauth libgl1-mesa-dri " \
                      "(scripts/install-deps.sh does)";                                             \
  } while (0)

std::string in_xvfb(const std::string& args) {
  return "xvfb-run -a -s '-screen 0 1280x800x24' " + troupe::test::troupe_binary() + " " + args;
}

// students03 imported once per test into `dir`.
std::string import_students(const ScratchDir& dir) {
  const std::string scene = dir.file("students03.json");
  const auto r =
      run_troupe("crowd import '" + data_dir() + "/crowd/ucy/students03/obsmat.txt' --no-clips --out '" + scene + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return scene;
}

// A lasso around the south-west streams (the demo's region), the select
// tool, a pin on vertex 12 (Shift+click), vertex 0 dragged 24 px left and
// 12 px down in 20 mouse moves, released; undo, redo.
const char* kSession = R"({"format": "troupe-ui-script", "version": 1, "events": [
  {"key": "l"},
  {"drag": [{"world": [-8.5, -8.5]}, {"world": [0.5, -8.5]}, {"world": [0.5, 0.5]}, {"world": [-8.5, 0.5]},
            {"world": [-8.5, -8.4]}], "steps": 4},
  {"key": "s"},
  {"down": {"vertex": [0, 12]}, "mods": ["shift"]},
  {"up": {"vertex": [0, 12]}},
  {"drag": [{"vertex": [0, 0]}, {"vertex": [0, 0], "by": [-24, 12]}], "steps": 20},
  {"frames": 2},
  {"key": "ctrl+z"},
  {"frames": 2},
  {"key": "ctrl+shift+z"},
  {"frames": 2}
]})";

long long moved_points(const troupe::crowd::Scene& a, const troupe::crowd::Scene& b) {
  long long n = 0;
  for (std::size_t c = 0; c < a.characters.size(); ++c)
    for (std::size_t k = 0; k < a.characters[c].path.size(); ++k)
      n += !(a.characters[c].path[k] == b.characters[c].path[k]);
  return n;
}

}  // namespace

TEST(EditGui, ScriptedSessionMatchesTheCommandLineAndTheScreenshotShowsTheCage) {
  TROUPE_REQUIRE_DATA();
  TROUPE_REQUIRE_XVFB();
  ScratchDir dir("edit-gui");
  const std::string scene = import_students(dir);
  const std::string script = dir.file("session.json"), shot = dir.file("edit.png");
  const std::string edited = dir.file("edited.json"), ops = dir.file("ops.json"), replay = dir.file("replay.json");
  troupe::base::write_file_atomic(script, kSession);
  auto r = run_command(in_xvfb("edit '" + scene + "' --script '" + script + "' --screenshot '" + shot + "' --out '" +
                               edited + "' --edit-script '" + ops + "' --autosave 0 --no-recover --bench"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("edit update per mouse move while dragging: 20 moves"), std::string::npos) << r.output;

  // The session as edit ops: the lasso's cage, the pin, the gesture (open,
  // one move per further mouse move, release), undo, redo.
  const auto recorded = troupe::crowd::load_ops(ops);
  std::vector<std::string> names;
  for (const auto& o : recorded) names.push_back(troupe::crowd::op_name(o.op));
  std::vector<std::string> expected{"make_cage", "pin", "drag"};
  for (int k = 0; k < 19; ++k) expected.push_back("move");
  for (const char* n : {"release", "undo", "redo"}) expected.push_back(n);
  EXPECT_EQ(names, expected);

  // The command line applying the same edit gives the same scene, byte for byte.
  r = run_troupe("crowd edit '" + scene + "' --ops '" + ops + "' --out '" + replay + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(troupe::base::read_file(replay), troupe::base::read_file(edited));
  const auto before = troupe::crowd::load_scene(scene), after = troupe::crowd::load_scene(edited);
  ASSERT_EQ(after.cages.size(), 1u);
  EXPECT_GT(moved_points(before, after), 10000);  // the drag moved the caged crowd

  // The screenshot: the whole window, many colours (the paths), and the
  // selected cage's purple outline.
  troupe::test::keep_output(shot, "edit-gui-students03.png");
  const auto img = troupe::test::decode(troupe::base::read_file(shot));
  ASSERT_EQ(img.width, 1280);
  ASSERT_EQ(img.height, 800);
  std::set<std::uint32_t> colours;
  long cage_pixels = 0;
  for (const auto& p : img.px) {
    colours.insert(static_cast<std::uint32_t>(p.r) << 16 | static_cast<std::uint32_t>(p.g) << 8 | p.b);
    cage_pixels += std::abs(p.r - 150) < 25 && std::abs(p.g - 60) < 25 && std::abs(p.b - 200) < 25;
  }
  EXPECT_GT(colours.size(), 200u);
  EXPECT_GT(cage_pixels, 300);
}

TEST(EditGui, AutosaveSurvivesAKillAndIsRecovered) {
  TROUPE_REQUIRE_DATA();
  TROUPE_REQUIRE_XVFB();
  ScratchDir dir("edit-gui-kill");
  const std::string scene = import_students(dir);
  const std::string autosave = dir.file("students03.autosave.json");
  const std::string script = dir.file("lasso.json"), pid_file = dir.file("pid");
  // A lasso, then the editor idles (far longer than the test waits).
  troupe::base::write_file_atomic(script, R"({"format": "troupe-ui-script", "version": 1, "events": [
    {"key": "l"},
    {"drag": [{"world": [-8.5, -8.5]}, {"world": [0.5, -8.5]}, {"world": [0.5, 0.5]}, {"world": [-8.5, 0.5]}], "steps": 3},
    {"frames": 1000000}]})");
  // The editor in the background, its own pid written down.
  const std::string editor =
      troupe::test::troupe_binary() + " edit '" + scene + "' --script '" + script + "' --autosave 1 --no-recover";
  const std::string launch = "xvfb-run -a -s '-screen 0 1280x800x24' sh -c \"" + editor + " & echo \\$! > '" +
                             pid_file + "'; wait\" > '" + dir.file("log") + "' 2>&1 &";
  ASSERT_EQ(std::system(launch.c_str()), 0);
  // Wait for the autosave of the lassoed scene.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(autosave) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_TRUE(fs::exists(autosave)) << "no autosave within 120 s; log:\n" << troupe::base::read_file(dir.file("log"));
  long pid = 0;
  std::ifstream(pid_file) >> pid;
  ASSERT_GT(pid, 0);
  ASSERT_EQ(::kill(static_cast<pid_t>(pid), SIGKILL), 0);
  while (::kill(static_cast<pid_t>(pid), 0) == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto saved = troupe::crowd::load_scene(autosave);  // complete: autosaves are atomic
  ASSERT_EQ(saved.cages.size(), 1u);

  // Restart: --recover loads the autosave; --no-recover the scene as it was.
  const std::string recovered = dir.file("recovered.json"), ignored = dir.file("ignored.json");
  auto r = run_command(in_xvfb("edit '" + scene + "' --recover --frames 1 --autosave 0 --out '" + recovered + "'"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("recovered the autosave"), std::string::npos) << r.output;
  EXPECT_TRUE(troupe::crowd::load_scene(recovered) == saved);
  r = run_command(in_xvfb("edit '" + scene + "' --no-recover --frames 1 --autosave 0 --out '" + ignored + "'"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(troupe::crowd::load_scene(ignored) == troupe::crowd::load_scene(scene));
}

TEST(EditGui, BadScriptsAndScenesAreRefusedWithTheirLine) {
  TROUPE_REQUIRE_XVFB();
  ScratchDir dir("edit-gui-bad");
  const std::string scene = dir.file("tiny.json");
  auto r = run_troupe("crowd generate dense-group --out '" + scene + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string script = dir.file("bad.json");
  troupe::base::write_file_atomic(script,
                                  "{\"format\": \"troupe-ui-script\", \"version\": 1, \"events\": [\n"
                                  "  {\"key\": \"l\"},\n  {\"drag\": [[1, 2]]}\n]}\n");
  r = run_command(in_xvfb("edit '" + scene + "' --script '" + script + "'"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("bad.json:3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at least 2 points"), std::string::npos) << r.output;
  r = run_command(in_xvfb("edit '" + dir.file("missing.json") + "' --frames 1"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("missing.json"), std::string::npos) << r.output;
}
