#include "crowd/export_gltf.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>

#include "base/error.h"
#include "base/file_io.h"
#include "crowd/locomotion.h"
#include "motion/quat.h"

namespace troupe::crowd {

using motion::Quat;
using motion::Vec3;
using nlohmann::json;

namespace {

constexpr double kMPerCm = 0.01;
constexpr double kRestTolerance =
    1e-3;  // cm: a translation this close to the rest offset is the rest offset (mocap keeps ~1e-5 cm noise there)
constexpr double kStill = 1e-7;  // cm: a shorter ground tangent of the root has no direction (full_body's 1e-9 m)
constexpr int kFloat = 5126, kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125;  // componentType
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;                                // bufferView target
constexpr int kSides = 8;                                                                       // of a capsule's ring

// The buffer as bufferViews of one kind of data each, and the accessors
// into them.
class BufferBuilder {
 public:
  // A new bufferView for `target` (0: none, e.g. animation data).
  int view(int target = 0) {
    views_.push_back({std::string(), target});
    return static_cast<int>(views_.size()) - 1;
  }

  // Appends `values` (floats) as one accessor of `type` ("SCALAR", "VEC3",
  // ...) to `view`; returns its index.
  int add_floats(int view, const std::vector<float>& values, int components, const char* type, bool with_bounds) {
    std::string& data = start(view);
    json a = accessor(view, data.size(), kFloat, values.size() / static_cast<std::size_t>(components), type);
    const std::size_t at = data.size();
    data.resize(at + values.size() * sizeof(float));
    std::memcpy(data.data() + at, values.data(), values.size() * sizeof(float));
    if (with_bounds) bounds(a, values, components);
    return push(std::move(a));
  }

  // The same for unsigned integers stored as `component_type` (unsigned
  // byte, short or int; the values must fit).
  int add_uints(int view, const std::vector<std::uint32_t>& values, int component_type, int components,
                const char* type, bool with_bounds) {
    const std::size_t size = component_type == kUnsignedByte ? 1 : component_type == kUnsignedShort ? 2 : 4;
    std::string& data = start(view);
    json a = accessor(view, data.size(), component_type, values.size() / static_cast<std::size_t>(components), type);
    for (const std::uint32_t v : values)
      for (std::size_t b = 0; b < size; ++b) data += static_cast<char>(v >> (8 * b) & 0xff);
    if (with_bounds) bounds(a, values, components);
    return push(std::move(a));
  }

  // The buffer's bytes; fills `buffer_views` (the views that hold data, each
  // starting on a multiple of 4 bytes) and points the accessors at them.
  // Empties the views.
  std::string finish(json& buffer_views) {
    std::string out;
    std::size_t total = 0;
    for (const auto& v : views_) total += v.bytes.size() + 3;
    out.reserve(total);
    std::vector<int> index(views_.size(), -1);
    buffer_views = json::array();
    for (std::size_t v = 0; v < views_.size(); ++v) {
      if (views_[v].bytes.empty()) continue;
      while (out.size() % 4 != 0) out += '\0';
      json bv{{"buffer", 0}, {"byteOffset", out.size()}, {"byteLength", views_[v].bytes.size()}};
      if (views_[v].target != 0) bv["target"] = views_[v].target;
      index[v] = static_cast<int>(buffer_views.size());
      buffer_views.push_back(std::move(bv));
      out += views_[v].bytes;
      std::string().swap(views_[v].bytes);  // each byte held twice at most for one view's time
    }
    for (auto& a : accessors_) a["bufferView"] = index[a["bufferView"].get<std::size_t>()];
    return out;
  }
  json& accessors() { return accessors_; }

 private:
  struct View {
    std::string bytes;
    int target = 0;
  };

