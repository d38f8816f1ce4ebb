// Homographies on the real ETH data (../shared/data/crowd/eth): which pixel
// order its H.txt takes, checked against the obstacle map, and pixel
// trajectories imported with `--homography H.txt` giving back the metres of
// obsmat.txt.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "base/file_io.h"
#include "crowd/homography.h"
#include "crowd/obsmat.h"
#include "crowd/scene_json.h"
#include "test_support.h"
#include "test_support_png.h"

using troupe::test::run_troupe;

namespace {

struct Inverse {
  double m[3][3];
};

// H⁻¹ by the adjugate.
Inverse inverse(const double (&h)[3][3]) {
  const double a = h[0][0], b = h[0][1], c = h[0][2], d = h[1][0], e = h[1][1], f = h[1][2], g = h[2][0], k = h[2][1],
               l = h[2][2];
  const double det = a * (e * l - f * k) - b * (d * l - f * g) + c * (d * k - e * g);
  return {{{(e * l - f * k) / det, (c * k - b * l) / det, (b * f - c * e) / det},
           {(f * g - d * l) / det, (a * l - c * g) / det, (c * d - a * f) / det},
           {(d * k - e * g) / det, (b * g - a * k) / det, (a * e - b * d) / det}}};
}

// The image point (first, second) of ground point (x, y): H⁻¹·[x y 1], divided by its W.
void to_image(const Inverse& n, double x, double y, double& first, double& second) {
  const double p = n.m[0][0] * x + n.m[0][1] * y + n.m[0][2], q = n.m[1][0] * x + n.m[1][1] * y + n.m[1][2],
               w = n.m[2][0] * x + n.m[2][1] * y + n.m[2][2];
  first = p / w;
  second = q / w;
}

}  // namespace

// The ETH H.txt maps (row, column) pixels to metres: every seq_eth
// observation mapped back lands inside map.png on a free (black) pixel when
// the first coordinate is read as the row; read as the column, over a
// hundred land on obstacles (white).
TEST(CrowdHomography, EthHTakesRowThenColumn) {
  TROUPE_REQUIRE_DATA();
  const std::string dir = troupe::test::data_dir() + "/crowd/eth/seq_eth";
  const auto H = troupe::crowd::read_homography_file(dir + "/H.txt");
  const auto map = troupe::test::decode(troupe::base::read_file(dir + "/map.png"));
  ASSERT_EQ(map.width, 640);
  ASSERT_EQ(map.height, 480);
  const Inverse n = inverse(H.h);
  int inside_row_first = 0, obstacle_row_first = 0, obstacle_column_first = 0;
  const auto obs = troupe::crowd::read_obsmat_file(dir + "/obsmat.txt");
  for (const auto& o : obs) {
    double a = 0, b = 0;
    to_image(n, o.x, o.y, a, b);
    if (a >= 0 && a < 480 && b >= 0 && b < 640) {
      ++inside_row_first;
      if (map.at(static_cast<int>(b), static_cast<int>(a)).r > 127) ++obstacle_row_first;
    }
    if (b >= 0 && b < 480 && a >= 0 && a < 640 && map.at(static_cast<int>(a), static_cast<int>(b)).r > 127)
      ++obstacle_column_first;
  }
  EXPECT_EQ(inside_row_first, static_cast<int>(obs.size()));
  EXPECT_EQ(obstacle_row_first, 0);
  EXPECT_GT(obstacle_column_first, 100);
}

// seq_eth's observations as (row, column) pixels of its camera, in frame id
// u v text, imported with --homography: the obsmat scene to a micrometre.
TEST(CrowdHomography, EthPixelsThroughItsHGiveTheObsmatScene) {
  TROUPE_REQUIRE_DATA();
  const std::string data = troupe::test::data_dir() + "/crowd/eth/seq_eth";
  const auto H = troupe::crowd::read_homography_file(data + "/H.txt");
  const Inverse n = inverse(H.h);
  troupe::test::ScratchDir dir("crowd-homography");
  {
    std::ofstream px(dir.file("pixels.txt"));
    char line[128];
    for (const auto& o : troupe::crowd::read_obsmat_file(data + "/obsmat.txt")) {
      double a = 0, b = 0;
      to_image(n, o.x, o.y, a, b);
      std::snprintf(line, sizeof line, "%ld %ld %.17g %.17g\n", o.frame, o.id, a, b);
      px << line;
    }
  }
  auto r = run_troupe("crowd import --no-groups --no-clips --json '" + data + "/obsmat.txt' --out '" +
                      dir.file("obsmat.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_troupe("crowd import --no-groups --no-clips --json --homography '" + data + "/H.txt' '" +
                 dir.file("pixels.txt") + "' --out '" + dir.file("pixels.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = troupe::test::parse_json(r.output);
  EXPECT_EQ(j.at("format").get<std::string>(), "frame-id-x-y");
  EXPECT_EQ(j.at("homography").get<std::string>(), data + "/H.txt");
  EXPECT_DOUBLE_EQ(j.at("source_fps").get<double>(), 15.0);
  const auto a = troupe::crowd::load_scene(dir.file("obsmat.json"));
  const auto b = troupe::crowd::load_scene(dir.file("pixels.json"));
  ASSERT_EQ(a.characters.size(), 360u);
  ASSERT_EQ(b.characters.size(), a.characters.size());
  double worst = 0;
  for (std::size_t c = 0; c < a.characters.size(); ++c) {
    const auto &ca = a.characters[c], &cb = b.characters[c];
    ASSERT_EQ(ca.id, cb.id);
    ASSERT_EQ(ca.start_frame, cb.start_frame);
    ASSERT_EQ(ca.path.size(), cb.path.size());
    for (std::size_t i = 0; i < ca.path.size(); ++i)
      worst = std::max({worst, std::abs(ca.path[i].x - cb.path[i].x), std::abs(ca.path[i].y - cb.path[i].y)});
  }
  EXPECT_LT(worst, 1e-6);
}
