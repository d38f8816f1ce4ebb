#include "crowd/export_gltf.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/file_io.h"
#include "motion/quat.h"

namespace troupe::crowd {

using nlohmann::json;

namespace {

constexpr double kMPerCm = 0.01;
constexpr double kRestTolerance =
    1e-3;  // cm: a translation this close to the rest offset is the rest offset (mocap keeps ~1e-5 cm noise there)
constexpr int kFloat = 5126;  // glTF componentType FLOAT

// The float32 buffer and the accessors into it.
class BufferBuilder {
 public:
  // Appends `values` as one accessor of `type` ("SCALAR", "VEC3", ...);
  // returns its index.
  int add(const std::vector<float>& values, int components, const char* type, bool with_bounds) {
    const std::size_t offset = bytes_.size();
    bytes_.resize(offset + values.size() * sizeof(float));
    std::memcpy(bytes_.data() + offset, values.data(), values.size() * sizeof(float));
    json a{{"bufferView", 0},
           {"byteOffset", offset},
           {"componentType", kFloat},
           {"count", values.size() / static_cast<std::size_t>(components)},
           {"type", type}};
    if (with_bounds) {
      std::vector<float> lo(components, std::numeric_limits<float>::infinity());
      std::vector<float> hi(components, -std::numeric_limits<float>::infinity());
      for (std::size_t i = 0; i < values.size(); ++i) {
        const std::size_t c = i % static_cast<std::size_t>(components);
        lo[c] = std::min(lo[c], values[i]);
        hi[c] = std::max(hi[c], values[i]);
      }
      a["min"] = lo;
      a["max"] = hi;
    }
    accessors_.push_back(std::move(a));
    return static_cast<int>(accessors_.size()) - 1;
  }
  const std::string& bytes() const { return bytes_; }
  json& accessors() { return accessors_; }

 private:
  std::string bytes_;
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
std::vector<motion::Vec3> rest_positions(const motion::Skeleton& s) {
  std::vector<motion::Vec3> p(static_cast<std::size_t>(s.joint_count()));
  for (int j = 0; j < s.joint_count(); ++j) {
    const int parent = s.joint(j).parent;
    p[j] = (parent >= 0 ? p[parent] : motion::Vec3{}) + s.joint(j).offset;
  }
  return p;
}

// Adds one character's nodes, skin, samplers and channels.
// The scale channel of a character's root node that hides it (scale 0,
// STEP) before its first frame and after its last, when another exported
// character is in the scene then; frames [first_frame, last_frame] span the export.
void add_visibility(const GltfCharacter& c, double fps, int first_frame, int last_frame, int node,
                    BufferBuilder& buffer, json& samplers, json& channels) {
  const int begin = c.start_frame, end = c.start_frame + c.clip->frame_count() - 1;
  if (begin == first_frame && end == last_frame) return;
  std::vector<float> times, scales;
  const auto key = [&](int frame, float scale) {
    times.push_back(static_cast<float>((frame - first_frame) / fps));
    scales.insert(scales.end(), {scale, scale, scale});
  };
  if (begin > first_frame) key(first_frame, 0);
  key(begin, 1);
  if (end < last_frame) key(end + 1, 0);
  const int input = buffer.add(times, 1, "SCALAR", true);
  samplers.push_back({{"input", input}, {"output", buffer.add(scales, 3, "VEC3", false)}, {"interpolation", "STEP"}});
  channels.push_back(
      {{"sampler", static_cast<int>(samplers.size()) - 1}, {"target", {{"node", node}, {"path", "scale"}}}});
}

void add_character(const GltfCharacter& c, double fps, int first_frame, int last_frame, BufferBuilder& buffer,
                   json& nodes, json& scene_nodes, json& skins, json& samplers, json& channels) {
  const motion::Clip& clip = *c.clip;
  const motion::Skeleton& sk = clip.skeleton;
  const int J = sk.joint_count(), F = clip.frame_count();
  const std::string prefix = "c" + std::to_string(c.id) + "_";
  const int root_node = static_cast<int>(nodes.size());
  const int first_joint = root_node + 1;
  nodes.push_back({{"name", "character_" + std::to_string(c.id)}, {"children", {first_joint}}});
  scene_nodes.push_back(root_node);
  add_visibility(c, fps, first_frame, last_frame, root_node, buffer, samplers, channels);
  for (int j = 0; j < J; ++j) {
    json n{{"name", prefix + sk.joint(j).name}};
    const motion::Vec3& o = sk.joint(j).offset;
    if (o.x != 0 || o.y != 0 || o.z != 0) n["translation"] = {metres(o.x), metres(o.y), metres(o.z)};
    json kids = json::array();
    for (const int k : sk.children(j)) kids.push_back(first_joint + k);
    if (!kids.empty()) n["children"] = kids;
    nodes.push_back(std::move(n));
  }

  // Skin: inverse bind matrices of the rest pose (pure translations), column-major.
  const std::vector<motion::Vec3> rest = rest_positions(sk);
  std::vector<float> ibm;
  ibm.reserve(static_cast<std::size_t>(16 * J));
  json joints = json::array();
  for (int j = 0; j < J; ++j) {
    const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -metres(rest[j].x), -metres(rest[j].y), -metres(rest[j].z),
                         1};
    ibm.insert(ibm.end(), m, m + 16);
    joints.push_back(first_joint + j);
  }
  skins.push_back({{"name", "character_" + std::to_string(c.id)},
                   {"joints", joints},
                   {"skeleton", first_joint},
                   {"inverseBindMatrices", buffer.add(ibm, 16, "MAT4", false)}});

