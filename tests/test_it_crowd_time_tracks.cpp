// Time edits reach the output, on a real scene: ten zara01 pedestrians'
// time tracks caged and dragged by +3 s (a time_drag of every cage vertex)
// come out of the CSV and the full-body export exactly 3 s (90 frames)
// later, where they were; the others as they were.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "base/file_io.h"
#include "crowd/edit_session.h"
#include "crowd/export_scene.h"
#include "crowd/import.h"
#include "crowd/time_track.h"
#include "motion/bvh.h"
#include "test_support.h"

using namespace troupe;

TEST(CrowdTimeTracks, ATimeCageMovedByThreeSecondsMovesTheExportByThreeSeconds) {
  TROUPE_REQUIRE_DATA();
  crowd::ImportOptions io;  // no groups: no interaction ties the ten to the others
  const crowd::Scene scene = crowd::import_trajectories(test::data_dir() + "/crowd/ucy/zara01/obsmat.txt", io, nullptr);
  ASSERT_GE(scene.characters.size(), 20u);
  std::vector<long> ten;
  for (std::size_t c = 0; c < 10; ++c) ten.push_back(scene.characters[c].id);

  crowd::EditSession session(scene);
  crowd::MakeCageOp cage;
  cage.domain = crowd::CageDomain::time;
  cage.characters = ten;
  cage.margin = 0.5;
  session.apply(cage);
  const int vertices = static_cast<int>(session.scene().cages.back().boundary.size());
  crowd::TimeDragOp drag;
  drag.cage = static_cast<int>(session.scene().cages.size()) - 1;
  for (int v = 0; v < vertices; ++v) {
    crowd::HandleSpec h;
    h.vertex = v;
    h.relative = true;
    h.value = {3.0, 0};
    drag.handles.push_back(h);
  }
  const crowd::OpReport r = session.apply(drag);
  EXPECT_GT(r.enclosed_points, 100);
  const crowd::Scene& edited = session.scene();
  for (std::size_t c = 0; c < 10; ++c)
    for (std::size_t k = 0; k < edited.characters[c].time.size(); ++k)
      ASSERT_NEAR(edited.characters[c].time[k], scene.characters[c].time[k] + 3.0, 1e-5) << c << " " << k;
  for (std::size_t c = 10; c < scene.characters.size(); ++c)
    ASSERT_EQ(edited.characters[c].time, scene.characters[c].time) << c;

  // The CSV: the ten's rows 90 frames later, the same positions.
  test::ScratchDir dir("crowd-time-tracks");
  crowd::ExportRequest rq;
  rq.csv = dir.file("before.csv");
  rq.bvh_dir = dir.file("before");
  rq.data_dir = test::data_dir();
  rq.characters = {0, 1, 2, 10};
  const crowd::ExportResult a = crowd::export_scene(scene, rq);
  rq.csv = dir.file("after.csv");
  rq.bvh_dir = dir.file("after");
  const crowd::ExportResult b = crowd::export_scene(edited, rq);
  EXPECT_EQ(a.csv_rows, b.csv_rows);
  const auto rows = [](const std::string& path) {
    std::map<std::pair<long, long>, std::pair<double, double>> out;  // (id, frame) → (x, y)
    const std::string text = base::read_file(path);
    for (std::size_t p = text.find('\n') + 1, e; (e = text.find('\n', p)) != std::string::npos; p = e + 1) {
      long id = 0, frame = 0;
      double t = 0, x = 0, y = 0;
      if (std::sscanf(text.substr(p, e - p).c_str(), "%ld,%ld,%lf,%lf,%lf", &id, &frame, &t, &x, &y) == 5)
        out[{id, frame}] = {x, y};
    }
    return out;
  };
  const auto before = rows(dir.file("before.csv")), after = rows(dir.file("after.csv"));
  ASSERT_EQ(before.size(), after.size());
  for (const auto& [key, xy] : before) {
    const bool moved = key.first != scene.characters[10].id;
    const auto it = after.find({key.first, key.second + (moved ? 90 : 0)});
    ASSERT_NE(it, after.end()) << key.first << " frame " << key.second;
    EXPECT_NEAR(it->second.first, xy.first,
                1e-4);  // metres: the edit's float precision of time (1e-5 s) at walking speed
    EXPECT_NEAR(it->second.second, xy.second, 1e-4);
  }
  // The full body: the same motion, from 90 frames later.
  for (std::size_t n = 0; n < 4; ++n) {
    ASSERT_EQ(a.characters[n].id, b.characters[n].id);
    const int shift = n < 3 ? 90 : 0;
    EXPECT_EQ(b.characters[n].report.first_frame, a.characters[n].report.first_frame + shift) << n;
    const std::string name = std::to_string(a.characters[n].id) + ".bvh";
    const motion::Clip ca = motion::read_bvh_file(dir.file("before/" + name));
    const motion::Clip cb = motion::read_bvh_file(dir.file("after/" + name));
    ASSERT_EQ(ca.frame_count(), cb.frame_count());
    for (int f = 0; f < ca.frame_count(); f += 7) {
      EXPECT_NEAR(ca.translation(f, 0).x, cb.translation(f, 0).x, 1e-3) << name << " " << f;  // BVH text, cm
      EXPECT_NEAR(ca.translation(f, 0).z, cb.translation(f, 0).z, 1e-3) << name << " " << f;
    }
  }
}
