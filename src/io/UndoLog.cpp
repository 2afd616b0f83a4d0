#include "io/UndoLog.hpp"

#include "core/Error.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fcntl.h>
#include <memory>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace hf::h5 {
namespace {

// The log: an 8-byte magic and the file's size at the last commit, then
// records (address, length, the bytes there before the overwrite), all
// integers little-endian. A record is appended whole before the overwrite
// it guards; a torn last record therefore guards a write never made.
constexpr char kMagic[8] = {'H', 'F', 'U', 'N', 'D', 'O', '1', '\n'};
constexpr std::size_t kHeader = 16, kRecordHead = 16;

void put_u64(unsigned char* p, std::uint64_t v) {
  for (int b = 0; b < 8; ++b)
    p[b] = static_cast<unsigned char>(v >> (8 * b));
}
std::uint64_t get_u64(const unsigned char* p) {
  std::uint64_t v = 0;
  for (int b = 0; b < 8; ++b)
    v |= static_cast<std::uint64_t>(p[b]) << (8 * b);
  return v;
}

bool write_all(int fd, const void* data, std::size_t n, off_t at) {
  const auto* p = static_cast<const unsigned char*>(data);
  while (n > 0) {
    const ssize_t w = pwrite(fd, p, n, at);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w, n -= static_cast<std::size_t>(w), at += w;
  }
  return true;
}
// Reads n bytes at `at`; past the end of the file they read as zeros.
bool read_all(int fd, void* data, std::size_t n, off_t at) {
  auto* p = static_cast<unsigned char*>(data);
  while (n > 0) {
    const ssize_t r = pread(fd, p, n, at);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return false;
    if (r == 0) {
      std::memset(p, 0, n);
      return true;
    }
    p += r, n -= static_cast<std::size_t>(r), at += r;
  }
  return true;
}

std::vector<unsigned char> slurp_fd(int fd) {
  struct stat st {};
  if (fstat(fd, &st) != 0) return {};
  std::vector<unsigned char> out(static_cast<std::size_t>(st.st_size));
  if (!read_all(fd, out.data(), out.size(), 0)) return {};
  return out;
}

// Undoes the records of a locked log, newest first, and cuts the file back
// to its committed size. A log without a whole header holds nothing.
// Returns 1 if it changed the file, 0 if not, -1 on failure (errno says why;
// no exception: HDF5 calls it from C, through the driver's open).
int undo_records(const std::string& path, int log_fd) {
  const std::vector<unsigned char> log = slurp_fd(log_fd);
  if (log.size() < kHeader || std::memcmp(log.data(), kMagic, 8) != 0) return 0;
  struct Record {
    std::uint64_t addr;
    std::size_t at, len;
  };
  std::vector<Record> records;
  for (std::size_t at = kHeader; at + kRecordHead <= log.size();) {
    const std::uint64_t addr = get_u64(&log[at]), len = get_u64(&log[at + 8]);
    if (len > log.size() - at - kRecordHead) break; // torn: its write never happened
    records.push_back({addr, at + kRecordHead, static_cast<std::size_t>(len)});
    at += kRecordHead + len;
  }
  const std::uint64_t committed = get_u64(&log[8]);
  const int fd = open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return errno == ENOENT ? 0 : -1;
  bool ok = true;
  for (auto r = records.rbegin(); r != records.rend(); ++r)
    ok = ok && write_all(fd, &log[r->at], r->len, static_cast<off_t>(r->addr));
  struct stat st {};
  const bool longer = fstat(fd, &st) == 0 && static_cast<std::uint64_t>(st.st_size) != committed;
  if (ok && longer) ok = ftruncate(fd, static_cast<off_t>(committed)) == 0;
  const int err = errno;
  close(fd);
  errno = err;
  if (!ok) return -1;
  return !records.empty() || longer ? 1 : 0;
}

[[noreturn]] void fail_errno(const std::string& what) {
  throw RunError(what + ": " + std::strerror(errno));
}

// The driver's file: HDF5's part first, then ours.
struct UndoFile {
  H5FD_t pub;
  int fd = -1, log_fd = -1;
  haddr_t eoa = 0, eof = 0;
  std::uint64_t committed = 0; // bytes [0, committed) are the last commit's
  bool writable = false, dirty = false;
  dev_t device = 0;
  ino_t inode = 0;
  std::string path;
};

// HDF5 reports a driver's failure from its error stack; h5::fail() keeps the
// text before the first ':' and the one after "error message = '".
herr_t push_error(const char* func, const std::string& path, const char* what, int err) {
  H5Epush2(H5E_DEFAULT, __FILE__, func, __LINE__, H5E_ERR_CLS, H5E_VFL, H5E_WRITEERROR,
           "%s %s: error message = '%s'", path.c_str(), what, std::strerror(err));
  return -1;
}

// Empties the log down to its header, which holds the committed size.
bool reset_log(UndoFile& f) {
  unsigned char head[kHeader];
  std::memcpy(head, kMagic, 8);
  put_u64(head + 8, f.committed);
  if (ftruncate(f.log_fd, 0) != 0 || !write_all(f.log_fd, head, kHeader, 0)) return false;
  f.dirty = false;
  return true;
}

// Saves the committed bytes [addr, addr + n) before they are overwritten.
bool log_old_bytes(UndoFile& f, haddr_t addr, std::size_t n) {
  if (!f.writable || addr >= f.committed) return true;
  n = static_cast<std::size_t>(std::min<std::uint64_t>(n, f.committed - addr));
  std::vector<unsigned char> rec(kRecordHead + n);
  put_u64(rec.data(), addr);
  put_u64(rec.data() + 8, n);
  if (!read_all(f.fd, rec.data() + kRecordHead, n, static_cast<off_t>(addr))) return false;
  const off_t end = lseek(f.log_fd, 0, SEEK_END);
  if (end < 0 || !write_all(f.log_fd, rec.data(), rec.size(), end)) return false;
  f.dirty = true;
  return true;
}

int open_flags(unsigned flags) {
  int o = (flags & H5F_ACC_RDWR) ? O_RDWR : O_RDONLY;
  if (flags & H5F_ACC_TRUNC) o |= O_TRUNC;
  if (flags & H5F_ACC_CREAT) o |= O_CREAT;
  if (flags & H5F_ACC_EXCL) o |= O_EXCL;
  return o | O_CLOEXEC;
}

// A writer takes the log (refused if another process holds it), undoes an
// unfinished flush a killed writer left, and starts a clean log.
H5FD_t* open_file(const char* name, unsigned flags, hid_t, haddr_t) {
  auto f = std::make_unique<UndoFile>();
  f->path = name;
  f->writable = (flags & H5F_ACC_RDWR) != 0;
  const std::string log = undo_log_path(f->path);
  const auto give_up = [&](const char* what) {
    const int err = errno;
    if (f->fd >= 0) close(f->fd);
    if (f->log_fd >= 0) close(f->log_fd);
    push_error("open_file", f->path, what, err);
    return nullptr;
  };
  if (f->writable) {
    f->log_fd = open(log.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (f->log_fd < 0) return give_up("cannot open its undo log");
    if (flock(f->log_fd, LOCK_EX | LOCK_NB) != 0)
      return give_up("is being written by another process");
    if (!(flags & H5F_ACC_TRUNC) && undo_records(f->path, f->log_fd) < 0)
      return give_up("cannot undo the flush a killed run left unfinished");
  }
  f->fd = open(name, open_flags(flags), 0644);
  struct stat st {};
  if (f->fd < 0 || fstat(f->fd, &st) != 0) {
    if (f->log_fd >= 0) unlink(log.c_str()); // ours, and empty
    return give_up("cannot be opened");
  }
  f->eof = static_cast<haddr_t>(st.st_size);
  f->device = st.st_dev;
  f->inode = st.st_ino;
  f->committed = f->eof;
  if (f->writable && !reset_log(*f)) return give_up("cannot start its undo log");
  return &f.release()->pub;
}

UndoFile& of(H5FD_t* file) {
  return *reinterpret_cast<UndoFile*>(file);
}
const UndoFile& of(const H5FD_t* file) {
  return *reinterpret_cast<const UndoFile*>(file);
}

// A clean log goes with the file; one with records stays for roll_back().
herr_t close_file(H5FD_t* file) {
  UndoFile* f = &of(file);
  const std::string path = f->path;
  const bool ok = close(f->fd) == 0;
  if (f->log_fd >= 0) {
    if (!f->dirty) unlink(undo_log_path(f->path).c_str());
    close(f->log_fd);
  }
  delete f;
  return ok ? 0 : push_error("close_file", path, "cannot be closed", errno);
}

int compare(const H5FD_t* a, const H5FD_t* b) {
  const UndoFile &x = of(a), &y = of(b);
  if (x.device != y.device) return x.device < y.device ? -1 : 1;
  if (x.inode != y.inode) return x.inode < y.inode ? -1 : 1;
  return 0;
}

herr_t query(const H5FD_t*, unsigned long* flags) {
  // As HDF5's sec2 driver: the file is one a default reader opens.
  *flags = H5FD_FEAT_AGGREGATE_METADATA | H5FD_FEAT_ACCUMULATE_METADATA | H5FD_FEAT_DATA_SIEVE |
           H5FD_FEAT_AGGREGATE_SMALLDATA | H5FD_FEAT_DEFAULT_VFD_COMPATIBLE;
  return 0;
}

haddr_t get_eoa(const H5FD_t* file, H5FD_mem_t) {
  return of(file).eoa;
}
herr_t set_eoa(H5FD_t* file, H5FD_mem_t, haddr_t addr) {
  of(file).eoa = addr;
  return 0;
}
haddr_t get_eof(const H5FD_t* file, H5FD_mem_t) {
  return of(file).eof;
}
// The handle is the driver's file itself: commit() reaches the log through it.
herr_t get_handle(H5FD_t* file, hid_t, void** handle) {
  *handle = file;
  return 0;
}

herr_t file_read(H5FD_t* file, H5FD_mem_t, hid_t, haddr_t addr, size_t size, void* buf) {
  if (!read_all(of(file).fd, buf, size, static_cast<off_t>(addr)))
    return push_error(__func__, of(file).path, "read failed", errno);
  return 0;
}

herr_t file_write(H5FD_t* file, H5FD_mem_t, hid_t, haddr_t addr, size_t size, const void* buf) {
  UndoFile& f = of(file);
  if (!log_old_bytes(f, addr, size))
    return push_error(__func__, undo_log_path(f.path), "write failed", errno);
  if (!write_all(f.fd, buf, size, static_cast<off_t>(addr)))
    return push_error(__func__, f.path, "write failed", errno);
  f.eof = std::max<haddr_t>(f.eof, addr + size);
  return 0;
}

herr_t file_flush(H5FD_t*, hid_t, hbool_t) {
  return 0;
}

// Cuts the file to its end of allocation, saving committed bytes cut off.
herr_t file_truncate(H5FD_t* file, hid_t, hbool_t) {
  UndoFile& f = of(file);
  if (f.eoa == f.eof) return 0;
  if (f.eoa < f.eof && !log_old_bytes(f, f.eoa, static_cast<std::size_t>(f.eof - f.eoa)))
    return push_error(__func__, undo_log_path(f.path), "write failed", errno);
  if (ftruncate(f.fd, static_cast<off_t>(f.eoa)) != 0)
    return push_error(__func__, f.path, "truncate failed", errno);
  f.eof = f.eoa;
  return 0;
}

herr_t no_lock(H5FD_t*, hbool_t) {
  return 0;
}
herr_t no_unlock(H5FD_t*) {
  return 0;
}

H5FD_class_t make_class() {
  H5FD_class_t c{};
  c.name = "heapflow-undo-log";
  c.maxaddr = (static_cast<haddr_t>(1) << (8 * sizeof(off_t) - 1)) - 1;
  c.fc_degree = H5F_CLOSE_WEAK;
  c.open = open_file;
  c.close = close_file;
  c.cmp = compare;
  c.query = query;
  c.get_eoa = get_eoa;
  c.set_eoa = set_eoa;
  c.get_eof = get_eof;
  c.get_handle = get_handle;
  c.read = file_read;
  c.write = file_write;
  c.flush = file_flush;
  c.truncate = file_truncate;
  c.lock = no_lock;
  c.unlock = no_unlock;
  const H5FD_mem_t map[H5FD_MEM_NTYPES] = H5FD_FLMAP_DICHOTOMY;
  std::copy(map, map + H5FD_MEM_NTYPES, c.fl_map);
  return c;
}

const H5FD_class_t kClass = make_class();

hid_t driver_id() {
  static const hid_t id = H5FDregister(&kClass);
  if (id < 0) throw RunError("HDF5: cannot register the undo-log file driver");
  return id;
}

} // namespace

std::string undo_log_path(const std::string& path) {
  return path + ".undo";
}

void use_undo_log(hid_t fapl) {
  if (H5Pset_driver(fapl, driver_id(), nullptr) < 0)
    throw RunError("HDF5: cannot set the undo-log file driver");
}

void commit(hid_t file) {
  void* handle = nullptr;
  if (H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) < 0 || handle == nullptr)
    throw RunError("HDF5: cannot reach the file driver to commit a flush");
  auto* pub = static_cast<H5FD_t*>(handle);
  if (pub->driver_id != driver_id()) return; // not ours (HDF5 keeps its own copy of the class)
  UndoFile& f = of(pub);
  struct stat st {};
  if (fstat(f.fd, &st) != 0) fail_errno(f.path + ": cannot commit a flush");
  f.committed = static_cast<std::uint64_t>(st.st_size);
  if (!reset_log(f)) fail_errno(undo_log_path(f.path) + ": cannot empty the undo log");
}

RollBack roll_back(const std::string& path) {
  const std::string log = undo_log_path(path);
  const int fd = open(log.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return RollBack::nothing;
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    close(fd);
    return RollBack::busy;
  }
  const int undone = undo_records(path, fd);
  const int err = errno;
  if (undone >= 0) unlink(log.c_str());
  close(fd);
  errno = err;
  if (undone < 0) fail_errno(path + ": cannot undo the flush a killed run left unfinished");
  return undone > 0 ? RollBack::undone : RollBack::nothing;
}

} // namespace hf::h5
