#include "io/Checkpoint.hpp"

#include "io/AtomicFile.hpp"

#include "core/BinaryIO.hpp"
#include "core/Error.hpp"
#include "core/Sha256.hpp"

#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace hf {
namespace {
// Version 2 holds the scene's text; version 1 (only its path) is still read.
constexpr char kMagic[8] = {'H', 'F', 'C', 'K', 'P', 'T', '2', '\n'};
constexpr char kMagicV1[8] = {'H', 'F', 'C', 'K', 'P', 'T', '1', '\n'};
constexpr std::size_t kDigest = 64; // hex SHA-256

void write_header(std::ostream& out, const CheckpointHeader& h) {
  write_string(out, h.scene);
  write_string(out, h.scene_text);
  write_pod(out, static_cast<std::uint64_t>(h.sets.size()));
  for (const auto& s : h.sets)
    write_string(out, s);
  write_pod(out, h.total_steps);
  write_pod(out, h.step);
}

CheckpointHeader read_header(std::istream& in, int version) {
  CheckpointHeader h;
  read_string(in, h.scene);
  if (version >= 2) read_string(in, h.scene_text);
  std::uint64_t n = 0;
  read_pod(in, n);
  if (n > 10000) throw std::runtime_error("corrupt override count");
  h.sets.resize(n);
  for (auto& s : h.sets)
    read_string(in, s);
  read_pod(in, h.total_steps);
  read_pod(in, h.step);
  return h;
}

// The payload of a checked file, or RunError naming what is wrong; `version`
// is the format's.
std::string read_payload(const std::string& dir, int& version) {
  const std::string path = checkpoint_path(dir);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RunError(fmt::format("{}: no checkpoint to resume from", path));
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string file = buf.str();
  const auto has = [&](const char* magic) {
    return file.size() >= sizeof kMagic &&
           file.compare(0, sizeof kMagic, magic, sizeof kMagic) == 0;
  };
  if (!has(kMagic) && !has(kMagicV1))
    throw RunError(fmt::format("{}: not a heapflow checkpoint (bad magic)", path));
  version = has(kMagic) ? 2 : 1;
  std::uint64_t size = 0;
  if (file.size() < sizeof kMagic + sizeof size)
    throw RunError(fmt::format("{}: truncated ({} bytes)", path, file.size()));
  std::memcpy(&size, file.data() + sizeof kMagic, sizeof size);
  const std::size_t expect = sizeof kMagic + sizeof size + size + kDigest;
  if (file.size() != expect)
    throw RunError(fmt::format("{}: truncated or padded: {} bytes where the header says {}", path,
                               file.size(), expect));
  std::string payload = file.substr(sizeof kMagic + sizeof size, size);
  if (sha256_hex(payload) != file.substr(expect - kDigest))
    throw RunError(fmt::format("{}: corrupted: the SHA-256 of its content does not match", path));
  return payload;
}
} // namespace

std::string checkpoint_path(const std::string& dir) {
  return dir + "/checkpoint.bin";
}

std::string checkpoint_bytes(const CheckpointHeader& header, const Simulation& sim,
                             const SeriesStore& series,
                             const std::vector<std::unique_ptr<Observer>>& observers) {
  std::ostringstream body;
  write_header(body, header);
  write_pod(body, static_cast<std::uint64_t>(observers.size()));
  for (const auto& o : observers)
    write_string(body, o->name());
  sim.write_state(body);
  series.write(body);
  for (const auto& o : observers)
    o->write_state(body);
  const std::string payload = body.str();
  std::ostringstream file;
  file.write(kMagic, sizeof kMagic);
  write_pod(file, static_cast<std::uint64_t>(payload.size()));
  file << payload << sha256_hex(payload);
  return file.str();
}

void write_checkpoint_bytes(const std::string& dir, const std::string& bytes) {
  // A full disk or a crash leaves the last good checkpoint in place.
  write_file_atomically(checkpoint_path(dir), bytes, "the checkpoint");
}

CheckpointHeader read_checkpoint_header(const std::string& dir) {
  int version = 0;
  std::istringstream in(read_payload(dir, version));
  try {
    return read_header(in, version);
  } catch (const std::exception& e) {
    throw RunError(fmt::format("{}: {}", checkpoint_path(dir), e.what()));
  }
}

void read_checkpoint(const std::string& dir, Simulation& sim, SeriesStore& series,
                     const std::vector<std::unique_ptr<Observer>>& observers) {
  const std::string path = checkpoint_path(dir);
  int version = 0;
  std::istringstream in(read_payload(dir, version));
  try {
    read_header(in, version);
    std::uint64_t n = 0;
    read_pod(in, n);
    if (n != observers.size())
      throw std::runtime_error(
          fmt::format("it holds {} observers, the scene makes {}", n, observers.size()));
    for (const auto& o : observers) {
      std::string name;
      read_string(in, name);
      if (name != o->name())
        throw std::runtime_error(
            fmt::format("observer \"{}\" where the scene has \"{}\"", name, o->name()));
      if (!o->resumable())
        throw std::runtime_error(fmt::format("observer \"{}\" cannot resume", name));
    }
    sim.read_state(in);
    series.read(in);
    for (const auto& o : observers)
      o->read_state(in);
    if (in.peek() != std::char_traits<char>::eof())
      throw std::runtime_error("bytes left over after the state");
  } catch (const RunError&) {
    throw;
  } catch (const std::exception& e) {
    throw RunError(fmt::format("{}: cannot resume: {}", path, e.what()));
  }
}

} // namespace hf
