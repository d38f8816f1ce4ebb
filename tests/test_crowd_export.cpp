// Crowd export (crowd/export_bvh.h, export_csv.h, export_gltf.h) on tiny
// hand-built scenes and clips: the CSV rows, a BVH that reads back, and the
// glTF document (nodes, skins, animation, accessors, the decoded buffer)
// in both containers.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/file_io.h"
#include "crowd/export_bvh.h"
#include "crowd/export_csv.h"
#include "crowd/export_gltf.h"
#include "crowd/scene.h"
#include "crowd/time_track.h"
#include "motion/bvh.h"
#include "motion/fk.h"
#include "motion/quat.h"
#include "test_support.h"

using namespace troupe;
using nlohmann::json;

namespace {

crowd::Scene two_characters() {
  crowd::Scene s;
  s.fps = 30;
  crowd::Character a;
  a.id = 17;
  a.start_frame = 240;
  a.path = {{1.25, -0.5}, {1.5, -0.5}, {1.75, -0.25}};
  a.time = {8, 8.1, 8.25};
  crowd::Character b;
  b.id = 3;
  b.start_frame = 0;
  b.path = {{0, 0}, {0.1, 0.2}};
  b.time = {0, 1.0 / 30.0};  // unedited: its points are scene frames 0 and 1
  s.characters = {a, b};
  return s;
}

// root (translation animated) → spine (rotation animated) → head (static).
motion::Clip tiny_clip(int frames, double x0) {
  motion::Clip c;
  using motion::Channel;
  const std::vector<Channel> rot{Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
  std::vector<Channel> all{Channel::Xposition, Channel::Yposition, Channel::Zposition};
  all.insert(all.end(), rot.begin(), rot.end());
  c.skeleton.add_joint({"Hips", -1, {0, 90, 0}, all});
  c.skeleton.add_joint({"Spine", 0, {0, 20, 0}, rot});
  c.skeleton.add_joint({"Head", 1, {0, 30, 5}, rot});
  c.frame_time = 1.0 / 30;
  c.resize(frames);
  for (int f = 0; f < frames; ++f) {
    c.translation(f, 0) = {x0 + 10.0 * f, 90, -4.0 * f};
    c.rotation(f, 1) = motion::quat_from_axis_angle({0, 0, 1}, 0.1 * f);
  }
  return c;
}

std::uint32_t u32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(s[at + static_cast<std::size_t>(i)]);
  return v;
}

std::string base64_decode(const std::string& in) {
  std::string out;
  int bits = 0;
  std::uint32_t acc = 0;
  for (const char ch : in) {
    int v;
    if (ch >= 'A' && ch <= 'Z')
      v = ch - 'A';
    else if (ch >= 'a' && ch <= 'z')
      v = ch - 'a' + 26;
    else if (ch >= '0' && ch <= '9')
      v = ch - '0' + 52;
    else if (ch == '+')
      v = 62;
    else if (ch == '/')
      v = 63;
    else
      break;  // '='
    acc = acc << 6 | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>(acc >> bits & 0xff);
    }
  }
  return out;
}

// Floats of accessor `i` from the decoded buffer.
std::vector<float> accessor_floats(const json& doc, const std::string& buffer, int i) {
  const json& a = doc.at("accessors").at(i);
  static const std::map<std::string, int> width{{"SCALAR", 1}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};
  const std::size_t n = a.at("count").get<std::size_t>() * static_cast<std::size_t>(width.at(a.at("type")));
  std::vector<float> v(n);
  std::memcpy(v.data(), buffer.data() + a.at("byteOffset").get<std::size_t>(), n * sizeof(float));
  return v;
}

