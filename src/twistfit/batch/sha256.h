// twistfit/batch/sha256.h — the content hash that keys the results store.
//
// Contract: Sha256Hex(bytes) is the SHA-256 digest (FIPS 180-4) of `bytes` as 64 lowercase
// hex digits. Incremental use: Sha256 h; h.Update(a); h.Update(b); h.HexDigest() equals
// Sha256Hex(a + b). Test vectors: FIPS 180-2 appendix B ("abc", the 448-bit message, a
// million 'a'), tests/batch/test_batch_lib.cc. Pure, no global state.
// Implementation: OpenSSL's libcrypto (EVP, the Debian libssl-dev), which uses the CPU's SHA
// instructions where there are some: ~10 us for a 13 kB export against ~100-300 us (0.8 M
// instructions, a sixth of a whole sample's work) for the portable one it replaced.
#pragma once

#include <string>
#include <string_view>

struct evp_md_ctx_st;  // OpenSSL's EVP_MD_CTX

namespace twistfit::batch {

class Sha256 {
 public:
  Sha256();  // throws std::runtime_error when libcrypto cannot provide SHA-256
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void Update(std::string_view bytes);
  std::string HexDigest();  // finishes the hash; the object is spent afterwards

 private:
  evp_md_ctx_st* ctx_ = nullptr;
};

std::string Sha256Hex(std::string_view bytes);

}  // namespace twistfit::batch
