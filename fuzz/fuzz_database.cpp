// Motion database files (perf/motion_database.h). The input is the payload
// (the section table); the target writes the header with its size and
// checksum, so mutations reach the sections instead of all failing the
// checksum. An input that starts with the magic is taken whole (a real file).
#include "base/checksum.h"
#include "fuzz_support.h"
#include "perf/motion_database.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view in = troupe::fuzz::as_text(data, size);
  std::string file;
  constexpr std::size_t kHeader = 8 + 4 + 4 + 8 + 8;
  if (in.size() >= kHeader && in.substr(0, 8) == "TROUPEDB") {
    file.assign(in.substr(0, 16));  // magic, version, byte order mark as found
    in.remove_prefix(kHeader);
  } else {
    file.assign("TROUPEDB", 8);
    const std::uint32_t version = troupe::perf::kDatabaseVersion, bom = 0x01020304;
    file.append(reinterpret_cast<const char*>(&version), 4);
    file.append(reinterpret_cast<const char*>(&bom), 4);
  }
  const std::uint64_t payload = in.size();
  const std::uint64_t sum = troupe::base::checksum64(in.data(), in.size());
  file.append(reinterpret_cast<const char*>(&payload), 8);
  file.append(reinterpret_cast<const char*>(&sum), 8);
  file.append(in);
  const std::string path = troupe::fuzz::write_temp(file, ".tdb");
  return troupe::fuzz::run([&] { troupe::perf::load_database(path); });
}
