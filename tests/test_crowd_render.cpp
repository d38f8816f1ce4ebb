// Pictures of scenes (src/crowd_viz/render.h), decoded with cairo and
// checked pixel by pixel on hand-built scenes: paths in their colours,
// obstacles, cages, the before scene, collisions, the time view; the
// contacts behind the collisions (src/crowd/proximity.h) on hand-built cases
// and against brute force; bad input; `troupe crowd render`.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/file_io.h"
#include "crowd/generate.h"
#include "crowd/palette.h"
#include "crowd/proximity.h"
#include "crowd/scene.h"
#include "crowd/scene_json.h"
#include "crowd_viz/render.h"
#include "test_support.h"
#include "test_support_png.h"

namespace crowd = troupe::crowd;
namespace crowd_viz = troupe::crowd_viz;
using crowd::Scene;
using crowd::Vec2;
using troupe::base::Rgb;
using troupe::test::decode;
using troupe::test::Image;

namespace {

// Cairo's and fontconfig's caches, freed after the tests so LeakSanitizer reports only real leaks.
[[maybe_unused]] testing::Environment* const kFreeCairoCaches =
    testing::AddGlobalTestEnvironment(new troupe::test::FreeCairoCaches);

// ---------------------------------------------------------------- decoding

bool near(Rgb a, Rgb b, int tol = 6) {
  return std::abs(a.r - b.r) <= tol && std::abs(a.g - b.g) <= tol && std::abs(a.b - b.b) <= tol;
}

// The pixel of view point (x, y).
Rgb pixel(const Image& img, const crowd_viz::CrowdPicture& pic, double x, double y) {
  return img.at(static_cast<int>(std::floor(pic.pixel_x(x))), static_cast<int>(std::floor(pic.pixel_y(y))));
}

// Whether some pixel within `r` pixels of view point (x, y) is near colour c.
bool colour_near(const Image& img, const crowd_viz::CrowdPicture& pic, double x, double y, Rgb c, int r = 3) {
  const int cx = static_cast<int>(std::floor(pic.pixel_x(x))), cy = static_cast<int>(std::floor(pic.pixel_y(y)));
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int px = cx + dx, py = cy + dy;
      if (px >= 0 && py >= 0 && px < img.width && py < img.height && near(img.at(px, py), c)) return true;
    }
  return false;
}

std::size_t count_near(const Image& img, Rgb c, int tol = 6) {
  std::size_t n = 0;
  for (const Rgb& p : img.px) n += near(p, c, tol) ? 1 : 0;
  return n;
}

Rgb blend_over_white(Rgb c, double alpha) {
  const auto ch = [alpha](int v) { return static_cast<unsigned char>(std::lround(255 + alpha * (v - 255))); };
  return {ch(c.r), ch(c.g), ch(c.b)};
}

// ---------------------------------------------------------------- scenes

crowd::Character walker(long id, Vec2 from, Vec2 to, int points, int start_frame = 0, double fps = 30) {
  crowd::Character c;
  c.id = id;
  c.start_frame = start_frame;
  for (int i = 0; i < points; ++i) {
    const double s = static_cast<double>(i) / (points - 1);
    c.path.push_back({from.x + s * (to.x - from.x), from.y + s * (to.y - from.y)});
    c.time.push_back((start_frame + i) / fps);
  }
  return c;
}

// Two walkers along y = 0 and y = 5 (x 0..10), an obstacle [4, 6] × [1.5, 3.5], a space cage
// [1, 3] × [1, 4] and a time cage.
Scene small_scene() {
  Scene s;
  s.source = "hand-made";
  s.characters.push_back(walker(1, {0, 0}, {10, 0}, 31));
  s.characters.push_back(walker(2, {0, 5}, {10, 5}, 31));
  s.obstacles.push_back({{{4, 1.5}, {6, 1.5}, {6, 3.5}, {4, 3.5}}});
  s.cages.push_back({crowd::CageDomain::space, {{1, 1}, {3, 1}, {3, 4}, {1, 4}}});
  s.cages.push_back({crowd::CageDomain::time, {{0.2, -0.4}, {0.6, -0.4}, {0.6, 1.4}, {0.2, 1.4}}});
  return s;
}

crowd_viz::CrowdRenderOptions thick() {
  crowd_viz::CrowdRenderOptions o;
  o.path_width_px = 6;
  return o;
}

}  // namespace