int node_named(const json& doc, const std::string& name) {
  for (std::size_t i = 0; i < doc.at("nodes").size(); ++i)
    if (doc["nodes"][i].at("name") == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

TEST(CrowdCsv, OneRowPerSceneFrameWhereTheTimeTrackPutsTheCharacter) {
  const crowd::Scene s = two_characters();
  // b: an unedited track, its rows its path points. a: a track of 8 … 8.25 s
  // whose points are 3, 4.5 frames apart: the scene frames 240 … 247,
  // positions linear in time between the points.
  EXPECT_EQ(crowd::paths_csv(s, {1}), "id,frame,time,x,y\n3,0,0,0,0\n3,1,0.03333333333333333,0.1,0.2\n");
  const std::string csv = crowd::paths_csv(s, {0});
  std::vector<std::string> rows;
  for (std::size_t p = 0, e; (e = csv.find('\n', p)) != std::string::npos; p = e + 1)
    rows.push_back(csv.substr(p, e - p));
  ASSERT_EQ(rows.size(), 1u + 8u) << csv;
  EXPECT_EQ(rows[1], "17,240,8,1.25,-0.5");
  EXPECT_EQ(rows[8].rfind("17,247,8.233333333333333,", 0), 0u) << rows[8];
  for (int n = 0; n < 8; ++n) {
    double f = 0, t = 0, x = 0, y = 0;
    long id = 0;
    ASSERT_EQ(std::sscanf(rows[static_cast<std::size_t>(n) + 1].c_str(), "%ld,%lf,%lf,%lf,%lf", &id, &f, &t, &x, &y),
              5);
    EXPECT_EQ(f, 240 + n);
    EXPECT_DOUBLE_EQ(t, f / 30);  // time = frame ÷ fps
    crowd::Vec2 p;
    ASSERT_TRUE(crowd::position_at_time(s.characters[0], t, p));
    EXPECT_DOUBLE_EQ(x, p.x);
    EXPECT_DOUBLE_EQ(y, p.y);
  }
  // 8.1 s is point 1 exactly: frame 243.
  EXPECT_EQ(rows[4], "17,243,8.1,1.5,-0.5");
  EXPECT_EQ(crowd::paths_csv(s), csv + crowd::paths_csv(s, {1}).substr(std::string("id,frame,time,x,y\n").size()));
  EXPECT_THROW(crowd::paths_csv(s, {2}), troupe::base::Error);
  troupe::test::ScratchDir dir("crowd-csv");
  crowd::save_paths_csv(s, dir.file("p.csv"), {0});
  EXPECT_EQ(troupe::base::read_file(dir.file("p.csv")).size(), crowd::paths_csv(s, {0}).size());
  EXPECT_THROW(crowd::save_paths_csv(s, dir.file("no/such/dir/p.csv")), troupe::base::Error);
}

TEST(CrowdCsv, ATimeShiftOfThreeSecondsMovesEveryRowByThreeSeconds) {
  crowd::Scene s = two_characters();
  const crowd::Scene before = s;
  for (double& t : s.characters[0].time) t += 3;
  const std::string a = crowd::paths_csv(before, {0}), b = crowd::paths_csv(s, {0});
  std::vector<std::array<double, 5>> ra, rb;
  for (const auto* text : {&a, &b})
    for (std::size_t p = text->find('\n') + 1, e; (e = text->find('\n', p)) != std::string::npos; p = e + 1) {
      std::array<double, 5> r{};
      std::sscanf(text->substr(p, e - p).c_str(), "%lf,%lf,%lf,%lf,%lf", &r[0], &r[1], &r[2], &r[3], &r[4]);
      (text == &a ? ra : rb).push_back(r);
    }
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t k = 0; k < ra.size(); ++k) {
    EXPECT_EQ(rb[k][1], ra[k][1] + 90) << k;  // frames
    EXPECT_NEAR(rb[k][2], ra[k][2] + 3, 1e-12) << k;
    EXPECT_NEAR(rb[k][3], ra[k][3], 1e-12) << k;
    EXPECT_NEAR(rb[k][4], ra[k][4], 1e-12) << k;
  }
}

TEST(CrowdBvh, OneFilePerCharacterNamedByIdThatReadsBack) {
  troupe::test::ScratchDir dir("crowd-bvh");
  const motion::Clip clip = tiny_clip(4, 100);
  const std::string path = crowd::save_character_bvh(clip, 17, dir.file("out"));
  EXPECT_EQ(path, (dir.path() / "out" / "17.bvh").string());
  EXPECT_EQ(crowd::bvh_file_name(-2), "-2.bvh");
  const motion::Clip back = motion::read_bvh_file(path);
  ASSERT_EQ(back.frame_count(), 4);
  EXPECT_LT(motion::max_joint_distance(back, clip), 1e-4);
  EXPECT_NEAR(back.translation(3, 0).x, 130, 1e-9);
  troupe::base::write_file_atomic(dir.file("plain"), "x");
  EXPECT_THROW(crowd::save_character_bvh(clip, 1, dir.file("plain")), troupe::base::Error);
}

TEST(CrowdGltf, DocumentHoldsNodesSkinsAndAnimationInMetres) {
  const motion::Clip a = tiny_clip(5, 100), b = tiny_clip(3, -50);
  const std::vector<crowd::GltfCharacter> chars{{17, 240, &a}, {3, 238, &b}};
  const std::string text = crowd::make_gltf(chars, 30, crowd::GltfContainer::gltf);
  const json doc = json::parse(text);
  EXPECT_EQ(doc.at("asset").at("version"), "2.0");
  ASSERT_EQ(doc.at("nodes").size(), 2u * 4u);  // a character node and 3 joints each
  ASSERT_EQ(doc.at("scenes").at(0).at("nodes"), json({0, 4}));
  EXPECT_EQ(doc["nodes"][0].at("name"), "character_17");
  EXPECT_EQ(doc["nodes"][1].at("name"), "c17_Hips");
  EXPECT_EQ(doc["nodes"][2].at("name"), "c17_Spine");
  EXPECT_EQ(doc["nodes"][1].at("children"), json({2}));
  EXPECT_EQ(doc["nodes"][3].at("translation"), json({0.0f, 0.3f, 0.05f}));  // the head's rest offset, m
  ASSERT_EQ(doc.at("skins").size(), 2u);
  EXPECT_EQ(doc["skins"][1].at("joints"), json({5, 6, 7}));

  const std::string uri = doc.at("buffers").at(0).at("uri");
  const std::string prefix = "data:application/octet-stream;base64,";
  ASSERT_EQ(uri.rfind(prefix, 0), 0u);
  const std::string buffer = base64_decode(uri.substr(prefix.size()));
  ASSERT_EQ(buffer.size(), doc["buffers"][0].at("byteLength").get<std::size_t>());

  const json& anim = doc.at("animations").at(0);
  // Per character: Hips translation + rotation, Spine rotation, Head
  // rotation (its translation is the rest offset), and the root node's
  // scale that hides it outside its frames (the export spans 238…244).
  ASSERT_EQ(anim.at("channels").size(), 2u * 5u);
  const auto channel_of = [&](int node, const std::string& path) -> const json& {
    for (const auto& c : anim.at("channels"))
      if (c.at("target") == json({{"node", node}, {"path", path}})) return c;
    ADD_FAILURE() << "no " << path << " channel on node " << node;
    return anim["channels"][0];
  };
  for (const auto& c : anim.at("channels"))
    EXPECT_EQ(anim["samplers"][c.at("sampler").get<int>()].at("interpolation"),
              c["target"].at("path") == "scale" ? "STEP" : "LINEAR");
  // Character 17 (frames 240…244): hidden until frame 240, then shown to the end.
  const json& hide17 = anim["samplers"][channel_of(0, "scale").at("sampler").get<int>()];
  EXPECT_EQ(accessor_floats(doc, buffer, hide17.at("input")), (std::vector<float>{0.f, 2 / 30.f}));
  EXPECT_EQ(accessor_floats(doc, buffer, hide17.at("output")), (std::vector<float>{0, 0, 0, 1, 1, 1}));
  // Character 3 (frames 238…240): shown from the start, hidden from frame 241.
  const json& hide3 = anim["samplers"][channel_of(4, "scale").at("sampler").get<int>()];
  EXPECT_EQ(accessor_floats(doc, buffer, hide3.at("input")), (std::vector<float>{0.f, 3 / 30.f}));
  EXPECT_EQ(accessor_floats(doc, buffer, hide3.at("output")), (std::vector<float>{1, 1, 1, 0, 0, 0}));
  const json& ch0 = channel_of(1, "translation");
  const json& sampler = anim["samplers"][ch0.at("sampler").get<int>()];
  const int input = sampler.at("input");
  // Times from the earliest exported frame (238): character 17 starts 2 frames later.
  EXPECT_EQ(accessor_floats(doc, buffer, input),
            (std::vector<float>{2 / 30.f, 3 / 30.f, 4 / 30.f, 5 / 30.f, 6 / 30.f}));
  EXPECT_FLOAT_EQ(doc["accessors"][input].at("min")[0].get<float>(), 2 / 30.f);
  EXPECT_FLOAT_EQ(doc["accessors"][input].at("max")[0].get<float>(), 6 / 30.f);
  const std::vector<float> t = accessor_floats(doc, buffer, sampler.at("output"));
  ASSERT_EQ(t.size(), 15u);
  EXPECT_FLOAT_EQ(t[3 * 4 + 0], 1.4f);  // (100 + 40) cm
  EXPECT_FLOAT_EQ(t[3 * 4 + 1], 0.9f);
  EXPECT_FLOAT_EQ(t[3 * 4 + 2], -0.16f);
  // The spine's rotation at frame 2, as x, y, z, w.
  int spine_rotation = -1;
  for (const auto& c : anim.at("channels"))
    if (c.at("target").at("node") == node_named(doc, "c17_Spine") && c["target"].at("path") == "rotation")
      spine_rotation = anim["samplers"][c.at("sampler").get<int>()].at("output");
  ASSERT_GE(spine_rotation, 0);
  const std::vector<float> q = accessor_floats(doc, buffer, spine_rotation);
  const motion::Quat expected = a.rotation(2, 1);
  EXPECT_FLOAT_EQ(q[8 + 2], static_cast<float>(expected.z));
  EXPECT_FLOAT_EQ(q[8 + 3], static_cast<float>(expected.w));
  EXPECT_FLOAT_EQ(q[8 + 0], 0.f);
}

TEST(CrowdGltf, BinaryContainerAndBadInput) {
  const motion::Clip a = tiny_clip(4, 0);
  const std::vector<crowd::GltfCharacter> chars{{1, 0, &a}};
  const std::string glb = crowd::make_gltf(chars, 30, crowd::GltfContainer::glb);
  ASSERT_GT(glb.size(), 28u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_EQ(u32(glb, 4), 2u);
  EXPECT_EQ(u32(glb, 8), glb.size());
  const std::uint32_t json_length = u32(glb, 12);
  EXPECT_EQ(glb.substr(16, 4), "JSON");
  EXPECT_EQ(json_length % 4, 0u);
  const json doc = json::parse(glb.substr(20, json_length));
  EXPECT_FALSE(doc.at("buffers").at(0).contains("uri"));
  const std::size_t bin = 20 + json_length;
  EXPECT_EQ(glb.substr(bin + 4, 4), std::string("BIN\0", 4));
  EXPECT_GE(u32(glb, bin), doc["buffers"][0].at("byteLength").get<std::uint32_t>());
  EXPECT_EQ(bin + 8 + u32(glb, bin), glb.size());

  troupe::test::ScratchDir dir("crowd-gltf");
  crowd::save_gltf(chars, 30, dir.file("a.GLB"));
  EXPECT_EQ(troupe::base::read_file(dir.file("a.GLB")), glb);
  EXPECT_EQ(crowd::gltf_container_for("x/y.GlTf"), crowd::GltfContainer::gltf);
  EXPECT_EQ(crowd::gltf_container_for("y.glb"), crowd::GltfContainer::glb);
  EXPECT_THROW(crowd::save_gltf(chars, 30, dir.file("a.obj")), troupe::base::Error);
  EXPECT_FALSE(std::filesystem::exists(dir.file("a.obj")));
  EXPECT_THROW(crowd::make_gltf({}, 30, crowd::GltfContainer::gltf), troupe::base::Error);
  EXPECT_THROW(crowd::make_gltf(chars, 0, crowd::GltfContainer::gltf), troupe::base::Error);
  EXPECT_THROW(crowd::make_gltf({{1, 0, nullptr}}, 30, crowd::GltfContainer::gltf), troupe::base::Error);
  motion::Clip nan = a;
  nan.translation(2, 0).y = std::nan("");
  try {
    crowd::make_gltf({{4, 0, &nan}}, 30, crowd::GltfContainer::glb);
    ADD_FAILURE() << "no error";
  } catch (const troupe::base::Error& e) {
    EXPECT_STREQ(e.what(), "glTF export: character id 4 has a non-finite translation");
  }
}
