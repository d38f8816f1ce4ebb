// Edit operations (docs/crowd.md "Edit scripts"): every
// editing action on a scene as a plain value, read from and written to
// JSON. A script is
//   {"format": "troupe-ops", "version": 1, "ops": [{"op": "make_cage", …}, …]}
// (a bare array of ops is accepted too). Characters are named by their id,
// cages by their index in Scene::cages, path points by (character id,
// point index). Units: metres, seconds.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "crowd/generate.h"
#include "crowd/group_clip.h"
#include "crowd/scene.h"
#include "crowd/track_order.h"

namespace troupe::crowd {

// A handle or pin: a cage boundary vertex, or a path point. `value` is
// where it goes ("to", absolute) or how far ("by", relative to where it
// is); time handles use value.x (seconds).
struct HandleSpec {
  int vertex = -1;     // ≥ 0: a boundary vertex of the cage
  long character = 0;  // otherwise a path point: character id …
  int index = -1;      // … and point index
  bool relative = false;
  Vec2 value;
  bool is_vertex() const { return vertex >= 0; }
  friend bool operator==(const HandleSpec&, const HandleSpec&) = default;
};

struct MakeCageOp {  // lasso → concave hull with a margin → cage
  CageDomain domain = CageDomain::space;
  std::vector<Vec2> lasso;             // a polygon in the cage's plane, or empty to select by characters:
  std::vector<long> characters;        // all points of these characters (ids) …
  int frame_from = -1, frame_to = -1;  // … within these scene frames (inclusive; −1 = open)
  double margin = 1.0;                 // metres (space) or seconds (time)
  int max_vertices = 40;
  friend bool operator==(const MakeCageOp&, const MakeCageOp&) = default;
};
struct DeleteCageOp {
  int cage = 0;
  friend bool operator==(const DeleteCageOp&, const DeleteCageOp&) = default;
};
struct DragOp {  // a whole drag gesture: press, `steps` mouse moves, release (+ snapback)
  int cage = 0;
  std::vector<HandleSpec> handles;
  int steps = 10;
  bool release = true;  // false: keep the drag open for a later "release"
  friend bool operator==(const DragOp&, const DragOp&) = default;
};
struct TimeDragOp {  // the same on a time cage; values in seconds (value.x)
  int cage = 0;
  std::vector<HandleSpec> handles;
  int steps = 10;
  bool release = true;
  friend bool operator==(const TimeDragOp&, const TimeDragOp&) = default;
};
struct PinOp {
  int cage = 0;
  HandleSpec at;
  friend bool operator==(const PinOp&, const PinOp&) = default;
};
struct UnpinOp {
  int cage = 0;
  friend bool operator==(const UnpinOp&, const UnpinOp&) = default;
};
// One mouse move of an open drag (a drag or time_drag with "release":
// false): the dragged handles' new targets, absolute, in the order the
// drag listed them ([x, y] metres; a time drag uses x, seconds). An
// interactive editor records a gesture as the opening drag, one move per
// mouse move and a release, so replaying it repeats the same solves.
struct MoveOp {
  std::vector<Vec2> to;
  friend bool operator==(const MoveOp&, const MoveOp&) = default;
};
struct ReleaseOp {
  friend bool operator==(const ReleaseOp&, const ReleaseOp&) = default;
};
struct CutOp {
  int cage = 0;
  std::vector<Vec2> polyline;
  friend bool operator==(const CutOp&, const CutOp&) = default;
};
struct MergeOp {
  int a = 0, b = 1;
  double margin = 1.0;
  int max_vertices = 40;
  friend bool operator==(const MergeOp&, const MergeOp&) = default;
};
struct AppendOp {
  int cage = 0;
  std::vector<Vec2> lasso;
  double margin = 1.0;
  int max_vertices = 40;
  friend bool operator==(const AppendOp&, const AppendOp&) = default;
};
struct CropOp {
  int cage = 0;
  std::vector<Vec2> lasso;
  double margin = 1.0;
  int max_vertices = 40;
  friend bool operator==(const CropOp&, const CropOp&) = default;
};
struct ConvertOp {
  int cage = 0;
  CageDomain to = CageDomain::time;
  double margin = 0.5;
  int max_vertices = 40;
  friend bool operator==(const ConvertOp&, const ConvertOp&) = default;
};
struct SortTracksOp {
  TrackSort by = TrackSort::index;
  Vec2 axis{1, 0};
  friend bool operator==(const SortTracksOp&, const SortTracksOp&) = default;
};
struct MoveTrackOp {   // puts a character's time track at a row of the track order (the others keep theirs in order)
  long character = 0;  // id
  int row = 0;         // 0 … #characters − 1
  friend bool operator==(const MoveTrackOp&, const MoveTrackOp&) = default;
};
struct ResolveCollisionsOp {
  double radius = 0.5;  // metres
  friend bool operator==(const ResolveCollisionsOp&, const ResolveCollisionsOp&) = default;
};
// Clip operations (group_clip.h, cage_transform.h, stitch.h). The
// clipboard belongs to the session: "copy" fills it and changes no scene
// (undo does not undo a copy); "paste" and "duplicate_with_variation" add
// its characters with new ids and, with "cage", a space cage around them
// (the last cage), ready to drag or transform.
struct CopyOp {
  int cage = 0;
  std::vector<long> characters;  // non-empty: these characters whole (by id) instead of a cage's contents
  friend bool operator==(const CopyOp&, const CopyOp&) = default;
};
struct PasteOp {
  GroupTransform transform;
  bool cage = true;
  long first_id = 0;  // ≤ 0: one past the scene's largest id
  friend bool operator==(const PasteOp&, const PasteOp&) = default;
};
struct DuplicateWithVariationOp {
  GroupTransform transform;
  GroupVariation variation;
  bool cage = true;
  long first_id = 0;
  friend bool operator==(const DuplicateWithVariationOp&, const DuplicateWithVariationOp&) = default;
};
struct TransformOp {  // a cage's contents moved in space and/or time as a whole
  int cage = 0;
  GroupTransform transform;
  friend bool operator==(const TransformOp&, const TransformOp&) = default;
};
struct StitchOp {  // the paths ending in cage `from` walk on as those starting in cage `to`
  int from = 0, to = 1;
  double gap = 1.0;  // seconds
  friend bool operator==(const StitchOp&, const StitchOp&) = default;
};
// Building a scene from nothing (the thesis's Small Town): a generated
// group clip (generate.h) added like a paste, and an obstacle.
struct GenerateOp {
  GeneratedKind kind = GeneratedKind::walk_straight;
  std::uint64_t seed = 1;
  GroupTransform transform;
  bool cage = true;
  long first_id = 0;
  friend bool operator==(const GenerateOp&, const GenerateOp&) = default;
};
// The Racing Track's ops (track_fit.h). "fit": every boundary vertex of a
// space cage dragged to where it lies relative to a straight axis carried
// along a curve (a drag of the spatial editor, snapback on release).
struct FitOp {
  int cage = 0;
  std::array<Vec2, 2> axis{};  // from, to: the straight line the cage's contents run along
  std::vector<Vec2> curve;     // ≥ 2 points: where that line goes
  int steps = 10;
  friend bool operator==(const FitOp&, const FitOp&) = default;
};
// "slow_region": who walks through the polygon slows to speed_factor of
// their speed there (their time track stretched), easing over ramp metres;
// the region is kept in the scene, and with a gait the full body changes
// to a clip of it there.
struct SlowRegionOp {
  std::vector<Vec2> polygon;
  double speed_factor = 0.5;
  double ramp = 1.0;  // metres
  std::string gait;   // the gait the full body changes to there ("" : keep the clip); kept in Scene::regions
  friend bool operator==(const SlowRegionOp&, const SlowRegionOp&) = default;
};
struct UntieOp {  // the interactions between what the cage encloses and the rest removed
  int cage = 0;
  friend bool operator==(const UntieOp&, const UntieOp&) = default;
};
struct AddObstacleOp {
  std::vector<Vec2> polygon;  // ≥ 3 vertices, metres
  friend bool operator==(const AddObstacleOp&, const AddObstacleOp&) = default;
};
struct UndoOp {
  friend bool operator==(const UndoOp&, const UndoOp&) = default;
};
struct RedoOp {
  friend bool operator==(const RedoOp&, const RedoOp&) = default;
};

using EditOp = std::variant<MakeCageOp, DeleteCageOp, DragOp, TimeDragOp, PinOp, UnpinOp, MoveOp, ReleaseOp, CutOp,
                            MergeOp, AppendOp, CropOp, ConvertOp, SortTracksOp, MoveTrackOp, ResolveCollisionsOp,
                            CopyOp, PasteOp, DuplicateWithVariationOp, TransformOp, StitchOp, GenerateOp, AddObstacleOp,
                            UntieOp, FitOp, SlowRegionOp, UndoOp, RedoOp>;

// The op's name in the format ("make_cage", "drag", …).
std::string op_name(const EditOp& op);

struct ScriptOp {
  EditOp op;
  long line = 0;  // where it starts in the script (0 when built in code)
};

// Bounds of a script's values (docs/crowd.md, "Edit scripts"): far beyond
// any edit made by hand, near enough that an op ends in seconds.
inline constexpr int kMaxDragSteps = 10'000;              // drag, time_drag: steps
inline constexpr int kMaxCageVertices = 1'000;            // max_vertices
inline constexpr double kMaxMargin = 100;                 // margin, metres or seconds
inline constexpr double kMaxCollisionRadius = 10;         // resolve_collisions: radius, metres
inline constexpr int kMaxScriptFrame = 20'000'000;        // make_cage: |frames| (scene frames)
inline constexpr long long kMaxScenePoints = 20'000'000;  // paste, generate: path points in the scene after it
inline constexpr double kMaxScale = 100;                  // transform, paste: scale and time_scale in [1/100, 100]
inline constexpr double kMaxAngle = 1e6;                  // |rotation_deg|

// Parses a script; throws base::ParseError naming the file, the line and
// the op ("ops[3]: drag: \"steps\" must be a whole number ≥ 1, got 0").
// Unknown ops and unknown keys are errors.
std::vector<ScriptOp> parse_ops(std::string_view text, const std::string& name);
std::vector<ScriptOp> load_ops(const std::string& path);

// A script of these ops (one op per line), which parse_ops reads back to
// the same ops bit for bit.
std::string ops_to_json(const std::vector<EditOp>& ops);

}  // namespace troupe::crowd