  // The view's bytes, padded to a multiple of 4 for the next accessor.
  std::string& start(int view) {
    std::string& data = views_[static_cast<std::size_t>(view)].bytes;
    while (data.size() % 4 != 0) data += '\0';
    return data;
  }
  static json accessor(int view, std::size_t offset, int component_type, std::size_t count, const char* type) {
    json a{{"bufferView", view}, {"componentType", component_type}, {"count", count}, {"type", type}};
    if (offset != 0) a["byteOffset"] = offset;
    return a;
  }
  template <class T>
  static void bounds(json& a, const std::vector<T>& values, int components) {
    std::vector<T> lo(static_cast<std::size_t>(components), std::numeric_limits<T>::max());
    std::vector<T> hi(static_cast<std::size_t>(components), std::numeric_limits<T>::lowest());
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::size_t c = i % static_cast<std::size_t>(components);
      lo[c] = std::min(lo[c], values[i]);
      hi[c] = std::max(hi[c], values[i]);
    }
    a["min"] = lo;
    a["max"] = hi;
  }
  int push(json a) {
    accessors_.push_back(std::move(a));
    return static_cast<int>(accessors_.size()) - 1;
  }

  std::vector<View> views_;
  json accessors_ = json::array();
};

float metres(double cm) { return static_cast<float>(cm * kMPerCm); }

std::string base64(const std::string& in) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const auto n =
        static_cast<std::uint32_t>(static_cast<unsigned char>(in[i]) << 16 |
                                   static_cast<unsigned char>(in[i + 1]) << 8 | static_cast<unsigned char>(in[i + 2]));
    out += kAlphabet[n >> 18 & 63];
    out += kAlphabet[n >> 12 & 63];
    out += kAlphabet[n >> 6 & 63];
    out += kAlphabet[n & 63];
  }
  if (i < in.size()) {
    std::uint32_t n = static_cast<std::uint32_t>(static_cast<unsigned char>(in[i]) << 16);
    if (i + 1 < in.size()) n |= static_cast<std::uint32_t>(static_cast<unsigned char>(in[i + 1]) << 8);
    out += kAlphabet[n >> 18 & 63];
    out += kAlphabet[n >> 12 & 63];
    out += i + 1 < in.size() ? kAlphabet[n >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

void check_character(const GltfCharacter& c) {
  const std::string who = "character id " + std::to_string(c.id);
  if (c.clip == nullptr || c.clip->frame_count() == 0 || c.clip->joint_count() == 0)
    throw base::Error("glTF export: " + who + " has no motion");
  for (const auto& q : c.clip->rotations)
    if (!motion::is_finite(q)) throw base::Error("glTF export: " + who + " has a non-finite rotation");
  for (const auto& t : c.clip->translations)
    if (!motion::is_finite(t)) throw base::Error("glTF export: " + who + " has a non-finite translation");
}

// Global rest positions of the joints (cm): offsets summed down the hierarchy.
std::vector<Vec3> rest_positions(const motion::Skeleton& s) {
  std::vector<Vec3> p(static_cast<std::size_t>(s.joint_count()));
  for (int j = 0; j < s.joint_count(); ++j) {
    const int parent = s.joint(j).parent;
    p[j] = (parent >= 0 ? p[parent] : Vec3{}) + s.joint(j).offset;
  }
  return p;
}

// ------------------------------------------------------------ the body mesh

struct BodyMesh {
  std::vector<float> positions, normals, weights;  // m; unit; (1, 0, 0, 0) per vertex
  std::vector<std::uint32_t> joints;               // 4 per vertex: (the bone's joint, 0, 0, 0)
  std::vector<std::uint32_t> indices;              // triangles, counter-clockwise seen from outside
};

// A capsule of radius r (cm) around the segment a → b (bind space, cm):
// a ring of kSides vertices at a and at b and a tip r beyond each end,
// every vertex bound to `joint` alone.
void add_capsule(BodyMesh& m, const Vec3& a, const Vec3& b, double r, int joint) {
  const double length = motion::distance(a, b);
  const Vec3 u = length > 0 ? (b - a) * (1.0 / length) : Vec3{0, 1, 0};
  const Vec3 side = std::fabs(u.y) < 0.9 ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
  const Vec3 e1 = motion::cross(u, side) * (1.0 / motion::norm(motion::cross(u, side)));
  const Vec3 e2 = motion::cross(u, e1);  // e1 × e2 = u
  const auto base = static_cast<std::uint32_t>(m.positions.size() / 3);
  const auto vertex = [&](const Vec3& p, const Vec3& n) {
    m.positions.insert(m.positions.end(), {metres(p.x), metres(p.y), metres(p.z)});
    const double l = motion::norm(n);
    m.normals.insert(m.normals.end(),
                     {static_cast<float>(n.x / l), static_cast<float>(n.y / l), static_cast<float>(n.z / l)});
    m.joints.insert(m.joints.end(), {static_cast<std::uint32_t>(joint), 0, 0, 0});
    m.weights.insert(m.weights.end(), {1, 0, 0, 0});
  };
  for (const Vec3& centre : {a, b})
    for (int i = 0; i < kSides; ++i) {
      const double phi = 2 * std::numbers::pi * i / kSides;
      const Vec3 radial = e1 * std::cos(phi) + e2 * std::sin(phi);
      vertex(centre + radial * r, radial);
    }
  vertex(a - u * r, u * -1.0);
  vertex(b + u * r, u);
  const std::uint32_t ring_a = base, ring_b = base + kSides, tip_a = base + 2 * kSides, tip_b = tip_a + 1;
  for (std::uint32_t i = 0; i < kSides; ++i) {
    const std::uint32_t n = (i + 1) % kSides;
    m.indices.insert(m.indices.end(), {ring_a + i, ring_a + n, ring_b + n, ring_a + i, ring_b + n, ring_b + i,
                                       ring_b + i, ring_b + n, tip_b, ring_a + n, ring_a + i, tip_a});
  }
}

bool named_head(const std::string& name) {
  std::string lower;
  for (const char ch : name) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return lower.find("head") != std::string::npos;
}

// The stand-in body of a skeleton, in its rest pose (bind space, cm → m):
// a capsule around every bone from the pelvis outwards (a joint to each
// child joint and to each End Site; not the bones above the pelvis, such
// as a BVH root on the ground under it), bound to the bone's upper joint, and
// one at every joint that ends a chain without an End Site of length (a
// head for a joint named *head*, else a hand or toe), along its parent
// bone. With S the longest bone, a bone's radius is 0.2 S in the trunk
// (its upper joint above two or more chain ends: a humanoid's pelvis,
// spine and chest), else 15 % of its length within [0.05 S, 0.15 S]; bones
// shorter than 0.02 S are left out.
BodyMesh body_mesh(const motion::Skeleton& sk) {
  const int J = sk.joint_count();
  const std::vector<Vec3> rest = rest_positions(sk);
  const int pelvis = find_pelvis(sk);
  std::vector<bool> above(static_cast<std::size_t>(J), false);  // strict ancestors of the pelvis
  for (int j = sk.joint(pelvis).parent; j >= 0; j = sk.joint(j).parent) above[j] = true;
  std::vector<int> ends(static_cast<std::size_t>(J), 0);  // chain ends (joints without children) at or below
  std::vector<bool> leaf(static_cast<std::size_t>(J), true);
  for (int j = 1; j < J; ++j) leaf[sk.joint(j).parent] = false;
  for (int j = J - 1; j >= 0; --j) {
    if (leaf[j]) ends[j] += 1;
    if (j > 0) ends[sk.joint(j).parent] += ends[j];
  }
  struct Bone {
    int joint;
    Vec3 a, b;
  };
  std::vector<Bone> bones;
  std::vector<bool> has_end(static_cast<std::size_t>(J), false);
  double longest = 0;
  for (int j = 1; j < J; ++j)
    if (!above[sk.joint(j).parent]) longest = std::max(longest, motion::norm(sk.joint(j).offset));
  for (const auto& e : sk.end_sites())
    if (e.parent >= 0 && !above[e.parent]) longest = std::max(longest, motion::norm(e.offset));
  if (!(longest > 0)) longest = 10;  // a skeleton of one point: 10 cm blobs
  for (int j = 1; j < J; ++j) {
    const int p = sk.joint(j).parent;
    if (!above[p] && motion::norm(sk.joint(j).offset) >= 0.02 * longest) bones.push_back({p, rest[p], rest[j]});
  }
  for (const auto& e : sk.end_sites())
    if (e.parent >= 0 && !above[e.parent] && motion::norm(e.offset) >= 0.02 * longest) {
      bones.push_back({e.parent, rest[e.parent], rest[e.parent] + e.offset});
      has_end[e.parent] = true;
    }
  BodyMesh m;
  for (const Bone& b : bones) {
    const double length = motion::distance(b.a, b.b);
    const double r = ends[b.joint] >= 2 ? 0.2 * longest : std::clamp(0.15 * length, 0.05 * longest, 0.15 * longest);
    add_capsule(m, b.a, b.b, r, b.joint);
  }
  for (int j = 0; j < J; ++j) {
    if (!leaf[j] || has_end[j] || above[j]) continue;
    const int p = sk.joint(j).parent;
    const double up = p >= 0 ? motion::norm(sk.joint(j).offset) : 0;
    const Vec3 u = up > 0 ? sk.joint(j).offset * (1.0 / up) : Vec3{0, 1, 0};
    const bool head = named_head(sk.joint(j).name);
    const double r = (head ? 0.2 : 0.06) * longest;
    add_capsule(m, rest[j], rest[j] + u * (head ? 0.6 * r : 1.5 * r), r, j);
  }
  return m;
}

// Identity of a skeleton for sharing its mesh: joint names, parents and
// offsets, End Sites.
std::string skeleton_key(const motion::Skeleton& sk) {
  std::string key;
  const auto num = [&](double v) { key.append(reinterpret_cast<const char*>(&v), sizeof v); };
  for (const auto& j : sk.joints()) {
    key += j.name;
    key += '\0';
    num(j.parent);
    num(j.offset.x), num(j.offset.y), num(j.offset.z);
  }
  for (const auto& e : sk.end_sites()) num(e.parent), num(e.offset.x), num(e.offset.y), num(e.offset.z);
  return key;
}

// Adds the mesh of a skeleton; returns its index in `meshes`.
int add_mesh(const motion::Skeleton& sk, BufferBuilder& buffer, json& meshes) {
  const BodyMesh m = body_mesh(sk);
  const std::size_t vertices = m.positions.size() / 3;
  json attributes{
      {"POSITION", buffer.add_floats(buffer.view(kArrayBuffer), m.positions, 3, "VEC3", true)},
      {"NORMAL", buffer.add_floats(buffer.view(kArrayBuffer), m.normals, 3, "VEC3", false)},
      {"JOINTS_0", buffer.add_uints(buffer.view(kArrayBuffer), m.joints,
                                    sk.joint_count() <= 256 ? kUnsignedByte : kUnsignedShort, 4, "VEC4", false)},
      {"WEIGHTS_0", buffer.add_floats(buffer.view(kArrayBuffer), m.weights, 4, "VEC4", false)}};
  const int indices = buffer.add_uints(buffer.view(kElementArrayBuffer), m.indices,
                                       vertices <= 65535 ? kUnsignedShort : kUnsignedInt, 1, "SCALAR", false);
  meshes.push_back({{"name", "body_" + std::to_string(meshes.size())},
                    {"primitives", {{{"attributes", attributes}, {"indices", indices}, {"material", 0}}}}});
  return static_cast<int>(meshes.size()) - 1;
}

// ------------------------------------------------- the scene's axes in glTF

// Directions of travel of the root joint (joint 0) on the ground, per frame:
// the angle (radians, from +X toward +Z in the clip's space) of its ground
// tangent (frame k+1 − frame k−1, one-sided at the ends); where it stands
// still, the last direction before (the first one after); 0 when it never
// moves.
std::vector<double> travel_directions(const motion::Clip& clip) {
  const int F = clip.frame_count();
  std::vector<double> angle(static_cast<std::size_t>(F), 0);
  std::vector<bool> defined(static_cast<std::size_t>(F), false);
  int first = -1;
  for (int k = 0; k < F; ++k) {
    const Vec3 d = clip.translation(std::min(k + 1, F - 1), 0) - clip.translation(std::max(k - 1, 0), 0);
    if (std::hypot(d.x, d.z) > kStill) {
      angle[k] = std::atan2(d.z, d.x);
      defined[k] = true;
      if (first < 0) first = k;
    }
  }
  double last = first >= 0 ? angle[first] : 0;
  for (int k = 0; k < F; ++k) {
    if (defined[k])
      last = angle[k];
    else
      angle[k] = last;
  }
  return angle;
}

// A character's pose at frame k in glTF's axes (export_gltf.h): the root
// joint's translation (cm, the clip's ground (X, Z) → (X, −Z)) and
// rotation (turned about the vertical by twice its direction of travel θ,
// so that a body travelling at angle θ travels at −θ and is not mirrored).
struct RootPose {
  Vec3 translation;
  Quat rotation;
};
RootPose gltf_root(const motion::Clip& clip, int k, double theta) {
  const Vec3& t = clip.translation(k, 0);
  const Quat turn = motion::quat_from_axis_angle({0, 1, 0}, 2 * theta);
  return {{t.x, t.y, 0.0 - t.z}, motion::normalized(turn * clip.rotation(k, 0))};  // 0 − z: no −0
}

// ---------------------------------------------------------------- characters

struct Span {
  int first = 0, last = 0;  // scene frames at the animation's first and last key (one frame of margin)
  double fps = 30;
  float time(int frame) const { return static_cast<float>((frame - first) / fps); }
};

struct Document {
  BufferBuilder buffer;
  int ibm_view = 0, input_view = 0, output_view = 0;
  json nodes = json::array(), scene_nodes = json::array(), skins = json::array(), meshes = json::array(),
       samplers = json::array(), channels = json::array();
  std::map<std::string, int> mesh_of;  // skeleton_key → mesh
};

// The scale channel of a character's root node that hides it (scale 0,
// STEP) before its first frame and after its last: keys at the span's
// first frame (0), its first frame (1) and the frame after its last (0).
void add_visibility(const GltfCharacter& c, const Span& span, int node, Document& d) {
  const int begin = c.start_frame, end = c.start_frame + c.clip->frame_count() - 1;
  const std::vector<float> times{span.time(span.first), span.time(begin), span.time(end + 1)};
  const std::vector<float> scales{0, 0, 0, 1, 1, 1, 0, 0, 0};
  const int input = d.buffer.add_floats(d.input_view, times, 1, "SCALAR", true);
  d.samplers.push_back({{"input", input},
                        {"output", d.buffer.add_floats(d.output_view, scales, 3, "VEC3", false)},
                        {"interpolation", "STEP"}});
  d.channels.push_back(
      {{"sampler", static_cast<int>(d.samplers.size()) - 1}, {"target", {{"node", node}, {"path", "scale"}}}});
}

void add_character(const GltfCharacter& c, const Span& span, Document& d) {
  const motion::Clip& clip = *c.clip;
  const motion::Skeleton& sk = clip.skeleton;
  const int J = sk.joint_count(), F = clip.frame_count();
  const std::string name = "character_" + std::to_string(c.id), prefix = "c" + std::to_string(c.id) + "_";
  const std::vector<double> theta = travel_directions(clip);
  std::vector<RootPose> root(static_cast<std::size_t>(F));
  for (int k = 0; k < F; ++k) root[k] = gltf_root(clip, k, theta[k]);
  // The character's node stands on the ground under its first position
  // (where it shrinks to while hidden); the root joint moves relative to it.
  const Vec3 ground{root[0].translation.x, 0, root[0].translation.z};

  const int root_node = static_cast<int>(d.nodes.size());
  const int first_joint = root_node + 1;
  json character{{"name", name}, {"children", {first_joint}}};
  if (ground.x != 0 || ground.z != 0) character["translation"] = {metres(ground.x), 0.0f, metres(ground.z)};
  d.nodes.push_back(std::move(character));
  d.scene_nodes.push_back(root_node);
  add_visibility(c, span, root_node, d);

  std::vector<bool> moves(static_cast<std::size_t>(J), false);
  moves[0] = true;
  for (int j = 1; j < J; ++j)
    for (int k = 0; k < F && !moves[j]; ++k)
      moves[j] = motion::distance(clip.translation(k, j), sk.joint(j).offset) > kRestTolerance;
  // Joint nodes, posed as in the character's first frame.
  for (int j = 0; j < J; ++j) {
    json n{{"name", prefix + sk.joint(j).name}};
    const Vec3 t = j == 0 ? root[0].translation - ground : moves[j] ? clip.translation(0, j) : sk.joint(j).offset;
    const Quat q = j == 0 ? root[0].rotation : motion::normalized(clip.rotation(0, j));
    if (t.x != 0 || t.y != 0 || t.z != 0) n["translation"] = {metres(t.x), metres(t.y), metres(t.z)};
    if (q.x != 0 || q.y != 0 || q.z != 0)
      n["rotation"] = {static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z),
                       static_cast<float>(q.w)};
    json kids = json::array();
    for (const int k : sk.children(j)) kids.push_back(first_joint + k);
    if (!kids.empty()) n["children"] = kids;
    d.nodes.push_back(std::move(n));
  }

  // Skin: inverse bind matrices of the rest pose (pure translations), column-major.
  const std::vector<Vec3> rest = rest_positions(sk);
  std::vector<float> ibm;
  ibm.reserve(static_cast<std::size_t>(16 * J));
  json joints = json::array();
  for (int j = 0; j < J; ++j) {
    const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -metres(rest[j].x), -metres(rest[j].y), -metres(rest[j].z),
                         1};
    ibm.insert(ibm.end(), m, m + 16);
    joints.push_back(first_joint + j);
  }
  const int skin = static_cast<int>(d.skins.size());
  d.skins.push_back({{"name", name},
                     {"joints", joints},
                     {"skeleton", first_joint},
                     {"inverseBindMatrices", d.buffer.add_floats(d.ibm_view, ibm, 16, "MAT4", false)}});
  const std::string key = skeleton_key(sk);
  auto mesh = d.mesh_of.find(key);
  if (mesh == d.mesh_of.end()) mesh = d.mesh_of.emplace(key, add_mesh(sk, d.buffer, d.meshes)).first;
  d.scene_nodes.push_back(static_cast<int>(d.nodes.size()));
  d.nodes.push_back({{"name", name + "_body"}, {"mesh", mesh->second}, {"skin", skin}});

  std::vector<float> times(static_cast<std::size_t>(F));
  for (int k = 0; k < F; ++k) times[k] = span.time(c.start_frame + k);
  const int input = d.buffer.add_floats(d.input_view, times, 1, "SCALAR", true);
  auto channel = [&](int node, const char* path, int output) {
    d.samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
    d.channels.push_back(
        {{"sampler", static_cast<int>(d.samplers.size()) - 1}, {"target", {{"node", node}, {"path", path}}}});
  };
  std::vector<float> values;
  for (int j = 0; j < J; ++j) {
    if (moves[j]) {
      values.clear();
      for (int k = 0; k < F; ++k) {
        const Vec3 t = j == 0 ? root[k].translation - ground : clip.translation(k, j);
        values.insert(values.end(), {metres(t.x), metres(t.y), metres(t.z)});
      }
      channel(first_joint + j, "translation", d.buffer.add_floats(d.output_view, values, 3, "VEC3", false));
    }
    values.clear();
    Quat previous = j == 0 ? root[0].rotation : clip.rotation(0, j);
    for (int k = 0; k < F; ++k) {
      const Quat r = j == 0 ? root[k].rotation : motion::normalized(clip.rotation(k, j));
      const Quat q = motion::align_hemisphere(r, previous);
      previous = q;
      values.insert(values.end(), {static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z),
                                   static_cast<float>(q.w)});
    }
    channel(first_joint + j, "rotation", d.buffer.add_floats(d.output_view, values, 4, "VEC4", false));
  }
}

