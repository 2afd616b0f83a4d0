#include "io/H5Handle.hpp"

#include "core/Error.hpp"

#include <algorithm>

namespace hf::h5 {
namespace {
constexpr unsigned kDeflate = 4; // gzip level: a good size/speed trade for doubles
// Datasets up to this size are compact (stored in their object header; HDF5
// allows up to 64 KiB there). 1,000 frames of one grain, each 9 chunked and
// deflated datasets: 22 kB of file per frame.
constexpr hsize_t kCompactBytes = 8192;

Handle chunked_plist(const std::vector<hsize_t>& chunk) {
  Handle p(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create a dataset property list");
  check(H5Pset_chunk(p.get(), static_cast<int>(chunk.size()), chunk.data()), "set chunking");
  check(H5Pset_shuffle(p.get()), "set the shuffle filter");
  check(H5Pset_deflate(p.get(), kDeflate), "set deflate");
  return p;
}

template <class T>
void write_fixed(hid_t parent, const std::string& name, hid_t type, const T* data,
                 const std::vector<hsize_t>& dims) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
               "create a dataspace");
  hsize_t total = 1;
  for (hsize_t d : dims)
    total *= d;
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create a property list");
  if (total > 0 && total * sizeof(T) <= kCompactBytes) {
    // Small: the values live in the dataset's header (no chunk index, no
    // filter), which is most of what a chunked dataset of a few grains costs.
    check(H5Pset_layout(plist.get(), H5D_COMPACT), "set the compact layout");
  } else if (total > 0) {
    std::vector<hsize_t> chunk = dims;
    // Chunks of at most 64k rows; a chunk cannot be empty.
    chunk[0] = std::min<hsize_t>(std::max<hsize_t>(dims[0], 1), 65536);
    plist = chunked_plist(chunk);
  }
  Handle set(
      H5Dcreate2(parent, name.c_str(), type, space.get(), H5P_DEFAULT, plist.get(), H5P_DEFAULT),
      H5Dclose, ("create dataset " + name).c_str());
  if (total > 0)
    check(H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          ("write dataset " + name).c_str());
}
} // namespace

void quiet_errors() {
  // No atexit clean-up either: after a failed write (a full disk) a file's
  // dirty metadata can never be flushed, and HDF5's clean-up at exit then
  // loops ("infinite loop closing library") and crashes. The handles close
  // every good file explicitly; the operating system closes a broken one.
  // Must precede the library's initialisation, so it is the first call here.
  H5dont_atexit();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

std::string last_error() {
  std::string innermost;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned n, const H5E_error2_t* e, void* out) -> herr_t {
        if (e->desc) *static_cast<std::string*>(out) = e->desc; // downward: the last is innermost
        (void)n;
        return 0;
      },
      &innermost);
  return innermost;
}

namespace {
// HDF5's file driver reports a failed write over several lines, with a time,
// a buffer address and byte counts ("file write failed: time = ...,
// filename = ..., errno = 27, error message = 'File too large', ..."): keep
// the head and the system's message, on one line.
std::string one_line_reason(std::string why) {
  const std::string key = "error message = '";
  const std::size_t at = why.find(key), head = why.find(':');
  if (at != std::string::npos) {
    const std::size_t end = why.find('\'', at + key.size());
    why = (head < at ? why.substr(0, head) + ": " : std::string()) +
          why.substr(at + key.size(), end - at - key.size());
  }
  for (char& c : why)
    if (c == '\n' || c == '\r') c = ' ';
  return why;
}
} // namespace

void fail(const std::string& what) {
  const std::string why = one_line_reason(last_error());
  H5Eclear2(H5E_DEFAULT);
  throw RunError("HDF5: cannot " + what + (why.empty() ? "" : " (" + why + ")"));
}

Handle create_group(hid_t parent, const std::string& name) {
  return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                ("create group " + name).c_str());
}
Handle open_group(hid_t parent, const std::string& name) {
  return Handle(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose,
                ("open group " + name).c_str());
}

