#include "base/binary_io.h"

#include "base/checksum.h"
#include "base/error.h"

namespace troupe::base {

void BinaryWriter::put_sealed(std::string_view payload) {
  put(static_cast<std::uint64_t>(payload.size()));
  put(checksum64(payload.data(), payload.size()));
  put_bytes(payload);
}

std::string_view BinaryReader::get_bytes(std::size_t size) {
  if (size > bytes_.size() - pos_) truncated();
  const std::string_view b = bytes_.substr(pos_, size);
  pos_ += size;
  return b;
}

std::string_view BinaryReader::get_sealed() {
  const auto size = get<std::uint64_t>();
  const auto hash = get<std::uint64_t>();
  const std::string_view payload = rest();
  pos_ = bytes_.size();
  if (payload.size() != size || checksum64(payload.data(), payload.size()) != hash)
    throw Error(context_ + ": serialized data is corrupt (size or checksum)");
  return payload;
}

void BinaryReader::expect_end() const {
  if (pos_ != bytes_.size()) throw Error(context_ + ": serialized data has trailing bytes");
}

void BinaryReader::truncated() const { throw Error(context_ + ": serialized data is truncated"); }

}  // namespace troupe::base