void append_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>(v >> (8 * i) & 0xff);
}

}  // namespace

std::string make_gltf(const std::vector<GltfCharacter>& characters, double fps, GltfContainer container) {
  if (!(fps > 0) || !std::isfinite(fps)) throw base::Error("glTF export: fps must be positive and finite");
  if (characters.empty()) throw base::Error("glTF export: no characters to export");
  int first_frame = std::numeric_limits<int>::max(), last_frame = std::numeric_limits<int>::min();
  for (const auto& c : characters) {
    check_character(c);
    first_frame = std::min(first_frame, c.start_frame);
    last_frame = std::max(last_frame, c.start_frame + c.clip->frame_count() - 1);
  }
  const Span span{first_frame - 1, last_frame + 1, fps};
  Document d;
  d.ibm_view = d.buffer.view();
  d.input_view = d.buffer.view();
  d.output_view = d.buffer.view();
  for (const auto& c : characters) add_character(c, span, d);

  json buffer_views;
  const std::string bytes = d.buffer.finish(buffer_views);
  json doc{{"asset", {{"version", "2.0"}, {"generator", "troupe crowd export"}}},
           {"scene", 0},
           {"scenes", {{{"name", "crowd"}, {"nodes", d.scene_nodes}}}},
           {"nodes", d.nodes},
           {"meshes", d.meshes},
           {"materials",
            {{{"name", "body"},
              {"pbrMetallicRoughness",
               {{"baseColorFactor", {0.7, 0.7, 0.72, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.8}}}}}},
           {"skins", d.skins},
           {"animations", {{{"name", "crowd"}, {"samplers", d.samplers}, {"channels", d.channels}}}},
           {"accessors", d.buffer.accessors()},
           {"bufferViews", buffer_views},
           {"extras", {{"fps", fps}, {"first_frame", span.first}, {"axes", "scene x = +X, scene y = -Z, up = +Y"}}}};
  if (container == GltfContainer::gltf) {
    doc["buffers"] = {{{"byteLength", bytes.size()}, {"uri", "data:application/octet-stream;base64," + base64(bytes)}}};
    return doc.dump() + "\n";
  }
  doc["buffers"] = {{{"byteLength", bytes.size()}}};
  std::string text = doc.dump();
  while (text.size() % 4 != 0) text += ' ';
  const std::size_t bin = (bytes.size() + 3) / 4 * 4;
  std::string out;
  out.reserve(28 + text.size() + bin);
  append_u32(out, 0x46546C67u);  // "glTF"
  append_u32(out, 2);
  append_u32(out, static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin));
  append_u32(out, static_cast<std::uint32_t>(text.size()));
  append_u32(out, 0x4E4F534Au);  // "JSON"
  out += text;
  append_u32(out, static_cast<std::uint32_t>(bin));
  append_u32(out, 0x004E4942u);  // "BIN\0"
  out += bytes;
  out.resize(out.size() + (bin - bytes.size()), '\0');
  return out;
}

GltfContainer gltf_container_for(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (ext == ".gltf") return GltfContainer::gltf;
  if (ext == ".glb") return GltfContainer::glb;
  throw base::Error("glTF export: " + path + ": expected a .gltf or .glb file name");
}

void save_gltf(const std::vector<GltfCharacter>& characters, double fps, const std::string& path) {
  const GltfContainer container = gltf_container_for(path);
  base::write_file_atomic(path, make_gltf(characters, fps, container));
}

}  // namespace troupe::crowd