// ---------------------------------------------------------------- the top view

TEST(CrowdRender, PathsObstaclesAndFrame) {
  const Scene s = small_scene();
  crowd_viz::CrowdPicture pic;
  const std::string png = crowd_viz::render_crowd_png(s, nullptr, thick(), &pic);
  ASSERT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const Image img = decode(png);
  ASSERT_EQ(img.width, 1200);
  ASSERT_EQ(img.height, 900);
  EXPECT_EQ(pic.characters, 2u);
  EXPECT_EQ(pic.path_points, 62u);
  EXPECT_EQ(pic.obstacles, 1u);
  EXPECT_EQ(pic.cages, 0u);  // not asked for
  // Equal aspect: a metre is as many pixels across as up (y grows upwards).
  EXPECT_GT(pic.bx, 0);
  EXPECT_DOUBLE_EQ(pic.by, -pic.bx);
  // Each path in its own colour where it is; the two colours differ.
  EXPECT_FALSE(near(crowd::character_rgb(0), crowd::character_rgb(1), 40));
  for (double x : {2.0, 5.0, 8.0}) {
    EXPECT_TRUE(near(pixel(img, pic, x, 0), crowd::character_rgb(0))) << x;
    EXPECT_TRUE(near(pixel(img, pic, x, 5), crowd::character_rgb(1))) << x;
  }
  // The obstacle filled grey; open ground white.
  EXPECT_TRUE(near(pixel(img, pic, 5.0, 2.5), crowd_viz::kCrowdObstacleFill, 3));
  EXPECT_TRUE(near(pixel(img, pic, 8.3, 2.7), crowd_viz::kCrowdBackground, 3));
  // Everything fits inside the picture with a margin.
  for (double x : {0.0, 10.0})
    for (double y : {0.0, 5.0}) {
      EXPECT_GT(pic.pixel_x(x), 40);
      EXPECT_LT(pic.pixel_x(x), 1200 - 10);
      EXPECT_GT(pic.pixel_y(y), 60);
      EXPECT_LT(pic.pixel_y(y), 900 - 40);
    }
  // The title and the counts are dark text in the band above the plot.
  std::size_t dark = 0;
  for (int y = 0; y < 50; ++y)
    for (int x = 0; x < 400; ++x) dark += near(img.at(x, y), {0x22, 0x22, 0x22}, 40) ? 1 : 0;
  EXPECT_GT(dark, 100u);
}

TEST(CrowdRender, CagesOnlyWhenAsked) {
  const Scene s = small_scene();
  crowd_viz::CrowdRenderOptions o = thick();
  crowd_viz::CrowdPicture without, with;
  const Image a = decode(crowd_viz::render_crowd_png(s, nullptr, o, &without));
  o.cages = true;
  const Image b = decode(crowd_viz::render_crowd_png(s, nullptr, o, &with));
  EXPECT_EQ(with.cages, 1u);  // the space cage; the time cage belongs to the time view
  // The outline along the cage's left and top edges, away from the paths.
  for (const Vec2 p : {Vec2{1, 2.5}, Vec2{2, 4}, Vec2{3, 3}}) {
    EXPECT_TRUE(colour_near(b, with, p.x, p.y, crowd_viz::kCrowdCage)) << p.x << "," << p.y;
    EXPECT_FALSE(colour_near(a, without, p.x, p.y, crowd_viz::kCrowdCage)) << p.x << "," << p.y;
  }
  // The translucent fill inside, white without cages.
  EXPECT_TRUE(near(pixel(b, with, 2.3, 2.7), blend_over_white(crowd_viz::kCrowdCage, 0.12), 3)) << "fill";
  EXPECT_TRUE(near(pixel(a, without, 2.3, 2.7), crowd_viz::kCrowdBackground, 3));
  // Paths stay visible through the cage.
  EXPECT_TRUE(near(pixel(b, with, 2.0, 0.0), crowd::character_rgb(0)));
}

