// The crowd scene (thesis ch. 4, docs/crowd.md): characters, each a motion
// clip placed in the world by its motion path and time track, the
// interactions that tie characters together in space and time, and the
// obstacles they must avoid.
//
// Units: metres on the ground plane (x, y), seconds, scene frames at `fps`.
// Indices: a character's path point i is its frame start_frame + i.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "base/error.h"
#include "base/vec2.h"

namespace troupe::crowd {

using base::Vec2;  // metres on the ground plane (base/vec2.h)

// One path point: character index (into Scene::characters) and point index
// on its path (its frame start_frame + index).
struct PointRef {
  int character = 0;
  int index = 0;
  friend bool operator==(const PointRef&, const PointRef&) = default;
};

struct Character {
  long id = 0;                    // the source's id (pedestrian id); unique in a scene
  int start_frame = 0;            // scene frame of path[0]
  std::vector<Vec2> path;         // motion path P: root position on the ground per frame, metres (#F ≥ 2)
  std::vector<double> time;       // time track T: reference time of each path point, seconds (#F, increasing)
  std::string clip;               // the locomotion clip it plays (mocap path relative to the data folder; may be empty)
  double heading_offset_deg = 0;  // the clip's facing relative to the path tangent, degrees
  double clip_phase_s = 0;        // added to the clip time it plays at (full_body.h), seconds: its phase in the loop
  friend bool operator==(const Character&, const Character&) = default;
};

// Eq. 4.1, both ways: p^a_i = p^b_j + c_x·t^b_j + c_y·R90·t^b_j and
// p^b_j = p^a_i + d_x·t^a_i + d_y·R90·t^a_i, with t^α_k = p^α_{k+1} − p^α_{k−1}
// (one-sided at the path ends) and R90 the rotation by +90°.
struct SpatialInteraction {
  int a = 0, i = 0;  // character index, path point index
  int b = 0, j = 0;
  double cx = 0, cy = 0, dx = 0, dy = 0;
  friend bool operator==(const SpatialInteraction&, const SpatialInteraction&) = default;
};

// Eq. 4.2: t^a_i = t^b_j + g (seconds).
struct TemporalInteraction {
  int a = 0, i = 0;
  int b = 0, j = 0;
  double g = 0;
  friend bool operator==(const TemporalInteraction&, const TemporalInteraction&) = default;
};

struct Obstacle {
  std::vector<Vec2> polygon;  // ≥ 3 vertices, metres, either orientation, implicitly closed
  friend bool operator==(const Obstacle&, const Obstacle&) = default;
};

// A region where characters change how they move (the thesis's Racing
// Track: runners slow down and walk under a low ceiling). Its time warp is
// applied to the time tracks when it is made (the edit op slow_region); the
// full-body synthesis blends to a clip of `gait` inside it, easing over
// `ramp` metres outside.
struct Region {
  std::vector<Vec2> polygon;  // ≥ 3 vertices, metres
  double speed_factor = 1;    // (0, 1]: the speed the time warp left there, × the character's
  double ramp = 1;            // metres (≥ 0)
  std::string gait;           // a locomotion gait ("walk", "run", …; the clip file's content); "" = keep the clip
  friend bool operator==(const Region&, const Region&) = default;
};

// A cage as kept in the scene: its boundary polygon only (the enclosed
// points, the triangulation and the coordinates are derived from it, see
// cage.h). A space cage lives on the ground plane (metres); a time cage in
// the time-track plane: x = reference time (seconds), y = the track's row
// (Scene::track_row: 0, 1, 2, … in the order the tracks are listed).
enum class CageDomain { space, time };

struct CageShape {
  CageDomain domain = CageDomain::space;
  std::vector<Vec2> boundary;  // ≥ 3 vertices, counter-clockwise, simple polygon
  friend bool operator==(const CageShape&, const CageShape&) = default;
};

inline constexpr int kSceneVersion = 1;

// Bounds of a valid scene (validate). Far beyond any real crowd, near enough
// that frame arithmetic stays in int and work proportional to a frame span
// (collision resolution, exports) ends in seconds.
inline constexpr int kMaxStartFrame = 10'000'000;  // |start_frame|, frames
inline constexpr double kMaxSceneFps = 1000;       // fps
inline constexpr double kMaxSceneExtent = 1e9;     // |coordinate|, metres; |time|, seconds

struct Scene {
  double fps = 30;     // scene frames per second
  std::string source;  // where it came from (e.g. "ucy/students03/obsmat.txt"), informational
  std::vector<Character> characters;
  std::vector<SpatialInteraction> spatial;
  std::vector<TemporalInteraction> temporal;
  std::vector<Obstacle> obstacles;
  std::vector<Region> regions;
  std::vector<CageShape> cages;
  // The order the time tracks are listed in (character indices, a
  // permutation of 0..#characters−1); empty = by character index.
  std::vector<int> track_order;
  friend bool operator==(const Scene&, const Scene&) = default;

  long long path_points() const;  // Σ path sizes
  // Row of character c's time track in the time-track plane (its position
  // in track_order; c itself when track_order is empty). O(#characters).
  int track_row(int c) const;
};

// The tangent t^α_k of eq. 4.1 (p_{k+1} − p_{k−1}; one-sided at the ends:
// p_1 − p_0 and p_{F−1} − p_{F−2}; zero for a path of one point). Throws
// base::Error when k is not a point of the path.
Vec2 path_tangent(const Character& c, int k);

// The interaction (eq. 4.1 both ways) that ties point i of character a and
// point j of character b where they are now: c and d solved from the
// positions and tangents. False (and `out` untouched) when a tangent is
// shorter than 1e-6 m (a character standing still has no frame to express
// the offset in). Indices must be valid.
bool exact_spatial_interaction(const Scene& scene, int a, int i, int b, int j, SpatialInteraction& out);

// Eq. 4.1's residual of an interaction in the scene: the larger of
// ‖p^a_i − (p^b_j + c_x·t + c_y·R90·t)‖ and the d form, metres.
double spatial_residual(const Scene& scene, const SpatialInteraction& it);

// The largest spatial_residual over the scene's interactions (0 for none).
double max_spatial_residual(const Scene& scene);

// The largest change, from `before` to `after`, of the distance between
// the two points of a spatial interaction, metres (0 for none). The scenes
// must have the same characters, path lengths and interactions.
double max_partner_distance_change(const Scene& before, const Scene& after);

// What validate() throws: a base::Error whose message names the problem
// ("character 3 (id 17): time track not strictly increasing at point 12
// (4.2 s after 4.2 s)"), and where() the JSON location of it in the scene
// format (scene_json.h), e.g. "characters[3].time[12]", which load_scene
// turns into a line of the file.
class SceneError : public base::Error {
 public:
  SceneError(const std::string& what, std::string where) : base::Error(what), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

// Throws SceneError naming the first problem: fps not positive and
// finite or above kMaxSceneFps, a start_frame beyond ±kMaxStartFrame, a
// character with fewer than 2 path points, a time track of
// another length or not strictly increasing, a coordinate or time that is
// not finite or beyond ±kMaxSceneExtent, a non-finite heading offset, a clip phase
// that is not finite or beyond ±kMaxSceneExtent, a duplicate id, an interaction naming a
// character or path point that does not exist (or a character with
// itself) or with a non-finite coefficient, an obstacle with fewer than 3
// vertices or a non-finite vertex, a cage with fewer than 3 vertices, a
// non-finite vertex or a zero area, a track order that is not a
// permutation of the characters.
void validate(const Scene& scene);

}  // namespace troupe::crowd
