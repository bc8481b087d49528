#pragma once
// Text written as it is produced: into memory, or into a file in 1 MiB blocks, so a trace of
// any length needs one block of memory. An I/O error (a full disk, a file-size limit) throws
// OutputError naming the file and the OS reason.

#include <filesystem>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "file_digest.hpp"

namespace enmpc::sim {

struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class CsvStream {
 public:
  CsvStream() = default;  // into memory: text()
  // Creates `path`, which must not exist (O_EXCL | O_NOFOLLOW: never a link someone planted).
  explicit CsvStream(const std::filesystem::path& path);
  CsvStream(const CsvStream&) = delete;
  CsvStream& operator=(const CsvStream&) = delete;
  ~CsvStream();

  fmt::memory_buffer& buffer() { return buffer_; }
  // Writes the buffer out once it holds a block (file mode).
  void maybe_flush() {
    if (fd_ >= 0 && buffer_.size() >= kBlock) flush();
  }
  // Writes what is left, syncs and closes the file (file mode); idempotent.
  void close();
  std::string text() const { return fmt::to_string(buffer_); }
  std::uint64_t bytes() const { return written_ + buffer_.size(); }
  // Size and hash of what was written (after close()).
  FileDigest digest() const { return {written_, hash_.value()}; }

 private:
  static constexpr std::size_t kBlock = 1 << 20;
  void flush();
  [[noreturn]] void fail(const char* what, int error);
  fmt::memory_buffer buffer_;
  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t written_ = 0;
  Fnv1a64 hash_;
};

}  // namespace enmpc::sim
