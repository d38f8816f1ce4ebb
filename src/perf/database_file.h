// Private to motion_database.cpp (reading) and database_build.cpp (writing):
// the constants of the motion database file (layout in motion_database.h).
//
// Header, kHeaderSize bytes: kMagic (8), the format version (uint32), the
// byte-order mark (uint32), the payload's size (uint64) and its checksum64
// (uint64). Payload: sections, each a tag (uint32), a size (uint64) and
// that many bytes.
#pragma once

#include <cstddef>
#include <cstdint>

namespace troupe::perf::detail {

inline constexpr char kDatabaseMagic[8] = {'T', 'R', 'O', 'U', 'P', 'E', 'D', 'B'};
inline constexpr std::uint32_t kByteOrderMark = 0x01020304;
inline constexpr std::size_t kDatabaseHeaderSize = 8 + 4 + 4 + 8 + 8;

enum Section : std::uint32_t {
  kMeta = 0x4154454d,      // "META": the metadata JSON
  kSkeleton = 0x4c454b53,  // "SKEL": the skeleton with the calibration pose, a one-frame BVH
  kQueries = 0x59525551,   // "QURY": #N × query_dim floats
  kInputs = 0x54504e49,    // "INPT": #N × input_dim floats
  kOutputs = 0x5054554f,   // "OUTP": #N × output_dim floats
  kIndex = 0x494e4e4b,     // "KNNI": the k-NN index's own data (KnnIndex::serialize)
};

}  // namespace troupe::perf::detail
