#pragma once
/// \file
/// SHA-256 (FIPS 180-4) of bytes and of files, for the provenance of a run (docs/outputs.md): a small own
/// implementation, so that no crypto library is needed for a checksum.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace bagflow::core {

/// An incremental SHA-256: Update with the bytes in order, then HexDigest once.
class Sha256 {
 public:
  Sha256();
  void Update(std::string_view bytes);
  /// The digest as 64 lower-case hex digits. Finishes the hash: Update must not follow.
  std::string HexDigest();

 private:
  void Compress(const unsigned char* block);

  std::array<std::uint32_t, 8> state_;
  std::array<unsigned char, 64> block_{};
  std::size_t block_bytes_ = 0;  ///< bytes waiting in block_
  std::uint64_t total_bytes_ = 0;
};

/// The SHA-256 of `bytes` as 64 lower-case hex digits.
std::string Sha256Hex(std::string_view bytes);

/// The SHA-256 of the file's contents. Throws core::RuntimeError naming the path when it cannot be read.
std::string Sha256OfFile(const std::string& path);

}  // namespace bagflow::core
