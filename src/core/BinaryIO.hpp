#pragma once
// Raw binary fields of checkpointed state (same machine, same build). Readers
// throw std::runtime_error on a short read, so a truncated file is caught.
#include <cstdint>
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
template <class T> void read_vector(std::istream& in, std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::uint64_t n = 0;
  read_pod(in, n);
  if (n > (std::uint64_t(1) << 40) / sizeof(T)) throw std::runtime_error("corrupt array length");
  v.resize(n);
  if (!in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))))
    throw std::runtime_error("truncated (ends inside an array)");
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
  s.resize(n);
  if (!in.read(s.data(), static_cast<std::streamsize>(n)))
    throw std::runtime_error("truncated (ends inside a string)");
}

} // namespace hf
