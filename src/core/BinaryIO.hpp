#pragma once
// Raw binary fields of checkpointed state (same machine, same build).
#include <istream>
#include <ostream>
#include <type_traits>

namespace hf {

template <class T> void write_pod(std::ostream& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T> void read_pod(std::istream& in, T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  in.read(reinterpret_cast<char*>(&v), sizeof v);
}

} // namespace hf
