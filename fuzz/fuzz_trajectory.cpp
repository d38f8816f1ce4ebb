// Trajectory import (crowd/import.h): ETH/UCY obsmat and CSV, told apart by
// the content, parsed and resampled into a scene; the same bytes as a
// groups file too.
#include "crowd/import.h"
#include "crowd/obsmat.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = troupe::fuzz::as_text(data, size);
  troupe::fuzz::run([&] { troupe::crowd::parse_groups(text, "fuzz_groups.txt"); });
  const std::string path = troupe::fuzz::write_temp(text, ".txt");
  return troupe::fuzz::run([&] { troupe::crowd::import_trajectories(path, troupe::crowd::ImportOptions{}); });
}
