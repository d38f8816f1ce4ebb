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
#include <numbers>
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

// Where accessor `a`'s data starts in the decoded buffer (its bufferView's
// offset + its own), checking the view holds all of it.
std::size_t accessor_start(const json& doc, const json& a, std::size_t bytes) {
  const json& view = doc.at("bufferViews").at(a.at("bufferView").get<std::size_t>());
  const std::size_t in_view = a.value("byteOffset", std::size_t{0});
  EXPECT_LE(in_view + bytes, view.at("byteLength").get<std::size_t>());
  return view.value("byteOffset", std::size_t{0}) + in_view;
}

std::size_t components(const json& a) {
  static const std::map<std::string, std::size_t> width{{"SCALAR", 1}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};
  return a.at("count").get<std::size_t>() * width.at(a.at("type"));
}

// Floats of accessor `i` from the decoded buffer.
std::vector<float> accessor_floats(const json& doc, const std::string& buffer, int i) {
  const json& a = doc.at("accessors").at(i);
  EXPECT_EQ(a.at("componentType"), 5126);
  std::vector<float> v(components(a));
  std::memcpy(v.data(), buffer.data() + accessor_start(doc, a, v.size() * sizeof(float)), v.size() * sizeof(float));
  return v;
}

// Unsigned integers (byte, short or int) of accessor `i`.
std::vector<std::uint32_t> accessor_uints(const json& doc, const std::string& buffer, int i) {
  const json& a = doc.at("accessors").at(i);
  const int type = a.at("componentType");
  const std::size_t size = type == 5121 ? 1 : type == 5123 ? 2 : 4;
  EXPECT_TRUE(type == 5121 || type == 5123 || type == 5125) << type;
  std::vector<std::uint32_t> v(components(a));
  const std::size_t start = accessor_start(doc, a, v.size() * size);
  for (std::size_t k = 0; k < v.size(); ++k)
    for (std::size_t b = 0; b < size; ++b)
      v[k] |= static_cast<std::uint32_t>(static_cast<unsigned char>(buffer[start + k * size + b])) << (8 * b);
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

TEST(CrowdGltf, DocumentHoldsNodesSkinsMeshAndAnimationInMetres) {
  const motion::Clip a = tiny_clip(5, 100), b = tiny_clip(3, -50);
  const std::vector<crowd::GltfCharacter> chars{{17, 240, &a}, {3, 238, &b}};
  const std::string text = crowd::make_gltf(chars, 30, crowd::GltfContainer::gltf);
  const json doc = json::parse(text);
  EXPECT_EQ(doc.at("asset").at("version"), "2.0");
  ASSERT_EQ(doc.at("nodes").size(), 2u * 5u);  // a character node, 3 joints and a body node each
  ASSERT_EQ(doc.at("scenes").at(0).at("nodes"), json({0, 4, 5, 9}));
  EXPECT_EQ(doc["nodes"][0].at("name"), "character_17");
  EXPECT_EQ(doc["nodes"][1].at("name"), "c17_Hips");
  EXPECT_EQ(doc["nodes"][2].at("name"), "c17_Spine");
  EXPECT_EQ(doc["nodes"][4].at("name"), "character_17_body");
  EXPECT_EQ(doc["nodes"][1].at("children"), json({2}));
  // The character node stands on the ground under its first root position
  // (1 m, 0, 0 m); the head keeps its rest offset, m.
  EXPECT_EQ(doc["nodes"][0].at("translation"), json({1.0f, 0.0f, 0.0f}));
  EXPECT_EQ(doc["nodes"][3].at("translation"), json({0.0f, 0.3f, 0.05f}));
  ASSERT_EQ(doc.at("skins").size(), 2u);
  EXPECT_EQ(doc["skins"][1].at("joints"), json({6, 7, 8}));
  // One mesh for the one skeleton, each body node with its character's skin.
  ASSERT_EQ(doc.at("meshes").size(), 1u);
  EXPECT_EQ(doc["nodes"][4].at("mesh"), 0);
  EXPECT_EQ(doc["nodes"][4].at("skin"), 0);
  EXPECT_EQ(doc["nodes"][9].at("mesh"), 0);
  EXPECT_EQ(doc["nodes"][9].at("skin"), 1);
  EXPECT_FALSE(doc["nodes"][4].contains("translation"));

  const std::string uri = doc.at("buffers").at(0).at("uri");
  const std::string prefix = "data:application/octet-stream;base64,";
  ASSERT_EQ(uri.rfind(prefix, 0), 0u);
  const std::string buffer = base64_decode(uri.substr(prefix.size()));
  ASSERT_EQ(buffer.size(), doc["buffers"][0].at("byteLength").get<std::size_t>());

  const json& anim = doc.at("animations").at(0);
  // Per character: Hips translation + rotation, Spine rotation, Head
  // rotation (its translation is the rest offset), and the root node's
  // scale that hides it outside its frames.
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
  // The characters span frames 238…244; the animation runs from 237 to 245
  // (a frame of margin at each end), so both have both hide keys.
  EXPECT_EQ(doc.at("extras").at("first_frame"), 237);
  // Character 17 (frames 240…244): hidden until frame 240 and from 245.
  const json& hide17 = anim["samplers"][channel_of(0, "scale").at("sampler").get<int>()];
  EXPECT_EQ(accessor_floats(doc, buffer, hide17.at("input")), (std::vector<float>{0.f, 3 / 30.f, 8 / 30.f}));
  EXPECT_EQ(accessor_floats(doc, buffer, hide17.at("output")), (std::vector<float>{0, 0, 0, 1, 1, 1, 0, 0, 0}));
  // Character 3 (frames 238…240), the first to start: hidden at frame 237 and from 241.
  const json& hide3 = anim["samplers"][channel_of(5, "scale").at("sampler").get<int>()];
  EXPECT_EQ(accessor_floats(doc, buffer, hide3.at("input")), (std::vector<float>{0.f, 1 / 30.f, 4 / 30.f}));
  EXPECT_EQ(accessor_floats(doc, buffer, hide3.at("output")), (std::vector<float>{0, 0, 0, 1, 1, 1, 0, 0, 0}));
  const json& ch0 = channel_of(1, "translation");
  const json& sampler = anim["samplers"][ch0.at("sampler").get<int>()];
  const int input = sampler.at("input");
  // Times from frame 237: character 17 starts 3 frames later.
  EXPECT_EQ(accessor_floats(doc, buffer, input),
            (std::vector<float>{3 / 30.f, 4 / 30.f, 5 / 30.f, 6 / 30.f, 7 / 30.f}));
  EXPECT_FLOAT_EQ(doc["accessors"][input].at("min")[0].get<float>(), 3 / 30.f);
  EXPECT_FLOAT_EQ(doc["accessors"][input].at("max")[0].get<float>(), 7 / 30.f);
  // The root joint at frame 3, relative to the character node: the clip's
  // (130, 90, −12) cm is glTF (1.3, 0.9, 0.12) m, less the node's (1, 0, 0).
  const std::vector<float> t = accessor_floats(doc, buffer, sampler.at("output"));
  ASSERT_EQ(t.size(), 15u);
  EXPECT_FLOAT_EQ(t[3 * 3 + 0], 0.3f);
  EXPECT_FLOAT_EQ(t[3 * 3 + 1], 0.9f);
  EXPECT_FLOAT_EQ(t[3 * 3 + 2], 0.12f);
  // Its rotation: the clip's (none) turned about +Y by twice its direction
  // of travel θ = atan2(−4, 10) (from +X toward +Z), as x, y, z, w.
  const std::vector<float> root_q =
      accessor_floats(doc, buffer, anim["samplers"][channel_of(1, "rotation").at("sampler").get<int>()].at("output"));
  const double theta = std::atan2(-4.0, 10.0);
  EXPECT_FLOAT_EQ(root_q[8 + 1], static_cast<float>(std::sin(theta)));
  EXPECT_FLOAT_EQ(root_q[8 + 3], static_cast<float>(std::cos(theta)));
  EXPECT_EQ(doc["nodes"][1].at("rotation"),
            json({0.0f, static_cast<float>(std::sin(theta)), 0.0f, static_cast<float>(std::cos(theta))}));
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

// The buffer's bufferViews each hold one kind of data, with the target and
// alignment glTF asks for, and the mesh is a closed skinned body of the
// skeleton's size.
TEST(CrowdGltf, BufferViewsOfOneKindAndAWellFormedSkinnedMesh) {
  const motion::Clip a = tiny_clip(5, 100), b = tiny_clip(3, -50);
  motion::Clip c = tiny_clip(4, 0);
  c.skeleton.joint(2).offset.y = 40;  // another skeleton: a mesh of its own
  const json doc = json::parse(crowd::make_gltf({{1, 0, &a}, {2, 3, &b}, {3, 1, &c}}, 30, crowd::GltfContainer::gltf));
  const std::string uri = doc.at("buffers").at(0).at("uri");
  const std::string buffer = base64_decode(uri.substr(uri.find(',') + 1));
  ASSERT_EQ(doc.at("meshes").size(), 2u);
  EXPECT_EQ(doc["nodes"][node_named(doc, "character_1_body")].at("mesh"), 0);
  EXPECT_EQ(doc["nodes"][node_named(doc, "character_2_body")].at("mesh"), 0);
  EXPECT_EQ(doc["nodes"][node_named(doc, "character_3_body")].at("mesh"), 1);

  // What every accessor is used for.
  std::map<int, std::string> use;
  for (const auto& s : doc.at("skins")) use[s.at("inverseBindMatrices")] = "ibm";
  for (const auto& s : doc.at("animations").at(0).at("samplers")) {
    use[s.at("input")] = "input";
    use[s.at("output")] = "output";
  }
  for (const auto& m : doc.at("meshes"))
    for (const auto& p : m.at("primitives")) {
      for (const auto& [name, index] : p.at("attributes").items()) use[index] = "vertex";
      use[p.at("indices")] = "index";
    }
  ASSERT_EQ(use.size(), doc.at("accessors").size());  // none unused
  std::map<int, std::string> view_use;
  for (const auto& [accessor, what] : use) {
    const int view = doc["accessors"][accessor].at("bufferView");
    EXPECT_TRUE(view_use.emplace(view, what).first->second == what)
        << "bufferView " << view << " holds " << what << " and " << view_use[view];
  }
  for (const auto& [view, what] : view_use) {
    const json& v = doc["bufferViews"][view];
    EXPECT_EQ(v.value("byteOffset", 0) % 4, 0) << view;
    EXPECT_FALSE(v.contains("byteStride")) << view;
    if (what == "vertex")
      EXPECT_EQ(v.value("target", 0), 34962) << view;
    else if (what == "index")
      EXPECT_EQ(v.value("target", 0), 34963) << view;
    else
      EXPECT_FALSE(v.contains("target")) << view << " (" << what << ")";
  }
  for (const auto& [accessor, what] : use) {
    const json& acc = doc["accessors"][accessor];
    if (what == "input") {
      EXPECT_TRUE(acc.contains("min") && acc.contains("max")) << accessor;
    }
    const int size = acc.at("componentType") == 5121 ? 1 : acc.at("componentType") == 5123 ? 2 : 4;
    EXPECT_EQ(acc.value("byteOffset", 0) % size, 0) << accessor;
  }

  const json& prim = doc["meshes"][0].at("primitives").at(0);
  const json& attr = prim.at("attributes");
  const std::vector<float> pos = accessor_floats(doc, buffer, attr.at("POSITION"));
  const std::vector<float> normal = accessor_floats(doc, buffer, attr.at("NORMAL"));
  const std::vector<float> weights = accessor_floats(doc, buffer, attr.at("WEIGHTS_0"));
  const std::vector<std::uint32_t> joints = accessor_uints(doc, buffer, attr.at("JOINTS_0"));
  const std::vector<std::uint32_t> index = accessor_uints(doc, buffer, prim.at("indices"));
  const std::size_t n = pos.size() / 3;
  ASSERT_GT(n, 0u);
  ASSERT_EQ(normal.size(), 3 * n);
  ASSERT_EQ(joints.size(), 4 * n);
  ASSERT_EQ(weights.size(), 4 * n);
  ASSERT_EQ(index.size() % 3, 0u);
  std::vector<float> lo(3, 1e30f), hi(3, -1e30f);
  std::vector<int> per_joint(3, 0);
  for (std::size_t v = 0; v < n; ++v) {
    for (std::size_t i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], pos[3 * v + i]);
      hi[i] = std::max(hi[i], pos[3 * v + i]);
    }
    EXPECT_NEAR(std::hypot(normal[3 * v], normal[3 * v + 1], normal[3 * v + 2]), 1.0, 1e-6);
    ASSERT_LT(joints[4 * v], 3u);
    ++per_joint[joints[4 * v]];
    EXPECT_EQ(weights[4 * v], 1.f);
    EXPECT_EQ(weights[4 * v + 1] + weights[4 * v + 2] + weights[4 * v + 3], 0.f);
  }
  EXPECT_EQ(doc["accessors"][attr.at("POSITION").get<int>()].at("min"), json(lo));
  EXPECT_EQ(doc["accessors"][attr.at("POSITION").get<int>()].at("max"), json(hi));
  // Bound to the Hips (the bone to the spine) and the Spine (to the head),
  // the Head holding the head: every joint has vertices.
  for (int j = 0; j < 3; ++j) EXPECT_GT(per_joint[j], 0) << j;
  // The rest pose stands 0.9 m (the hips) to 1.4 m (the head joint) and more.
  EXPECT_LT(lo[1], 0.9f);
  EXPECT_GT(hi[1], 1.4f);
  EXPECT_LT(hi[1], 2.0f);
  // A closed surface: every edge in exactly two triangles, once each way.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::size_t t = 0; t < index.size(); t += 3)
    for (int e = 0; e < 3; ++e) {
      ASSERT_LT(index[t + e], n);
      ++edges[{index[t + e], index[t + (e + 1) % 3]}];
    }
  for (const auto& [e, count] : edges) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(edges.count({e.second, e.first}), 1u);
  }
  // Triangles face outwards: the sum over triangles of (centroid − the mesh's
  // centre) · normal is positive for each bone's capsule, and so overall.
  double outward = 0;
  for (std::size_t t = 0; t < index.size(); t += 3) {
    float p[3][3];
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) p[k][i] = pos[3 * index[t + k] + i];
    const float e1[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const float e2[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    const float cr[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    // The vertex normal of the first corner points the same way as the face.
    outward += cr[0] * normal[3 * index[t]] + cr[1] * normal[3 * index[t] + 1] + cr[2] * normal[3 * index[t] + 2];
    EXPECT_GE(cr[0] * normal[3 * index[t]] + cr[1] * normal[3 * index[t] + 1] + cr[2] * normal[3 * index[t] + 2], 0)
        << "triangle " << t / 3;
  }
  EXPECT_GT(outward, 0);
}

// Seen from above, the export is the scene's layout and the bodies are not
// mirrored: a character walking a counter-clockwise quarter circle in the
// scene has its root joint on the scene's (x, −y) at every frame, faces its
// direction of travel and has its left foot towards the circle's centre, as
// a person turning left does; its joints keep their distances and their
// handedness.
TEST(CrowdGltf, SceneAxesAreRightHandedAndBodiesAreNotMirrored) {
  // A body facing +Z at rest (its left at +X, as in the shared mocap), placed
  // as full_body.h places it: scene (x, y) on the clip's (X, Z), turned to
  // face the path's tangent.
  motion::Clip c;
  using motion::Channel;
  const std::vector<Channel> rot{Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
  c.skeleton.add_joint({"Hips",
                        -1,
                        {0, 90, 0},
                        {Channel::Xposition, Channel::Yposition, Channel::Zposition, Channel::Zrotation,
                         Channel::Xrotation, Channel::Yrotation}});
  c.skeleton.add_joint({"Head", 0, {0, 70, 0}, rot});
  c.skeleton.add_joint({"Nose", 1, {0, 0, 10}, rot});
  c.skeleton.add_joint({"Foot_L", 0, {12, -85, 0}, rot});
  c.skeleton.add_joint({"Foot_R", 0, {-12, -85, 0}, rot});
  const int F = 20;
  const double radius = 3;  // m, centred on the scene's (1, 2)
  c.frame_time = 1.0 / 30;
  c.resize(F);
  std::vector<std::array<double, 2>> path(F);
  for (int k = 0; k < F; ++k) {
    const double a = 0.5 * std::numbers::pi * k / (F - 1);
    path[k] = {1 + radius * std::cos(a), 2 + radius * std::sin(a)};
  }
  std::vector<double> tangent(F);  // scene angle of the path's tangent (scene.h path_tangent)
  for (int k = 0; k < F; ++k) {
    const auto& lo = path[std::max(k - 1, 0)];
    const auto& hi = path[std::min(k + 1, F - 1)];
    tangent[k] = std::atan2(hi[1] - lo[1], hi[0] - lo[0]);
    c.translation(k, 0) = {100 * path[k][0], 90, 100 * path[k][1]};
    for (int j = 1; j < 5; ++j) c.translation(k, j) = c.skeleton.joint(j).offset;
    // Facing the tangent: the body's +Z (clip angle 90°) turned by −(tangent − 90°) about +Y.
    c.rotation(k, 0) = motion::quat_from_axis_angle({0, 1, 0}, -(tangent[k] - 0.5 * std::numbers::pi));
  }
  const json doc = json::parse(crowd::make_gltf({{5, 0, &c}}, 30, crowd::GltfContainer::gltf));
  const std::string uri = doc.at("buffers").at(0).at("uri");
  const std::string buffer = base64_decode(uri.substr(uri.find(',') + 1));
  const json& anim = doc.at("animations").at(0);
  const auto value = [&](int node, const std::string& what, int k, int width, std::vector<float> fallback) {
    for (const auto& ch : anim.at("channels"))
      if (ch.at("target") == json({{"node", node}, {"path", what}})) {
        const std::vector<float> v =
            accessor_floats(doc, buffer, anim["samplers"][ch.at("sampler").get<int>()].at("output"));
        return std::vector<float>(v.begin() + k * width, v.begin() + (k + 1) * width);
      }
    return fallback;
  };
  // World positions of the joints at frame k from the document's nodes and channels.
  const auto world = [&](int k) {
    std::vector<motion::Vec3> out;
    std::vector<motion::Transform> global;
    const json& ground = doc["nodes"][0].at("translation");
    const motion::Transform character{{}, {ground[0].get<double>(), ground[1].get<double>(), ground[2].get<double>()}};
    for (int j = 0; j < 5; ++j) {
      const json& node = doc["nodes"][1 + j];
      const std::vector<float> t =
          value(1 + j, "translation", k, 3, node.value("translation", std::vector<float>{0, 0, 0}));
      const std::vector<float> q =
          value(1 + j, "rotation", k, 4, node.value("rotation", std::vector<float>{0, 0, 0, 1}));
      const motion::Transform local{{q[3], q[0], q[1], q[2]}, {t[0], t[1], t[2]}};
      const int parent = c.skeleton.joint(j).parent;
      global.push_back((parent < 0 ? character : global[parent]) * local);
      out.push_back(global.back().translation);
    }
    return out;
  };
  const std::vector<motion::Vec3> clip_p = motion::joint_positions(c);
  const auto triple = [](const motion::Vec3& a, const motion::Vec3& b, const motion::Vec3& d) {
    return motion::dot(a, motion::cross(b, d));
  };
  for (int k = 0; k < F; ++k) {
    const std::vector<motion::Vec3> g = world(k);
    // The root on the scene's point: glTF (X, −Z) = scene (x, y).
    EXPECT_NEAR(g[0].x, path[k][0], 1e-5) << k;
    EXPECT_NEAR(-g[0].z, path[k][1], 1e-5) << k;
    EXPECT_NEAR(g[0].y, 0.9, 1e-5) << k;
    // In the scene's own frame: facing the direction of travel, the left foot inside the turn.
    const auto scene_of = [](const motion::Vec3& p) { return std::array<double, 2>{p.x, -p.z}; };
    const std::array<double, 2> travel{std::cos(tangent[k]), std::sin(tangent[k])}, nose = scene_of(g[2] - g[1]);
    EXPECT_NEAR((travel[0] * nose[0] + travel[1] * nose[1]) / std::hypot(nose[0], nose[1]), 1.0, 1e-6) << k;
    const auto from_centre = [&](const motion::Vec3& p) { return std::hypot(p.x - 1, -p.z - 2); };
    EXPECT_LT(from_centre(g[3]), from_centre(g[4]) - 0.2) << k;
    // Rigid and proper: the same distances and the same handedness as the clip's body.
    const auto at = [&](int j) { return clip_p[static_cast<std::size_t>(k) * 5 + j] * 0.01; };
    for (int j = 1; j < 5; ++j) EXPECT_NEAR(motion::distance(g[j], g[0]), motion::distance(at(j), at(0)), 1e-5);
    EXPECT_NEAR(triple(g[1] - g[0], g[3] - g[0], g[4] - g[0]), triple(at(1) - at(0), at(3) - at(0), at(4) - at(0)),
                1e-5)
        << k;
  }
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
