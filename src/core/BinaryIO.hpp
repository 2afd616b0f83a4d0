#pragma once
// Raw binary fields of checkpointed state (same machine, same build). Readers
// throw std::runtime_error on a short read, so a truncated file is caught.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <functional>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace hf {

template <class T> void write_pod(std::ostream& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T> void read_pod(std::istream& in, T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (!in.read(reinterpret_cast<char*>(&v), sizeof v))
    throw std::runtime_error("truncated (ends inside a field)");
}

// A vector as its length followed by its elements.
template <class T> void write_vector(std::ostream& out, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  const std::uint64_t n = v.size();
  write_pod(out, n);
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
// A length is only trusted as far as the bytes behind it: the elements are
// read 1 MiB at a time, so a corrupt length (2^62) ends as "truncated" after
// at most the file's size of memory, not as a huge allocation.
inline void read_bytes(std::istream& in, std::uint64_t n, const char* what,
                       const std::function<char*(std::uint64_t at, std::uint64_t k)>& room) {
  constexpr std::uint64_t chunk = std::uint64_t(1) << 20;
  for (std::uint64_t at = 0; at < n; at += chunk) {
    const std::uint64_t k = std::min(chunk, n - at);
    if (!in.read(room(at, k), static_cast<std::streamsize>(k)))
      throw std::runtime_error(std::string("truncated (ends inside ") + what + ")");
  }
}

template <class T> void read_vector(std::istream& in, std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::uint64_t n = 0;
  read_pod(in, n);
  if (n > (std::uint64_t(1) << 40) / sizeof(T)) throw std::runtime_error("corrupt array length");
  v.clear();
  std::vector<char> bytes;
  read_bytes(in, n * sizeof(T), "an array", [&](std::uint64_t at, std::uint64_t k) {
    bytes.resize(at + k);
    return bytes.data() + at;
  });
  v.resize(n);
  if (n > 0) std::memcpy(v.data(), bytes.data(), n * sizeof(T));
}

inline void write_string(std::ostream& out, const std::string& s) {
  const std::uint64_t n = s.size();
  write_pod(out, n);
  out.write(s.data(), static_cast<std::streamsize>(n));
}
inline void read_string(std::istream& in, std::string& s) {
  std::uint64_t n = 0;
  read_pod(in, n);
  if (n > (std::uint64_t(1) << 32)) throw std::runtime_error("corrupt string length");
  s.clear();
  read_bytes(in, n, "a string", [&](std::uint64_t at, std::uint64_t k) {
    s.resize(at + k);
    return s.data() + at;
  });
}

} // namespace hf
