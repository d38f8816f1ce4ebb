// Trajectory import (crowd/import.h): ETH/UCY obsmat, frame id x y text and
// CSV with or without a header, told apart by the content, parsed and
// resampled into a scene; the same bytes as a groups file and as a
// homography too, the homography mapping a few pixel positions.
#include "crowd/homography.h"
#include "crowd/import.h"
#include "crowd/obsmat.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = troupe::fuzz::as_text(data, size);
  troupe::fuzz::run([&] { troupe::crowd::parse_groups(text, "fuzz_groups.txt"); });
  troupe::fuzz::run([&] {
    const auto H = troupe::crowd::parse_homography(text, "fuzz_H.txt");
    troupe::crowd::TrackTable t;
    t.frames = {{1, 0, 0, 0, 1}, {1, 10, 640, 480, 2}, {2, 10, -1e6, 3e5, 3}};
    t.timed = {{3, 0.4, 320, 240, 4}};
    troupe::crowd::apply_homography(H, t, "fuzz_pixels.txt");
  });
  const std::string path = troupe::fuzz::write_temp(text, ".txt");
  return troupe::fuzz::run([&] { troupe::crowd::import_trajectories(path, troupe::crowd::ImportOptions{}); });
}
