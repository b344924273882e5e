// twistfit/batch/sha256.h — the content hash that keys the results store.
//
// Contract: Sha256Hex(bytes) is the SHA-256 digest (FIPS 180-4) of `bytes` as 64 lowercase
// hex digits. Incremental use: Sha256 h; h.Update(a); h.Update(b); h.HexDigest() equals
// Sha256Hex(a + b). Test vectors: FIPS 180-2 appendix B ("abc", the 448-bit message, a
// million 'a'), tests/batch/test_batch_lib.cc. Pure, no global state.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace twistfit::batch {

class Sha256 {
 public:
  Sha256();
  void Update(std::string_view bytes);
  std::string HexDigest();  // finishes the hash; the object is spent afterwards

 private:
  void Block(const unsigned char* p);
  std::array<std::uint32_t, 8> h_;
  std::array<unsigned char, 64> buf_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes
};

std::string Sha256Hex(std::string_view bytes);

}  // namespace twistfit::batch