  std::vector<float> times(static_cast<std::size_t>(F));
  for (int k = 0; k < F; ++k) times[k] = static_cast<float>((c.start_frame + k - first_frame) / fps);
  const int input = buffer.add(times, 1, "SCALAR", true);
  auto channel = [&](int node, const char* path, int output) {
    samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
    channels.push_back(
        {{"sampler", static_cast<int>(samplers.size()) - 1}, {"target", {{"node", node}, {"path", path}}}});
  };
  std::vector<float> values;
  for (int j = 0; j < J; ++j) {
    bool moves = false;
    for (int k = 0; k < F && !moves; ++k)
      moves = motion::distance(clip.translation(k, j), sk.joint(j).offset) > kRestTolerance;
    if (moves) {
      values.clear();
      for (int k = 0; k < F; ++k) {
        const motion::Vec3& t = clip.translation(k, j);
        values.insert(values.end(), {metres(t.x), metres(t.y), metres(t.z)});
      }
      channel(first_joint + j, "translation", buffer.add(values, 3, "VEC3", false));
    }
    values.clear();
    motion::Quat previous = clip.rotation(0, j);
    for (int k = 0; k < F; ++k) {
      const motion::Quat q = motion::align_hemisphere(motion::normalized(clip.rotation(k, j)), previous);
      previous = q;
      values.insert(values.end(), {static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z),
                                   static_cast<float>(q.w)});
    }
    channel(first_joint + j, "rotation", buffer.add(values, 4, "VEC4", false));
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
  BufferBuilder buffer;
  json nodes = json::array(), scene_nodes = json::array(), skins = json::array(), samplers = json::array(),
       channels = json::array();
  for (const auto& c : characters)
    add_character(c, fps, first_frame, last_frame, buffer, nodes, scene_nodes, skins, samplers, channels);

  const std::size_t length = buffer.bytes().size();
  json doc{{"asset", {{"version", "2.0"}, {"generator", "troupe crowd export"}}},
           {"scene", 0},
           {"scenes", {{{"name", "crowd"}, {"nodes", scene_nodes}}}},
           {"nodes", nodes},
           {"skins", skins},
           {"animations", {{{"name", "crowd"}, {"samplers", samplers}, {"channels", channels}}}},
           {"accessors", buffer.accessors()},
           {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", length}}}},
           {"extras", {{"fps", fps}, {"first_frame", first_frame}}}};
  if (container == GltfContainer::gltf) {
    doc["buffers"] = {
        {{"byteLength", length}, {"uri", "data:application/octet-stream;base64," + base64(buffer.bytes())}}};
    return doc.dump() + "\n";
  }
  doc["buffers"] = {{{"byteLength", length}}};
  std::string text = doc.dump();
  while (text.size() % 4 != 0) text += ' ';
  std::string bin = buffer.bytes();
  while (bin.size() % 4 != 0) bin += '\0';
  std::string out;
  out.reserve(28 + text.size() + bin.size());
  append_u32(out, 0x46546C67u);  // "glTF"
  append_u32(out, 2);
  append_u32(out, static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  append_u32(out, static_cast<std::uint32_t>(text.size()));
  append_u32(out, 0x4E4F534Au);  // "JSON"
  out += text;
  append_u32(out, static_cast<std::uint32_t>(bin.size()));
  append_u32(out, 0x004E4942u);  // "BIN\0"
  out += bin;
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
