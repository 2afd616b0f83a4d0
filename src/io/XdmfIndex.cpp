#include "io/XdmfIndex.hpp"

#include "core/Error.hpp"
#include "io/AtomicFile.hpp"
#include "io/H5Handle.hpp"

#include <fmt/core.h>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>
#include <utility>
#include <vector>

namespace hf {

const char* const kIndexTail = "  </Grid>\n </Domain>\n</Xdmf>\n";

std::string index_head(const std::string& collection) {
  return "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"" +
         collection + "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
}

// XDMF 3 (xdmf.org, "XDMF Model and Format"), with the attribute spellings
// both of ParaView's XDMF readers and meshio accept (TopologyType,
// GeometryType, NumberType). Each frame is a Polyvertex topology of one-node
// elements listed in frames/NNNNNN/vertex: without that list ParaView's
// default reader (Xdmf3ReaderS) makes no cells, and its default Surface view
// shows nothing. Position is also an attribute, since meshio's time-series
// reader takes the points of the first frame only.
std::string particle_frame_entry(std::size_t k, double time, std::size_t n) {
  const std::string name = fmt::format("{:06d}", k), f = "run.h5:/frames/" + name + "/";
  const auto item = [&](const char* set, const char* dims, const char* type, int precision) {
    return fmt::format("<DataItem Dimensions=\"{}{}\" NumberType=\"{}\" Precision=\"{}\" "
                       "Format=\"HDF\">{}{}</DataItem>",
                       n, dims, type, precision, f, set);
  };
  std::string out =
      fmt::format("   <Grid Name=\"frame_{}\" GridType=\"Uniform\">\n"
                  "    <Time Value=\"{:.17g}\"/>\n"
                  "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
                  "NodesPerElement=\"1\">{}</Topology>\n"
                  "    <Geometry GeometryType=\"XYZ\">{}</Geometry>\n",
                  name, time, n, item("vertex", "", "Int", 4), item("position", " 3", "Float", 8));
  const auto attribute = [&](const char* set, const char* kind, const char* dims, const char* type,
                             int precision) {
    out += fmt::format("    <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">{}"
                       "</Attribute>\n",
                       set, kind, item(set, dims, type, precision));
  };
  attribute("position", "Vector", " 3", "Float", 8);
  attribute("velocity", "Vector", " 3", "Float", 8);
  attribute("angular_velocity", "Vector", " 3", "Float", 8);
  attribute("speed", "Scalar", "", "Float", 8);
  attribute("radius", "Scalar", "", "Float", 8);
  attribute("state", "Scalar", "", "UChar", 1);
  attribute("id", "Scalar", "", "Int", 8);
  return out + "   </Grid>\n";
}

// fields.xdmf: the coarse-grained fields of a frame as a structured grid
// (3DSMesh, BX x 1 x BZ nodes, z fastest as stored) at y = W/2, with
// packing_fraction and speed as node attributes. A file of its own: meshio's
// time-series reader takes the last temporal collection of a file, and
// ParaView shows the grains and the fields as two sources.
std::string field_frame_entry(std::size_t k, double time, std::size_t nx, std::size_t nz) {
  const std::string name = fmt::format("{:06d}", k);
  const std::string f = "run.h5:/frames/" + name + "/fields/";
  std::string out = fmt::format(
      "   <Grid Name=\"fields_{}\" GridType=\"Uniform\">\n    <Time Value=\"{:.17g}\"/>\n"
      "    <Topology TopologyType=\"3DSMesh\" Dimensions=\"{} 1 {}\"/>\n"
      "    <Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"{} 3\" NumberType=\"Float\" "
      "Precision=\"8\" Format=\"HDF\">run.h5:/fields_grid/points</DataItem></Geometry>\n",
      name, time, nx, nz, nx * nz);
  for (const char* set : {"packing_fraction", "speed"})
    out += fmt::format("    <Attribute Name=\"{0}\" AttributeType=\"Scalar\" Center=\"Node\">"
                       "<DataItem Dimensions=\"{1} {2}\" NumberType=\"Float\" Precision=\"8\" "
                       "Format=\"HDF\">{3}{0}</DataItem></Attribute>\n",
                       set, nx, nz, f);
  return out + "   </Grid>\n";
}

XmlIndex::XmlIndex(std::string path, std::string head, std::string what)
    : m_path(std::move(path)), m_head(std::move(head)), m_what(std::move(what)) {}

void XmlIndex::rewrite(const std::string& entries) {
  // Made again from run.h5 when lost (rebuild_indexes): no fsync.
  write_file_atomically(m_path, m_head + entries + kIndexTail, m_what, false);
  m_tail_at = m_head.size() + entries.size();
  m_written = true;
}

namespace {
bool pwrite_all(int fd, const std::string& bytes, std::uint64_t at) {
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n =
        pwrite(fd, bytes.data() + done, bytes.size() - done, static_cast<off_t>(at + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}
} // namespace

// On a failed write (a full disk) the old tail is put back where it was and
// the file cut after it: both need no new space, so the index stays whole.
void XmlIndex::append(const std::string& entries) {
  if (entries.empty()) return;
  const int fd = ::open(m_path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0)
    throw RunError(
        fmt::format("{}: cannot append to {}: {}", m_path, m_what, std::strerror(errno)));
  // Two writes, not one of entries + tail: a flush's entries are several MB
  // (1.8 kB a frame), and the joined copy was the run's largest allocation.
  const bool ok =
      pwrite_all(fd, entries, m_tail_at) && pwrite_all(fd, kIndexTail, m_tail_at + entries.size());
  const int err = errno;
  if (!ok) {
    const std::string tail = kIndexTail;
    (void)pwrite_all(fd, tail, m_tail_at);
    (void)ftruncate(fd, static_cast<off_t>(m_tail_at + tail.size()));
  }
  ::close(fd);
  if (!ok)
    throw RunError(fmt::format("{}: cannot append to {}: {}", m_path, m_what, std::strerror(err)));
  m_tail_at += entries.size();
}

namespace {
using h5::dims;
double frame_time(hid_t group) {
  h5::Handle a(H5Aopen(group, "time", H5P_DEFAULT), H5Aclose, "open a frame's time");
  double t = 0;
  h5::check(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &t), "read a frame's time");
  return t;
}
} // namespace

IndexEntries index_entries(std::int64_t file, std::size_t from) {
  IndexEntries out;
  std::size_t k = 0;
  for (;; ++k) {
    const std::string name = fmt::format("/frames/{:06d}", k);
    if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0) break;
    if (k < from) continue;
    h5::Handle g = h5::open_group(file, name);
    const double t = frame_time(g.get());
    out.particles += particle_frame_entry(k, t, dims(g.get(), "position")[0]);
    if (H5Lexists(g.get(), "fields", H5P_DEFAULT) <= 0) continue;
    h5::Handle f = h5::open_group(g.get(), "fields");
    out.fields += field_frame_entry(k, t, dims(f.get(), "x")[0], dims(f.get(), "z")[0]);
  }
  out.frames = k;
  return out;
}

std::size_t rebuild_indexes(const std::string& dir) {
  h5::quiet_errors();
  const std::string path = dir + "/run.h5";
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                  ("open " + path).c_str());
  const IndexEntries e = index_entries(file.get());
  XmlIndex(dir + "/run.xdmf", index_head("frames"), "the XDMF index").rewrite(e.particles);
  if (!e.fields.empty())
    XmlIndex(dir + "/fields.xdmf", index_head("fields"), "the fields' XDMF index")
        .rewrite(e.fields);
  return e.frames;
}

} // namespace hf
