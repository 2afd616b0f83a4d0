// run_file_fuzz: a seeded mutation loop over a run's files (issue 25, item 2).
//
//   run_file_fuzz [--seconds S] [--seed N] [--steps K] [--keep DIR] RUN_DIR
//
// RUN_DIR is a finished run (`heapflow run ... --steps K0 --out RUN_DIR`: its
// run.h5, run.xdmf, checkpoint.bin). Each execution copies it, mutates one of
// its files one to four times, and gives the copy, in a child process, to
// what reads it: `heapflow analyze` (RunReader and the analysis) and then
// `heapflow run --resume` to step K (the checkpoint and run.h5 again).
//
// - checkpoint.bin: its payload is mutated (bytes flipped, 8 bytes set to an
//   extreme count, a span cut out or repeated, the end cut off) and, nine
//   times in ten, its length and SHA-256 are made to match again, so the
//   mutant reaches the parser behind the checksum;
// - run.h5: through HDF5, so the file stays a well-formed HDF5 file holding
//   wrong content: a dataset deleted, given another shape (0, 1, n - 1,
//   n + 1, 2n rows), or some values made NaN, infinite, huge or negative; a
//   frame's time or step deleted or made NaN. (Bytes changed at random would
//   mostly test HDF5's own parser, which heapflow cannot mend.)
//
// The child ends as heapflow does: 0, 2 (bad input) or 3 (a run that cannot
// go on) are fine; 4 (an internal error), a signal, a sanitizer's exit or a
// hang over 20 s fail the fuzz, and the mutant is kept as DIR/failure_NNN/.
#include "FuzzChild.hpp"
#include "app/RunAnalysis.hpp"
#include "app/RunCommand.hpp"
#include "core/Error.hpp"
#include "core/Sha256.hpp"
#include "io/RunReader.hpp"

#include <fmt/core.h>
#include <hdf5.h>
#include <omp.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace {
namespace fs = std::filesystem;
using Rng = std::mt19937_64;