TEST(CrowdRender, BeforePathsInGreyUnderneath) {
  Scene after = small_scene();
  // An obstacle below, so both pictures show the same ground (y from below -4 up).
  after.obstacles.push_back({{{4, -4.5}, {6, -4.5}, {6, -3.5}, {4, -3.5}}});
  Scene before = after;
  before.characters[0] = walker(1, {0, -2.3}, {10, -2.3}, 31);  // the path before it was moved to y = 0
  crowd_viz::CrowdPicture pic, alone;
  const Image img = decode(crowd_viz::render_crowd_png(after, &before, thick(), &pic));
  const Image plain = decode(crowd_viz::render_crowd_png(after, nullptr, thick(), &alone));
  EXPECT_EQ(pic.before_characters, 2u);
  for (double x : {2.3, 5.3, 8.3}) {
    EXPECT_TRUE(near(pixel(img, pic, x, -2.3), crowd_viz::kCrowdBefore, 3)) << x;
    // Where both scenes have the path, the after scene's colour is on top.
    EXPECT_TRUE(near(pixel(img, pic, x, 5), crowd::character_rgb(1))) << x;
  }
  // Without it the same view, and nothing where the old path was.
  EXPECT_DOUBLE_EQ(alone.bx, pic.bx);
  EXPECT_DOUBLE_EQ(alone.ay, pic.ay);
  for (double x : {2.3, 5.3, 8.3}) EXPECT_TRUE(near(pixel(plain, alone, x, -2.3), crowd_viz::kCrowdBackground, 3)) << x;
}

TEST(CrowdRender, CollisionsMarkedInRed) {
  // Two characters crossing at (5, 5) in the same frame, and a third far away.
  Scene s;
  s.characters.push_back(walker(1, {0, 5}, {10, 5}, 31));
  s.characters.push_back(walker(2, {5, 0}, {5, 10}, 31));
  s.characters.push_back(walker(3, {0, 12}, {10, 12}, 31));
  crowd_viz::CrowdRenderOptions o = thick();
  crowd_viz::CrowdPicture plain, marked;
  const Image a = decode(crowd_viz::render_crowd_png(s, nullptr, o, &plain));
  o.collisions = true;
  const Image b = decode(crowd_viz::render_crowd_png(s, nullptr, o, &marked));
  EXPECT_EQ(plain.contacts, 0u);
  EXPECT_EQ(marked.contacts, 1u);
  EXPECT_EQ(marked.colliding_pairs, 1u);
  EXPECT_EQ(count_near(a, crowd_viz::kCrowdCollision), 0u);
  EXPECT_GT(count_near(b, crowd_viz::kCrowdCollision), 20u);
  // The circle (radius 0.25 m, the two within it) is around (5, 5), not near the third character.
  const double r = 0.25;
  EXPECT_TRUE(colour_near(b, marked, 5 - r, 5.0, crowd_viz::kCrowdCollision) ||
              colour_near(b, marked, 5.0, 5 + r, crowd_viz::kCrowdCollision));
  EXPECT_FALSE(colour_near(b, marked, 5, 12, crowd_viz::kCrowdCollision, 10));
}

// ---------------------------------------------------------------- the time view

TEST(CrowdRender, TimeViewDrawsTracksAndTimeCages) {
  Scene s = small_scene();
  s.track_order = {1, 0};  // character 1's track on row 0
  crowd_viz::CrowdRenderOptions o = thick();
  o.time_view = true;
  o.cages = true;
  crowd_viz::CrowdPicture pic;
  const Image img = decode(crowd_viz::render_crowd_png(s, nullptr, o, &pic));
  EXPECT_EQ(pic.cages, 1u);  // the time cage only
  EXPECT_GT(pic.bx, 0);
  EXPECT_GT(pic.by, 0);  // row 0 at the top
  // Time runs along x (0 .. 1 s), rows down y.
  EXPECT_TRUE(near(pixel(img, pic, 0.8, 0), crowd::character_rgb(1))) << "row 0 is character 1";
  EXPECT_TRUE(near(pixel(img, pic, 0.8, 1), crowd::character_rgb(0))) << "row 1 is character 0";
  EXPECT_TRUE(colour_near(img, pic, 0.2, 0.5, crowd_viz::kCrowdCage));
  EXPECT_TRUE(colour_near(img, pic, 0.6, 0.5, crowd_viz::kCrowdCage));
  EXPECT_FALSE(colour_near(img, pic, 0.9, 0.5, crowd_viz::kCrowdCage));
}

// ---------------------------------------------------------------- contacts

