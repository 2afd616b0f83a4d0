#include "io/RunReader.hpp"

#include "core/Error.hpp"
#include "io/UndoLog.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <stdexcept>

namespace hf {
namespace {

bool exists(hid_t parent, const std::string& path) {
  // H5Lexists checks one link at a time; walk the path so a missing parent is no error.
  std::size_t pos = 0;
  while (true) {
    pos = path.find('/', pos + 1);
    const std::string head = path.substr(0, pos);
    if (H5Lexists(parent, head.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

std::vector<hsize_t> dims_of(hid_t set) {
  h5::Handle space(H5Dget_space(set), H5Sclose, "get a dataspace");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

template <class T> std::vector<T> read_all(hid_t parent, const std::string& name, hid_t type) {
  h5::Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose,
                 ("open dataset " + name).c_str());
  hsize_t total = 1;
  for (hsize_t d : dims_of(set.get()))
    total *= d;
  std::vector<T> out(total);
  if (total > 0)
    h5::check(H5Dread(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
              ("read dataset " + name).c_str());
  return out;
}

std::vector<double> read_doubles(hid_t parent, const std::string& name) {
  return read_all<double>(parent, name, H5T_NATIVE_DOUBLE);
}

std::string read_string(hid_t parent, const std::string& name) {
  h5::Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose,
                 ("open dataset " + name).c_str());
  h5::Handle type(H5Dget_type(set.get()), H5Tclose, "get a string type");
  std::string text(H5Tget_size(type.get()), '\0');
  h5::check(H5Dread(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()),
            ("read " + name).c_str());
  text.erase(std::find(text.begin(), text.end(), '\0'), text.end());
  return text;
}

template <class T> T read_attribute(hid_t object, const char* name, hid_t type) {
  h5::Handle a(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, "open an attribute");
  T v{};
  h5::check(H5Aread(a.get(), type, &v), "read an attribute");
  return v;
}

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  return 0;
}

std::vector<std::string> children(hid_t file, const std::string& group) {
  std::vector<std::string> names;
  if (!exists(file, group)) return names;
  h5::Handle g = h5::open_group(file, group);
  H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &names);
  std::sort(names.begin(), names.end());
  return names;
}

} // namespace

RunReader::RunReader(const std::string& dir) : m_path(dir + "/run.h5") {
  h5::quiet_errors();
  // A run killed in the middle of a flush left the file half rewritten.
  if (h5::roll_back(m_path) == h5::RollBack::undone)
    fmt::print(stderr, "heapflow: {}: undid the flush a killed run left unfinished\n", m_path);
  h5::Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "create a file access list");
  // The writer takes no lock either (docs/data-format.md): read while a run writes.
  H5Pset_file_locking(fapl.get(), false, true);
  const hid_t id = H5Fopen(m_path.c_str(), H5F_ACC_RDONLY, fapl.get());
  if (id < 0) {
    const std::string why = h5::last_error();
    H5Eclear2(H5E_DEFAULT);
    throw InputError(m_path + ": cannot open as HDF5" + (why.empty() ? "" : " (" + why + ")") +
                     ": not a heapflow run, or a damaged one");
  }
  m_file = h5::Handle(id, H5Fclose, "open");
  m_frames = children(m_file.get(), "/frames");
}

FrameView RunReader::frame(std::size_t index) const {
  if (index >= m_frames.size())
    throw InputError(m_path + ": frame " + std::to_string(index) + " out of range (" +
                     std::to_string(m_frames.size()) + " frames)");
  h5::Handle g = h5::open_group(m_file.get(), "/frames/" + m_frames[index]);
  FrameView f;
  f.time = read_attribute<double>(g.get(), "time", H5T_NATIVE_DOUBLE);
  f.step = read_attribute<std::int64_t>(g.get(), "step", H5T_NATIVE_INT64);
  f.position = read_doubles(g.get(), "position");
  f.velocity = read_doubles(g.get(), "velocity");
  f.angular_velocity = read_doubles(g.get(), "angular_velocity");
  f.speed = read_doubles(g.get(), "speed");
  f.radius = read_doubles(g.get(), "radius");
  f.id = read_all<std::int64_t>(g.get(), "id", H5T_NATIVE_INT64);
  f.state = read_all<std::uint8_t>(g.get(), "state", H5T_NATIVE_UINT8);
  // Every array holds one row per grain: a damaged or foreign file must not
  // make a reader index past one of them.
  const std::size_t n = f.radius.size();
  if (f.position.size() != 3 * n || f.velocity.size() != 3 * n ||
      f.angular_velocity.size() != 3 * n || f.speed.size() != n || f.id.size() != n ||
      f.state.size() != n)
    throw InputError(m_path + ": frame " + m_frames[index] +
                     ": its arrays disagree on the number of grains (radius has " +
                     std::to_string(n) + ")");
  return f;
}

std::optional<FieldSnapshot> RunReader::frame_fields(std::size_t index) const {
  if (index >= m_frames.size()) return std::nullopt;
  const std::string g = "/frames/" + m_frames[index] + "/fields/";
  if (!exists(m_file.get(), g + "packing_fraction")) return std::nullopt;
  FieldSnapshot f;
  const auto x = read_doubles(m_file.get(), g + "x"), z = read_doubles(m_file.get(), g + "z");
  f.grid.nx = x.size();
  f.grid.nz = z.size();
  f.grid.dx = x.size() > 1 ? x[1] - x[0] : 0.0;
  f.grid.dz = z.size() > 1 ? z[1] - z[0] : 0.0;
  f.grid.x0 = x.empty() ? 0.0 : x[0] - 0.5 * f.grid.dx;
  f.grid.z0 = z.empty() ? 0.0 : z[0] - 0.5 * f.grid.dz;
  f.packing_fraction = read_doubles(m_file.get(), g + "packing_fraction");
  f.speed = read_doubles(m_file.get(), g + "speed");
  f.free_surface = read_doubles(m_file.get(), g + "free_surface");
  f.interface = read_doubles(m_file.get(), g + "interface");
  const std::size_t n = x.size() * z.size();
  if (f.packing_fraction.size() != n || f.speed.size() != n || f.free_surface.size() != x.size() ||
      f.interface.size() != x.size())
    throw InputError(m_path + ": " + g + ": field shapes do not match the grid's x and z");
  return f;
}

std::vector<std::string> RunReader::series_names() const {
  return children(m_file.get(), "/series");
}
bool RunReader::has_series(const std::string& name) const {
  return exists(m_file.get(), "/series/" + name + "/value");
}
Series RunReader::series(const std::string& name) const {
  if (!has_series(name)) throw InputError(m_path + ": no series '" + name + "'");
  Series s{read_doubles(m_file.get(), "/series/" + name + "/t"),
           read_doubles(m_file.get(), "/series/" + name + "/value")};
  // A run killed between the two appends can leave one row more in t.
  const std::size_t n = std::min(s.t.size(), s.value.size());
  s.t.resize(n);
  s.value.resize(n);
  return s;
}
bool RunReader::has_spacetime() const {
  return exists(m_file.get(), "/spacetime/h_cg/h") || exists(m_file.get(), "/spacetime/h/h");
}
SpaceTime RunReader::spacetime() const {
  if (!has_spacetime())
    throw InputError(m_path + ": no /spacetime/h_cg or /spacetime/h (no heap or fields observer)");
  // The coarse-grained diagram when the run has one, else the grain count's.
  const bool cg = exists(m_file.get(), "/spacetime/h_cg/h");
  const std::string g = cg ? "/spacetime/h_cg/" : "/spacetime/h/";
  SpaceTime s{read_doubles(m_file.get(), g + "x"), read_doubles(m_file.get(), g + "t"),
              read_doubles(m_file.get(), g + "h"), cg ? "coarse_grained" : "grain_count"};
  const std::size_t rows = s.x.empty() ? 0 : std::min(s.t.size(), s.h.size() / s.x.size());
  s.t.resize(rows);
  s.h.resize(rows * s.x.size());
  return s;
}
std::string RunReader::scene_text() const {
  return read_string(m_file.get(), "/scene/text");
}
std::string RunReader::scene_resolved() const {
  return read_string(m_file.get(), "/scene/resolved");
}

} // namespace hf
