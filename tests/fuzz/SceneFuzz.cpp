// scene_fuzz: a seeded mutation loop over scene files (issue 25, item 2).
//
//   scene_fuzz [--seconds S] [--seed N] [--steps K] [--keep DIR] PATH...
//
// PATHs are scene files or folders of them (the project's good scenes and
// the 68 bad ones). Each execution takes one at random, mutates it one to
// four times (a number swapped for an extreme one, a line deleted,
// duplicated or swapped, a line taken from another scene, a byte changed or
// inserted, the text cut short) and gives the mutant, in a child process,
// to the loader, the builder and K steps of the simulation. The child ends
// as heapflow does: 0 done, 2 bad input, 3 a run that cannot go on, 4 any
// other exception (an internal error). A mutant fails the fuzz when its
// child exits otherwise (4, a sanitizer's report) or dies of a signal, or
// runs over 10 s (a hang). Each failure is kept as DIR/failure_NNN.toml with
// its reason; the exit status is 1 if there was one.
//
// Children run as `heapflow run --max-memory 1` (a scene whose grains need
// over 1 GB is refused, exit 2) and are limited to 4 GiB of address space
// (not under ASan, which reserves more), so anything else that asks for too
// much memory fails the fuzz as std::bad_alloc (exit 4), not the machine.
#include "FuzzChild.hpp"
#include "core/Error.hpp"
#include "scene/Build.hpp"
#include "scene/SceneSpec.hpp"

#include <fmt/core.h>
#include <omp.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace {
namespace fs = std::filesystem;
using Rng = std::mt19937_64;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    out.push_back(l);
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines)
    out += l + "\n";
  return out;
}

std::size_t pick(Rng& rng, std::size_t n) {
  return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
}

// Values that have broken parsers and sizes before: huge, tiny, signed,
// not finite, integers past a double's exact range, fractions for counts.
const char* const kExtremes[] = {"0",     "-0.0",   "-1",
                                 "1e308", "-1e308", "1e-308",
                                 "nan",   "inf",    "-inf",
                                 "1.5",   "1e19",   "4294967296",
                                 "1e9",   "2e5",    "-1e9",
                                 "0.5",   "3",      "9223372036854775807",
                                 "1e-9",  "65536",  "-9223372036854775808"};

std::string swap_number(const std::string& text, Rng& rng) {
  static const std::regex number(R"([-+]?[0-9][0-9_]*(\.[0-9]+)?([eE][-+]?[0-9]+)?)");
  std::vector<std::pair<std::size_t, std::size_t>> spans;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), number);
       it != std::sregex_iterator(); ++it)
    spans.emplace_back(std::size_t(it->position()), std::size_t(it->length()));
  if (spans.empty()) return text;
  const auto [at, len] = spans[pick(rng, spans.size())];
  return text.substr(0, at) + kExtremes[pick(rng, std::size(kExtremes))] + text.substr(at + len);
}

std::string mutate(const std::string& text, const std::vector<std::string>& corpus, Rng& rng) {
  std::vector<std::string> lines = lines_of(text);
  switch (pick(rng, 8)) {
  case 0:
  case 1:
    return swap_number(text, rng);
  case 2:
    if (!lines.empty()) lines.erase(lines.begin() + std::ptrdiff_t(pick(rng, lines.size())));
    return joined(lines);
  case 3:
    if (!lines.empty()) {
      const std::size_t k = pick(rng, lines.size());
      lines.insert(lines.begin() + std::ptrdiff_t(k), lines[k]);
    }
    return joined(lines);
  case 4:
    if (lines.size() > 1) std::swap(lines[pick(rng, lines.size())], lines[pick(rng, lines.size())]);
    return joined(lines);
  case 5: { // a line of another scene, somewhere in this one
    const auto other = lines_of(corpus[pick(rng, corpus.size())]);
    if (!other.empty())
      lines.insert(lines.begin() + std::ptrdiff_t(pick(rng, lines.size() + 1)),
                   other[pick(rng, other.size())]);
    return joined(lines);
  }
  case 6: { // a byte changed or inserted
    std::string t = text;
    const char c = char(std::uniform_int_distribution<int>(1, 127)(rng));
    if (t.empty() || pick(rng, 2))
      t.insert(pick(rng, t.size() + 1), 1, c);
    else
      t[pick(rng, t.size())] = c;
    return t;
  }
  default:
    return text.substr(0, pick(rng, text.size() + 1));
  }
}

std::vector<std::string> read_corpus(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  auto add = [&](const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    out.push_back(s.str());
  };
  for (const auto& p : paths) {
    if (fs::is_directory(p)) {
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(p))
        if (e.path().extension() == ".toml") files.push_back(e.path());
      std::sort(files.begin(), files.end()); // the same order, so the same seed, everywhere
      for (const auto& f : files)
        add(f);
    } else {
      add(p);
    }
  }
  return out;
}

} // namespace

int main(int argc, char** argv) {
  const hf::fuzz::Args args = hf::fuzz::parse_args(argc, argv, 200);
  const auto& [seconds, seed, steps, keep, paths] = args;
  const std::vector<std::string> corpus = read_corpus(paths);
  if (corpus.empty()) {
    std::fprintf(stderr, "scene_fuzz: no scene files in the paths given\n");
    return 2;
  }
  Rng rng(seed);
  std::size_t runs = 0, failures = 0;
  hf::fuzz::Tally tally;
  for (const hf::fuzz::Budget budget{seconds}; budget.left();) {
    std::string text = corpus[pick(rng, corpus.size())];
    for (std::size_t m = 0, n = 1 + pick(rng, 4); m < n; ++m)
      text = mutate(text, corpus, rng);
    ++runs;
    // As `heapflow run --max-memory 1`: a scene whose grains need over 1 GB
    // is exit 2, so anything else that asks for too much fails as bad_alloc.
    const std::string why = hf::fuzz::judge(
        [&] {
          hf::set_memory_limit(1e9);
          const hf::SceneSpec spec = hf::load_scene_text(text, "mutant.toml");
          hf::BuiltScene built = hf::build(spec);
          built.sim->step(steps);
        },
        10, tally);
    if (why.empty()) continue;
    fs::create_directories(keep);
    const std::string file = fmt::format("{}/failure_{:03d}.toml", keep, failures++);
    std::ofstream(file) << "# scene_fuzz seed " << seed << ", execution " << runs << ": " << why
                        << "\n"
                        << text;
    std::fprintf(stderr, "scene_fuzz: %s: %s\n", file.c_str(), why.c_str());
  }
  std::printf("scene_fuzz: %zu executions in %.0f s (seed %llu, %lld steps each), %zu failures\n",
              runs, seconds, static_cast<unsigned long long>(seed), static_cast<long long>(steps),
              failures);
  return failures == 0 ? 0 : 1;
}