TEST(CrowdContacts, CrossingInTheSameFrameCollides) {
  Scene s;
  s.fps = 1;
  // A along y = 0, B along x = 0, one metre a frame; both at (0, 0) in frame 5.
  s.characters.push_back(walker(1, {-5, 0}, {5, 0}, 11, 0, 1));
  s.characters.push_back(walker(2, {0, -5}, {0, 5}, 11, 0, 1));
  const auto c = crowd::find_contacts(s, 0.5);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].a, 0);
  EXPECT_EQ(c[0].b, 1);
  EXPECT_EQ(c[0].first_frame, 5);
  EXPECT_EQ(c[0].last_frame, 5);
  EXPECT_EQ(c[0].closest_frame, 5);
  EXPECT_EQ(c[0].distance, 0.0);
  EXPECT_EQ(c[0].midpoint, (Vec2{0, 0}));
  EXPECT_EQ(crowd::colliding_pairs(c), 1u);
  // A larger radius: frames 4..6 (√2 m apart at 4 and 6).
  const auto wide = crowd::find_contacts(s, 1.5);
  ASSERT_EQ(wide.size(), 1u);
  EXPECT_EQ(wide[0].first_frame, 4);
  EXPECT_EQ(wide[0].last_frame, 6);
  EXPECT_EQ(wide[0].closest_frame, 5);
}

TEST(CrowdContacts, SamePlaceAtDifferentFramesIsNoCollision) {
  Scene s;
  s.fps = 1;
  s.characters.push_back(walker(1, {-5, 0}, {5, 0}, 11, 0, 1));
  s.characters.push_back(walker(2, {0, -5}, {0, 5}, 11, 3, 1));  // at (0, 0) in frame 8, A was there in frame 5
  EXPECT_TRUE(crowd::find_contacts(s, 0.5).empty());
  // Closest in frames 6 and 7: (f−5)² + (f−8)² = 5 m².
  EXPECT_TRUE(crowd::find_contacts(s, 2.2).empty());
  const auto k = crowd::find_contacts(s, 2.3);
  ASSERT_EQ(k.size(), 1u);
  EXPECT_EQ(k[0].first_frame, 6);
  EXPECT_EQ(k[0].last_frame, 7);
  EXPECT_EQ(k[0].closest_frame, 6);
  EXPECT_DOUBLE_EQ(k[0].distance, std::sqrt(5.0));
}

TEST(CrowdContacts, MeetingTwiceAndWalkingSideBySide) {
  Scene s;
  s.fps = 1;
  crowd::Character a = walker(1, {0, 0}, {10, 0}, 11, 0, 1);
  crowd::Character b = a;
  b.id = 2;
  for (std::size_t i = 0; i < b.path.size(); ++i) b.path[i].y = (i == 2 || i == 3 || i == 8) ? 0.2 : 2.0;
  crowd::Character c = walker(3, {0, -0.3}, {10, -0.3}, 11, 0, 1);
  s.characters = {a, b, c};
  const auto k = crowd::find_contacts(s, 0.5);
  // a–b in frames 2..3 and 8; a–c all the way (0.3 m); b–c never.
  ASSERT_EQ(k.size(), 3u);
  EXPECT_EQ(k[0].a, 0);
  EXPECT_EQ(k[0].b, 2);
  EXPECT_EQ(k[0].first_frame, 0);
  EXPECT_EQ(k[0].last_frame, 10);
  EXPECT_NEAR(k[0].distance, 0.3, 1e-12);
  EXPECT_EQ(k[1].b, 1);
  EXPECT_EQ(k[1].first_frame, 2);
  EXPECT_EQ(k[1].last_frame, 3);
  EXPECT_EQ(k[2].b, 1);
  EXPECT_EQ(k[2].first_frame, 8);
  EXPECT_EQ(crowd::colliding_pairs(k), 2u);
}

TEST(CrowdContacts, AcrossCellBordersAndFarAway) {
  Scene s;
  s.fps = 1;
  // 0.31 m apart across x = 0 (cells −1 and 0 for radius 0.4).
  s.characters.push_back(walker(1, {-0.01, 3}, {-0.01, 4}, 2, 0, 1));
  s.characters.push_back(walker(2, {0.3, 3}, {0.3, 4}, 2, 0, 1));
  // Near the scene's bound, 9.9e8 m from the origin (cell 2.5e9, beyond an
  // int: clamped): still found.
  s.characters.push_back(walker(3, {9.9e8, 0}, {9.9e8, 1}, 2, 0, 1));
  s.characters.push_back(walker(4, {9.9e8 + 0.25, 0}, {9.9e8 + 0.25, 1}, 2, 0, 1));
  const auto k = crowd::find_contacts(s, 0.4);
  ASSERT_EQ(k.size(), 2u);
  EXPECT_EQ(k[0].a, 0);
  EXPECT_EQ(k[0].b, 1);
  EXPECT_NEAR(k[0].distance, 0.31, 1e-12);
  EXPECT_EQ(k[1].a, 2);
  EXPECT_EQ(k[1].b, 3);
}