void write_doubles(hid_t parent, const std::string& name, const std::vector<double>& data,
                   const std::vector<hsize_t>& dims) {
  write_fixed(parent, name, H5T_NATIVE_DOUBLE, data.data(), dims);
}
void write_int64(hid_t parent, const std::string& name, const std::vector<std::int64_t>& data) {
  write_fixed(parent, name, H5T_NATIVE_INT64, data.data(), {data.size()});
}
void write_int32(hid_t parent, const std::string& name, const std::vector<std::int32_t>& data) {
  write_fixed(parent, name, H5T_NATIVE_INT32, data.data(), {data.size()});
}
void write_uint8(hid_t parent, const std::string& name, const std::vector<std::uint8_t>& data) {
  write_fixed(parent, name, H5T_NATIVE_UINT8, data.data(), {data.size()});
}

void write_string(hid_t parent, const std::string& name, const std::string& text) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "copy the string type");
  check(H5Tset_size(type.get(), std::max<std::size_t>(text.size(), 1)), "size a string type");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "set UTF-8");
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a scalar dataspace");
  Handle set(H5Dcreate2(parent, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose, ("create dataset " + name).c_str());
  const std::string padded = text.empty() ? std::string(1, '\0') : text;
  check(H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, padded.data()),
        ("write " + name).c_str());
}

void write_attribute(hid_t object, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a scalar dataspace");
  Handle a(
      H5Acreate2(object, name.c_str(), H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose, ("create attribute " + name).c_str());
  check(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &value), "write an attribute");
}
void write_attribute(hid_t object, const std::string& name, std::int64_t value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a scalar dataspace");
  Handle a(
      H5Acreate2(object, name.c_str(), H5T_NATIVE_INT64, space.get(), H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose, ("create attribute " + name).c_str());
  check(H5Awrite(a.get(), H5T_NATIVE_INT64, &value), "write an attribute");
}

AppendableDoubles::AppendableDoubles(hid_t parent, const std::string& name, hsize_t columns)
    : m_columns(columns) {
  const int rank = columns == 0 ? 1 : 2;
  const hsize_t dims[2] = {0, columns}, maxdims[2] = {H5S_UNLIMITED, columns};
  Handle space(H5Screate_simple(rank, dims, maxdims), H5Sclose, "create a dataspace");
  std::vector<hsize_t> chunk{1024};
  if (rank == 2) chunk = {std::max<hsize_t>(1, 4096 / std::max<hsize_t>(columns, 1)), columns};
  Handle plist = chunked_plist(chunk);
  m_set = Handle(H5Dcreate2(parent, name.c_str(), H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT,
                            plist.get(), H5P_DEFAULT),
                 H5Dclose, ("create dataset " + name).c_str());
}

AppendableDoubles AppendableDoubles::open(hid_t parent, const std::string& name, hsize_t keep) {
  AppendableDoubles a;
  a.m_set = Handle(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose,
                   ("open dataset " + name).c_str());
  Handle space(H5Dget_space(a.m_set.get()), H5Sclose, "get a dataspace");
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  a.m_columns = rank == 2 ? dims[1] : 0;
  a.m_rows = std::min(dims[0], keep);
  if (a.m_rows < dims[0]) {
    const hsize_t cut[2] = {a.m_rows, a.m_columns};
    check(H5Dset_extent(a.m_set.get(), cut), "truncate a dataset");
  }
  return a;
}

void AppendableDoubles::append(const double* rows, hsize_t count) {
  if (count == 0) return;
  const int rank = m_columns == 0 ? 1 : 2;
  const hsize_t new_dims[2] = {m_rows + count, m_columns};
  check(H5Dset_extent(m_set.get(), new_dims), "extend a dataset");
  Handle file_space(H5Dget_space(m_set.get()), H5Sclose, "get a dataspace");
  const hsize_t start[2] = {m_rows, 0}, size[2] = {count, m_columns};
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, size, nullptr),
        "select rows");
  Handle mem_space(H5Screate_simple(rank, size, nullptr), H5Sclose, "create a dataspace");
  check(H5Dwrite(m_set.get(), H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(), H5P_DEFAULT,
                 rows),
        "append rows");
  m_rows += count;
}

std::vector<hsize_t> dims(hid_t group, const char* set) {
  Handle d(H5Dopen2(group, set, H5P_DEFAULT), H5Dclose, set);
  Handle space(H5Dget_space(d.get()), H5Sclose, "read a dataspace");
  std::vector<hsize_t> out(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space.get())));
  H5Sget_simple_extent_dims(space.get(), out.data(), nullptr);
  return out;
}

} // namespace hf::h5
