#pragma once
// Owning handles for HDF5 C identifiers, and the few helpers the writers use.
#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hf::h5 {

// Turns HDF5's own printing of its error stack off (heapflow reports one
// line, with the innermost error's text: last_error()). Idempotent.
void quiet_errors();
// The innermost message of HDF5's current error stack, or "" when empty.
std::string last_error();
// Throws RunError "HDF5: cannot <what> (<HDF5's reason>)".
[[noreturn]] void fail(const std::string& what);

class Handle {
public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer close, const char* what) : m_id(id), m_close(close) {
    if (id < 0) fail(what);
  }
  Handle(Handle&& o) noexcept : m_id(std::exchange(o.m_id, -1)), m_close(o.m_close) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      m_id = std::exchange(o.m_id, -1);
      m_close = o.m_close;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  hid_t get() const { return m_id; }
  explicit operator bool() const { return m_id >= 0; }
  // Gives up ownership: the caller closes the identifier.
  hid_t release() { return std::exchange(m_id, -1); }
  void reset() {
    if (m_id >= 0 && m_close) m_close(m_id);
    m_id = -1;
  }

private:
  hid_t m_id = -1;
  Closer m_close = nullptr;
};

inline void check(herr_t status, const char* what) {
  if (status < 0) fail(what);
}

Handle create_group(hid_t parent, const std::string& name);
Handle open_group(hid_t parent, const std::string& name);

// The shape of the dataset `set` in `group`.
std::vector<hsize_t> dims(hid_t group, const char* set);

// A fixed-size dataset of doubles, shape dims: chunked and deflated, or
// compact when at most 8 KiB.
void write_doubles(hid_t parent, const std::string& name, const std::vector<double>& data,
                   const std::vector<hsize_t>& dims);
void write_int64(hid_t parent, const std::string& name, const std::vector<std::int64_t>& data);
void write_int32(hid_t parent, const std::string& name, const std::vector<std::int32_t>& data);
void write_uint8(hid_t parent, const std::string& name, const std::vector<std::uint8_t>& data);
void write_string(hid_t parent, const std::string& name, const std::string& text);
void write_attribute(hid_t object, const std::string& name, double value);
void write_attribute(hid_t object, const std::string& name, std::int64_t value);

// An extendible dataset of doubles with `columns` per row (0: one-dimensional),
// grown by append().
class AppendableDoubles {
public:
  AppendableDoubles() = default;
  AppendableDoubles(hid_t parent, const std::string& name, hsize_t columns);
  // Opens one that exists (a resumed run) and keeps its first `keep` rows at most.
  static AppendableDoubles open(hid_t parent, const std::string& name, hsize_t keep);
  void append(const double* rows, hsize_t count); // count rows of `columns` values
  hsize_t rows() const { return m_rows; }

private:
  Handle m_set;
  hsize_t m_columns = 0, m_rows = 0;
};

} // namespace hf::h5