TEST(CrowdContacts, AgreeWithBruteForce) {
  Scene s = crowd::generate_scene(crowd::GeneratedKind::crossing);
  // Stagger some starts so characters enter and leave at different frames.
  for (std::size_t c = 0; c < s.characters.size(); c += 3) {
    auto& ch = s.characters[c];
    ch.start_frame = static_cast<int>(c % 40);
    for (std::size_t i = 0; i < ch.time.size(); ++i) ch.time[i] = (ch.start_frame + static_cast<double>(i)) / s.fps;
  }
  const double radius = 0.5;
  std::vector<crowd::Contact> brute;
  for (int a = 0; a < static_cast<int>(s.characters.size()); ++a)
    for (int b = a + 1; b < static_cast<int>(s.characters.size()); ++b) {
      const auto& A = s.characters[static_cast<std::size_t>(a)];
      const auto& B = s.characters[static_cast<std::size_t>(b)];
      const int f0 = std::max(A.start_frame, B.start_frame);
      const int f1 =
          std::min(A.start_frame + static_cast<int>(A.path.size()), B.start_frame + static_cast<int>(B.path.size()));
      bool open = false;
      for (int f = f0; f < f1; ++f) {
        const Vec2 p = A.path[static_cast<std::size_t>(f - A.start_frame)],
                   q = B.path[static_cast<std::size_t>(f - B.start_frame)];
        const double d = std::sqrt((p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y));
        if (d < radius) {
          if (!open)
            brute.push_back({a, b, f, f, f, d, {0.5 * (p.x + q.x), 0.5 * (p.y + q.y)}});
          else if (d < brute.back().distance)
            brute.back().distance = d, brute.back().closest_frame = f,
            brute.back().midpoint = {0.5 * (p.x + q.x), 0.5 * (p.y + q.y)};
          brute.back().last_frame = f;
          open = true;
        } else {
          open = false;
        }
      }
    }
  std::stable_sort(brute.begin(), brute.end(), [](const crowd::Contact& x, const crowd::Contact& y) {
    if (x.first_frame != y.first_frame) return x.first_frame < y.first_frame;
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  });
  const auto fast = crowd::find_contacts(s, radius);
  EXPECT_GT(fast.size(), 100u);
  ASSERT_EQ(fast.size(), brute.size());
  for (std::size_t k = 0; k < fast.size(); ++k) ASSERT_EQ(fast[k], brute[k]) << "contact " << k;
}

TEST(CrowdContacts, BadInput) {
  Scene s;
  s.characters.push_back(walker(1, {0, 0}, {1, 0}, 3));
  for (double r : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      crowd::find_contacts(s, r);
      ADD_FAILURE() << "radius " << r << " accepted";
    } catch (const troupe::base::Error& e) {
      EXPECT_NE(std::string(e.what()).find("radius must be a positive number of metres"), std::string::npos)
          << e.what();
    }
  }
  s.characters[0].path[1].x = std::nan("");
  EXPECT_THROW(crowd::find_contacts(s, 0.5), crowd::SceneError);
  EXPECT_TRUE(crowd::find_contacts(Scene{}, 0.5).empty());
}

// ---------------------------------------------------------------- bad input and files

