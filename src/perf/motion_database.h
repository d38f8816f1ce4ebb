// The motion database (thesis §3.4.1): for every frame of the recorded
// clips, the k-NN query features of the sensor sites, the local model's input
// x and output y, and a k-NN index over the queries. Built offline by
// build_database(), saved in one binary file, loaded fast and checked.
//
// File: "TROUPEDB", format version, a byte-order mark, payload size and a
// 64-bit checksum of the payload; the payload is tagged sections (metadata
// JSON, the skeleton with the calibration pose as a one-frame BVH, the float
// arrays, the index). load_database() refuses a file whose magic, version,
// size, checksum or sections are off, naming what is wrong.
//
// Version 2 (layouts without a pelvis sensor): the metadata names the
// pelvis joint and the output width, and the output of such layouts carries
// the pelvis position (pose_to_output). Version 1 files are refused with a
// request to rebuild.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "motion/clip.h"
#include "perf/features.h"
#include "perf/knn_index.h"
#include "perf/sensor_layout.h"

namespace troupe::perf {

inline constexpr std::uint32_t kDatabaseVersion = 2;

struct DatabaseClip {
  std::string name;   // file name (with "(mirrored)" for mirrored copies)
  std::int64_t first = 0;  // first database frame
  std::int64_t count = 0;
  bool mirrored = false;
};

struct MotionDatabase {
  motion::Skeleton skeleton;
  motion::Pose calibration_pose;  // the T-pose performers hold to calibrate
  SensorLayout layout;
  std::vector<int> site_joints;   // #n joint index of each sensor site
  int pelvis = -1;                // the skeleton's pelvis joint (pelvis_joint())
  int pelvis_site = -1;           // the site riding on it, −1 when none does (then y carries its position)
  FeatureSpace space;
  double frame_time = 1.0 / 30;
  std::vector<DatabaseClip> clips;
  std::int64_t frames = 0;        // #N
  std::vector<float> queries;     // #N × space.query_dim()
  std::vector<float> inputs;      // #N × 7n
  std::vector<float> outputs;     // #N × output_dim(): see pose_to_output()
  KnnBackend knn_backend = KnnBackend::scan;  // the metadata's "knn_backend": to_string()
  std::unique_ptr<KnnIndex> index;

  bool has_pelvis_sensor() const { return pelvis_site >= 0; }
  // 4J rotations, + 3 for the pelvis position when no sensor rides on it.
  int output_dim() const { return 4 * skeleton.joint_count() + (has_pelvis_sensor() ? 0 : 3); }
  const float* query(std::int64_t i) const { return queries.data() + i * space.query_dim(); }
  const float* input(std::int64_t i) const { return inputs.data() + i * space.input_dim(); }
  const float* output(std::int64_t i) const { return outputs.data() + i * output_dim(); }
};

struct DatabaseBuildOptions {
  FeatureWeights weights;
  bool mirror = false;                // also add every clip mirrored left/right
  std::optional<KnnBackend> knn_backend;  // none: default_knn_backend()
  // The calibration pose: frame 0 of this clip with the arms of the sensor
  // sites stretched out sideways (a T-pose, see t_pose.h).
  int calibration_clip = 0;
  // Called after each clip with (clips done, clips total).
  std::function<void(int, int)> progress;
};

// Builds from BVH files that share one skeleton. Throws base::Error (a
// file that does not parse, another skeleton, a layout joint missing).
MotionDatabase build_database(const std::vector<std::string>& bvh_files, const SensorLayout& layout,
                              const DatabaseBuildOptions& options);
// The same from clips already in memory (names for the clip table).
MotionDatabase build_database(const std::vector<motion::Clip>& clips, const std::vector<std::string>& names,
                              const SensorLayout& layout, const DatabaseBuildOptions& options);

void save_database(const MotionDatabase& db, const std::string& path);  // atomic
// Throws base::ParseError(path, 0, what is wrong) for a damaged file.
MotionDatabase load_database(const std::string& path);

// The model output y of a pose, 4J (+ 3) floats:
//   y[4j .. 4j+3]  per joint j a unit quaternion (w ≥ 0): its local rotation,
//                  except for the pelvis joint, whose entry is its global
//                  rotation in the body frame of `anchor_joint` (the joint of
//                  the layout's first site), so y does not depend on where
//                  the performer stands or faces;
//   y[4J .. 4J+2]  only with `pelvis_position`: the pelvis joint's position
//                  in that body frame, cm × position_scale (metres with the
//                  database's 0.01) — for layouts without a pelvis sensor.
// `globals` are the pose's #J global transforms.
void pose_to_output(const motion::Skeleton& skeleton, int pelvis_joint, int anchor_joint, bool pelvis_position,
                    double position_scale, const motion::PoseRef& pose, const std::vector<motion::Transform>& globals,
                    float* y);

// The global transforms of the sensor sites of one pose (#n).
void site_transforms(const std::vector<int>& site_joints, const std::vector<motion::Transform>& globals,
                     motion::Transform* out);

}  // namespace troupe::perf
