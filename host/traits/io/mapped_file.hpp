// A whole file mapped read-only: the page cache's pages are the buffer, so a reader walks the
// bytes with no copy and no fresh memory to fault in (0.2 s -> 0.05 s for a 28 MB cloud on the
// build machine). Every reader checks its offsets against size() before touching a byte.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "util/result.hpp"

namespace phenorig::traits {

class MappedFile {
 public:
  // Fails on a missing or unreadable file; an empty file maps to size() == 0.
  static Result<MappedFile> Open(const std::string& path);
  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&& other) noexcept;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile();

  const uint8_t* data() const { return data_; }
  size_t size() const { return size_; }
  std::string_view text() const { return {reinterpret_cast<const char*>(data_), size_}; }

 private:
  MappedFile(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  const uint8_t* data_ = nullptr;
  size_t size_ = 0;
};

}  // namespace phenorig::traits
