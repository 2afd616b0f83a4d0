#pragma once
#include <cstddef>
#include <memory>
#include <string>

namespace hf {

// Incremental SHA-256 (OpenSSL's EVP), used for state_sha256: the bit-for-bit
// fingerprint of a run's final state.
class Sha256 {
public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(const void* data, std::size_t bytes);
  std::string hex_digest(); // finishes the hash

private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

// The hex SHA-256 of a whole string (a checkpoint's payload, a scene's text).
std::string sha256_hex(const std::string& bytes);

} // namespace hf
