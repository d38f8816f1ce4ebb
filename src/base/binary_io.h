// Little binary blobs: plain values and arrays appended in the machine's byte
// order (files written with them carry a byte-order mark or are only read
// back where they were written), and read back with bounds checks.
//
// A sealed blob (put_sealed / get_sealed) is the payload's size (uint64), its
// checksum64 (checksum.h, uint64), then the payload: the framing of the k-NN
// indexes inside a motion database.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

namespace troupe::base {

class BinaryWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void put_array(const T* p, std::size_t count) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(p), count * sizeof(T));
  }
  void put_bytes(std::string_view b) { bytes_.append(b); }
  // size (uint64), checksum64 (uint64), payload.
  void put_sealed(std::string_view payload);

  const std::string& bytes() const { return bytes_; }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

// Reads what a BinaryWriter wrote. Errors are base::Error prefixed with
// `context` (e.g. "knn hnsw: serialized data is truncated").
class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, std::string context) : bytes_(bytes), context_(std::move(context)) {}

  template <class T>
  T get() {
    T v;
    get_array(&v, 1);
    return v;
  }
  template <class T>
  void get_array(T* p, std::size_t count) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t size = count * sizeof(T);
    if (count > bytes_.size() / sizeof(T) || size > bytes_.size() - pos_) truncated();
    std::memcpy(p, bytes_.data() + pos_, size);
    pos_ += size;
  }
  // The next `size` bytes (a view into the reader's bytes).
  std::string_view get_bytes(std::size_t size);
  // The rest of the bytes after a size and checksum64 that must match it
  // (put_sealed); throws "<context>: serialized data is corrupt (size or
  // checksum)" when they do not. Consumes everything.
  std::string_view get_sealed();

  std::size_t remaining() const { return bytes_.size() - pos_; }
  std::string_view rest() const { return bytes_.substr(pos_); }
  // Throws "<context>: serialized data has trailing bytes" unless all was read.
  void expect_end() const;
  const std::string& context() const { return context_; }

 private:
  [[noreturn]] void truncated() const;
  std::string_view bytes_;
  std::string context_;
  std::size_t pos_ = 0;
};

}  // namespace troupe::base
