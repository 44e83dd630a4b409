// A 64-bit non-cryptographic hash (FNV-1a over bytes, finished with a splitmix avalanche).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace pg {

class Hasher {
 public:
  void Bytes(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= 0x100000001b3ull;
    }
  }
  void String(const std::string& s) { Bytes(s.data(), s.size()); }
  uint64_t Digest() const {
    uint64_t z = h_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }

 private:
  uint64_t h_ = 0xcbf29ce484222325ull;
};

// 16 lowercase hex digits.
std::string HexDigest(uint64_t h);

}  // namespace pg
