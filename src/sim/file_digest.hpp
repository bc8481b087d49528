#pragma once
// Size and FNV-1a (64 bit) hash of a file: what the manifest of an output set records of each
// file, so that a reader can tell a complete set from a mixed or truncated one.

#include <cstddef>
#include <cstdint>

namespace enmpc::sim {

struct FileDigest {
  std::uint64_t bytes = 0;
  std::uint64_t fnv1a64 = 0;
};

// FNV-1a (64 bit) of a whole file, or of data fed in pieces.
class Fnv1a64 {
 public:
  void add(const char* data, std::size_t size) {
    for (std::size_t i = 0; i < size; ++i) {
      hash_ ^= static_cast<unsigned char>(data[i]);
      hash_ *= 0x100000001b3ull;
    }
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

}  // namespace enmpc::sim