std::size_t pick(Rng& rng, std::size_t n) {
  return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// --- checkpoint.bin: magic (8), payload length (u64), payload, hex SHA-256 (64).
constexpr std::size_t kHead = 16, kDigest = 64;

const std::uint64_t kCounts[] = {0,
                                 1,
                                 2,
                                 255,
                                 65536,
                                 std::uint64_t(1) << 31,
                                 std::uint64_t(1) << 32,
                                 std::uint64_t(1) << 40,
                                 std::uint64_t(1) << 62,
                                 std::uint64_t(1) << 63,
                                 ~std::uint64_t(0),
                                 ~std::uint64_t(0) - 7};

void mutate_payload(std::string& p, Rng& rng) {
  if (p.empty()) return;
  switch (pick(rng, 5)) {
  case 0: // a few bytes flipped
    for (std::size_t k = 0, n = 1 + pick(rng, 8); k < n; ++k)
      p[pick(rng, p.size())] ^= char(1 + pick(rng, 255));
    break;
  case 1: { // a count or a value set to an extreme, aligned or not
    const std::uint64_t v = kCounts[pick(rng, std::size(kCounts))];
    const std::size_t at =
        pick(rng, p.size() >= 8 ? p.size() - 7 : 1) & (pick(rng, 2) ? ~7ul : ~0ul);
    if (at + 8 <= p.size()) std::memcpy(p.data() + at, &v, 8);
    break;
  }
  case 2: { // a span cut out
    const std::size_t at = pick(rng, p.size()),
                      n = 1 + pick(rng, std::min<std::size_t>(64, p.size() - at));
    p.erase(at, n);
    break;
  }
  case 3: { // a span repeated
    const std::size_t at = pick(rng, p.size()),
                      n = 1 + pick(rng, std::min<std::size_t>(64, p.size() - at));
    p.insert(at, p.substr(at, n));
    break;
  }
  default: // the end cut off
    p.resize(pick(rng, p.size()));
  }
}

void mutate_checkpoint(const fs::path& file, Rng& rng) {
  std::string bytes = slurp(file);
  if (bytes.size() < kHead + kDigest) return;
  std::string payload = bytes.substr(kHead, bytes.size() - kHead - kDigest);
  for (std::size_t m = 0, n = 1 + pick(rng, 4); m < n; ++m)
    mutate_payload(payload, rng);
  std::string out = bytes.substr(0, 8);
  const std::uint64_t size = payload.size();
  out.append(reinterpret_cast<const char*>(&size), 8);
  out += payload;
  if (pick(rng, 10) != 0) {
    hf::Sha256 h;
    h.update(payload.data(), payload.size());
    out += h.hex_digest();
  } else {
    out += bytes.substr(bytes.size() - kDigest); // the old digest: the check must refuse it
  }
  std::ofstream(file, std::ios::binary | std::ios::trunc) << out;
}

// --- run.h5, through HDF5.
herr_t collect(hid_t, const char* name, const H5O_info_t* info, void* out) {
  if (info->type == H5O_TYPE_DATASET)
    static_cast<std::vector<std::string>*>(out)->push_back(std::string("/") + name);
  if (info->type == H5O_TYPE_GROUP && std::strncmp(name, "frames/", 7) == 0 &&
      std::strchr(name + 7, '/') == nullptr)
    static_cast<std::vector<std::string>*>(out)->push_back(std::string("@/") + name);
  return 0;
}

const double kValues[] = {std::numeric_limits<double>::quiet_NaN(),
                          std::numeric_limits<double>::infinity(),
                          -std::numeric_limits<double>::infinity(),
                          1e300,
                          -1e300,
                          -1,
                          0,
                          1e19,
                          9.3e18};

std::vector<hsize_t> dims_of(hid_t set) {
  const hid_t space = H5Dget_space(set);
  std::vector<hsize_t> d(std::size_t(std::max(0, H5Sget_simple_extent_ndims(space))));
  H5Sget_simple_extent_dims(space, d.data(), nullptr);
  H5Sclose(space);
  return d;
}

// A dataset given another shape: deleted and made again, of doubles.
void reshape(hid_t file, const std::string& path, Rng& rng) {
  const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (set < 0) return;
  std::vector<hsize_t> d = dims_of(set);
  H5Dclose(set);
  if (d.empty()) d = {1};
  hsize_t& n = d[pick(rng, d.size())];
  const hsize_t choices[] = {0, 1, n > 0 ? n - 1 : 0, n + 1, 2 * n + 1};
  n = choices[pick(rng, std::size(choices))];
  H5Ldelete(file, path.c_str(), H5P_DEFAULT);
  hsize_t total = 1;
  for (hsize_t x : d)
    total *= x;
  std::vector<double> v(static_cast<std::size_t>(total));
  for (auto& x : v)
    x = pick(rng, 4) ? double(pick(rng, 100)) * 0.01 : kValues[pick(rng, std::size(kValues))];
  const hid_t space = H5Screate_simple(int(d.size()), d.data(), nullptr);
  const hid_t made = H5Dcreate2(file, path.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                                H5P_DEFAULT, H5P_DEFAULT);
  if (made >= 0) {
    if (total > 0) H5Dwrite(made, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Dclose(made);
  }
  H5Sclose(space);
}

// Some values of a dataset made extreme, in its own type.
void spoil_values(hid_t file, const std::string& path, Rng& rng) {
  const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (set < 0) return;
  hsize_t total = 1;
  for (hsize_t x : dims_of(set))
    total *= x;
  const hid_t type = H5Dget_type(set);
  const bool real = H5Tget_class(type) == H5T_FLOAT;
  H5Tclose(type);
  if (total > 0 && real) {
    std::vector<double> v(static_cast<std::size_t>(total));
    H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    for (std::size_t k = 0, m = 1 + pick(rng, 4); k < m; ++k)
      v[pick(rng, v.size())] = kValues[pick(rng, std::size(kValues))];
    H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  } else if (total > 0) {
    std::vector<std::int64_t> v(static_cast<std::size_t>(total));
    H5Dread(set, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    const std::int64_t extremes[] = {-1,
                                     0,
                                     255,
                                     std::numeric_limits<std::int64_t>::max(),
                                     std::numeric_limits<std::int64_t>::min(),
                                     1 << 30};
    for (std::size_t k = 0, m = 1 + pick(rng, 4); k < m; ++k)
      v[pick(rng, v.size())] = extremes[pick(rng, std::size(extremes))];
    H5Dwrite(set, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  }
  H5Dclose(set);
}

// A frame's time or step attribute deleted or made extreme.
void spoil_attribute(hid_t file, const std::string& group, Rng& rng) {
  const char* name = pick(rng, 2) ? "time" : "step";
  const hid_t g = H5Gopen2(file, group.c_str(), H5P_DEFAULT);
  if (g < 0) return;
  if (pick(rng, 3) == 0) {
    H5Adelete(g, name);
  } else if (const hid_t a = H5Aopen(g, name, H5P_DEFAULT); a >= 0) {
    const double v = kValues[pick(rng, std::size(kValues))];
    H5Awrite(a, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(a);
  }
  H5Gclose(g);
}

void mutate_run_file(const fs::path& file, Rng& rng) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return;
  std::vector<std::string> objects;
  H5Ovisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, collect, &objects);
  for (std::size_t m = 0, n = 1 + pick(rng, 4); m < n && !objects.empty(); ++m) {
    const std::string& o = objects[pick(rng, objects.size())];
    if (o[0] == '@') {
      spoil_attribute(f, o.substr(1), rng);
      continue;
    }
    switch (pick(rng, 3)) {
    case 0:
      H5Ldelete(f, o.c_str(), H5P_DEFAULT);
      break;
    case 1:
      reshape(f, o, rng);
      break;
    default:
      spoil_values(f, o, rng);
    }
  }
  H5Fclose(f);
}

// In the child: what RunReader on every frame, `heapflow analyze DIR` and
// then `heapflow run --resume DIR --steps K` would exit with.
void read_and_resume(const fs::path& dir, std::int64_t steps) {
  // Its messages (warnings of an edited scene text, the one-line errors) go
  // to DIR/child.err, kept with a failure.
  if (!std::freopen((dir / "child.err").c_str(), "w", stderr)) _exit(5);
  {
    const hf::RunReader run(dir.string()); // every frame, as render and the UI read them
    for (std::size_t k = 0; k < run.frame_count(); ++k) {
      run.frame(k);
      run.frame_fields(k);
    }
  }
  hf::analyze_dir(dir.string());
  hf::RunOptions o;
  o.resume = dir.string();
  o.out = dir.string();
  o.steps = steps;
  o.threads = 1;
  o.progress = false;
  hf::run_scene(o);
}

} // namespace

int main(int argc, char** argv) {
  const hf::fuzz::Args args = hf::fuzz::parse_args(argc, argv, 0);
  const auto& [seconds, seed, steps, keep, paths] = args;
  const std::string source = paths.empty() ? "" : paths.back();
  if (source.empty() || !fs::exists(fs::path(source) / "checkpoint.bin") ||
      !fs::exists(fs::path(source) / "run.h5")) {
    std::fprintf(stderr, "run_file_fuzz: give a finished run's folder (run.h5, checkpoint.bin)\n");
    return 2;
  }
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // the mutations' own failures are expected
  const fs::path work = fs::temp_directory_path() / fmt::format("hf_run_fuzz_{}", getpid());
  Rng rng(seed);
  std::size_t runs = 0, failures = 0;
  hf::fuzz::Tally tally;
  for (const hf::fuzz::Budget budget{seconds}; budget.left();) {
    fs::remove_all(work);
    fs::create_directories(work);
    for (const char* f : {"checkpoint.bin", "run.h5", "run.xdmf", "fields.xdmf", "summary.json"})
      if (fs::exists(fs::path(source) / f)) fs::copy_file(fs::path(source) / f, work / f);
    const bool checkpoint = pick(rng, 2) == 0;
    if (checkpoint)
      mutate_checkpoint(work / "checkpoint.bin", rng);
    else
      mutate_run_file(work / "run.h5", rng);
    ++runs;
    fs::path kept = work / "mutant";
    fs::create_directories(kept);
    for (const char* f : {"checkpoint.bin", "run.h5"})
      fs::copy_file(work / f, kept / f); // the mutant as it was given, before the child's writes
    const std::string why = hf::fuzz::judge([&] { read_and_resume(work, steps); }, 20, tally);
    if (why.empty()) continue;
    const fs::path to = fs::path(keep) / fmt::format("failure_{:03d}", failures++);
    fs::create_directories(to);
    fs::copy(kept, to, fs::copy_options::overwrite_existing | fs::copy_options::recursive);
    if (fs::exists(work / "child.err")) fs::copy_file(work / "child.err", to / "child.err");
    std::ofstream(to / "why.txt") << "run_file_fuzz seed " << seed << ", execution " << runs << " ("
                                  << (checkpoint ? "checkpoint.bin" : "run.h5") << "): " << why
                                  << "\n";
    std::fprintf(stderr, "run_file_fuzz: %s: %s (%s)\n", to.c_str(), why.c_str(),
                 checkpoint ? "checkpoint.bin" : "run.h5");
  }
  fs::remove_all(work);
  std::printf("run_file_fuzz: %zu executions in %.0f s (seed %llu): %zu read and resumed, %zu "
              "refused as input (exit 2), %zu stopped as damaged (exit 3), %zu failures\n",
              runs, seconds, static_cast<unsigned long long>(seed), tally.done, tally.input,
              tally.run, failures);
  return failures == 0 ? 0 : 1;
}