TEST(CrowdRender, BadOptionsAndScenes) {
  const Scene s = small_scene();
  const auto message = [&](crowd_viz::CrowdRenderOptions o, const Scene& sc) {
    try {
      crowd_viz::render_crowd_png(sc, nullptr, o);
    } catch (const troupe::base::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  crowd_viz::CrowdRenderOptions o;
  o.width = 50;
  EXPECT_EQ(message(o, s), "crowd render: image size 50x900 is outside 100..8000 pixels");
  o = {};
  o.radius = -1;
  EXPECT_NE(message(o, s).find("collision radius must be a positive number"), std::string::npos);
  o.radius = 1e300;
  EXPECT_EQ(message(o, s),
            "crowd render: the collision radius must be a positive number of metres up to 10, got 1e+300");
  Scene far = s;
  far.characters[0].path[3] = {5e9, 0};
  EXPECT_NE(message({}, far).find("reaches beyond ±1e9"), std::string::npos) << message({}, far);
  Scene bad = s;
  bad.characters[1].path[2].y = std::numeric_limits<double>::infinity();
  EXPECT_NE(message({}, bad).find("character 1"), std::string::npos) << message({}, bad);
  // An empty scene still gives a picture.
  const Image empty = decode(crowd_viz::render_crowd_png(Scene{}, nullptr, {}));
  EXPECT_EQ(empty.width, 1200);
}

TEST(CrowdRender, WritesAtomically) {
  troupe::test::ScratchDir dir("crowd-render");
  const std::string out = dir.file("view.png");
  crowd_viz::write_crowd_png(small_scene(), nullptr, {}, out);
  const std::string first = troupe::base::read_file(out);
  EXPECT_EQ(decode(first).width, 1200);
  // A failed render leaves the previous picture as it was.
  Scene bad = small_scene();
  bad.characters[0].time[4] = bad.characters[0].time[3];
  EXPECT_THROW(crowd_viz::write_crowd_png(bad, nullptr, {}, out), troupe::base::Error);
  EXPECT_EQ(troupe::base::read_file(out), first);
  EXPECT_THROW(crowd_viz::write_crowd_png(small_scene(), nullptr, {}, dir.file("no-such-folder/view.png")),
               troupe::base::Error);
}

TEST(CrowdRenderCli, RendersAndReports) {
  troupe::test::ScratchDir dir("crowd-render-cli");
  const std::string scene = dir.file("s.json"), before = dir.file("b.json"), out = dir.file("s.png");
  crowd::save_scene(small_scene(), scene);
  Scene b = small_scene();
  b.characters[0] = walker(1, {0, -2}, {10, -2}, 31);
  crowd::save_scene(b, before);
  const auto r = troupe::test::run_troupe("crowd render '" + scene + "' --out '" + out + "' --before '" + before +
                                          "' --cages --collisions --size 640x480 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = troupe::test::parse_json(r.output);
  EXPECT_EQ(j["out"], out);
  EXPECT_EQ(j["width"], 640);
  EXPECT_EQ(j["height"], 480);
  EXPECT_EQ(j["characters"], 2);
  EXPECT_EQ(j["before_characters"], 2);
  EXPECT_EQ(j["cages"], 1);
  EXPECT_EQ(j["collisions"], 0);
  const Image img = decode(troupe::base::read_file(out));
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 480);
  const auto t =
      troupe::test::run_troupe("crowd render '" + scene + "' --time --cages --out '" + dir.file("t.png") + "'");
  ASSERT_EQ(t.exit_code, 0) << t.output;
  EXPECT_NE(t.output.find("wrote " + dir.file("t.png") + " (1200x900, time-track view): 2 characters, 1 cages"),
            std::string::npos)
      << t.output;
}

TEST(CrowdRenderCli, ClearErrors) {
  troupe::test::ScratchDir dir("crowd-render-errors");
  const std::string scene = dir.file("s.json");
  crowd::save_scene(small_scene(), scene);
  const auto missing =
      troupe::test::run_troupe("crowd render '" + dir.file("nope.json") + "' --out '" + dir.file("x.png") + "'");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.output.find(dir.file("nope.json")), std::string::npos) << missing.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
  const auto unwritable =
      troupe::test::run_troupe("crowd render '" + scene + "' --out '" + dir.file("no-such-folder/x.png") + "'");
  EXPECT_NE(unwritable.exit_code, 0);
  EXPECT_NE(unwritable.output.find("no-such-folder/x.png"), std::string::npos) << unwritable.output;
  const auto size =
      troupe::test::run_troupe("crowd render '" + scene + "' --size 640 --out '" + dir.file("x.png") + "'");
  EXPECT_NE(size.exit_code, 0);
  EXPECT_NE(size.output.find("--size: expected WxH in pixels (e.g. 1200x900), got '640'"), std::string::npos)
      << size.output;
  const auto bad_before = troupe::test::run_troupe("crowd render '" + scene + "' --before '" + dir.file("s.png") +
                                                   "' --out '" + dir.file("x.png") + "'");
  EXPECT_NE(bad_before.exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
}
