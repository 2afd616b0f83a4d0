#include "app/SweepCommand.hpp"

#include "analysis/LinearFit.hpp"
#include "app/RunAnalysis.hpp"
#include "app/RunCommand.hpp"
#include "app/Summary.hpp"
#include "app/Verdicts.hpp"
#include "core/Error.hpp"
#include "io/AtomicFile.hpp"
#include "io/RunReader.hpp"
#include "render/Figures.hpp"
#include "scene/SceneSpec.hpp"

#include <fmt/core.h>
// The C API only: OpenMPI's deprecated C++ bindings need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#include <mpi.h>
#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hf {
namespace {
namespace fs = std::filesystem;

std::string where(const std::string& file, const toml::node& n, const std::string& key) {
  return fmt::format("{}:{}: {}", file, n.source().begin.line, key);
}

std::string value_text(const toml::node& v, const std::string& at) {
  if (auto d = v.as_floating_point()) return fmt::format("{}", d->get());
  if (auto i = v.as_integer()) return fmt::format("{}", i->get());
  if (auto b = v.as_boolean()) return b->get() ? "true" : "false";
  if (auto s = v.as_string()) return "\"" + s->get() + "\"";
  throw InputError(at + ": values must be numbers, booleans or strings");
}

// A directory name for one run: its index and its swept values.
std::string run_name(std::size_t index, const std::vector<std::string>& sets) {
  std::string name = fmt::format("run_{:03d}", index);
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    const std::string key = s.substr(0, eq);
    std::string part = key.substr(key.rfind('.') + 1) + "=" + s.substr(eq + 1);
    for (char& c : part)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '=') c = '_';
    name += "_" + part;
  }
  return name;
}

struct Mpi {
  int rank = 0, size = 1;
  bool owned = false;
  Mpi() {
    int ready = 0;
    MPI_Initialized(&ready);
    if (!ready) {
      MPI_Init(nullptr, nullptr);
      owned = true;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  ~Mpi() {
    if (owned) MPI_Finalize();
  }
  // Rank 0 receives every rank's text, in rank order.
  std::vector<std::string> gather(const std::string& mine) const {
    int n = static_cast<int>(mine.size());
    std::vector<int> sizes(static_cast<std::size_t>(size));
    MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<int> offsets(static_cast<std::size_t>(size), 0);
    int total = 0;
    for (int r = 0; r < size; ++r) {
      offsets[std::size_t(r)] = total;
      total += sizes[std::size_t(r)];
    }
    std::string all(static_cast<std::size_t>(rank == 0 ? total : 0), '\0');
    MPI_Gatherv(mine.data(), n, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0,
                MPI_COMM_WORLD);
    std::vector<std::string> out;
    if (rank == 0)
      for (int r = 0; r < size; ++r)
        out.push_back(
            all.substr(std::size_t(offsets[std::size_t(r)]), std::size_t(sizes[std::size_t(r)])));
    return out;
  }
};

// A row's folder and the values its run swept ("key=value" -> set.key).
nlohmann::json row_head(const std::string& dir, const std::vector<std::string>& sets) {
  nlohmann::json row;
  row["dir"] = dir;
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    row["set"][s.substr(0, eq)] = s.substr(eq + 1);
  }
  return row;
}

nlohmann::json row_of(const std::string& dir, const std::vector<std::string>& sets,
                      const nlohmann::json& a) {
  nlohmann::json row = row_head(dir, sets);
  row.update(claim_row(a));
  row["width_m"] = nullptr;
  // W from the run's resolved scene (run.h5 /scene/resolved has the channel).
  try {
    const auto resolved = nlohmann::json::parse(RunReader(dir).scene_resolved());
    row["width_m"] = resolved.at("geometry").at("channel").at("width_m");
  } catch (const std::exception&) {
  }
  return row;
}

nlohmann::json failed_row(const std::string& dir, const std::vector<std::string>& sets,
                          const std::string& why) {
  nlohmann::json row = row_head(dir, sets);
  row["failed"] = true;
  row["error"] = why;
  return row;
}

// A CSV field as RFC 4180 quotes one: in double quotes, its quotes doubled.
std::string csv_quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text)
    out += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return out + "\"";
}

bool usable(const nlohmann::json& r, std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (!r.contains(k) || !r[k].is_number()) return false;
  return true;
}

} // namespace

SweepSpec load_sweep(const std::string& file) {
  toml::table t;
  try {
    t = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: {}", file, e.source().begin.line, e.description()));
  }
  SweepSpec s;
  s.file = file;
  const auto* sweep = t["sweep"].as_table();
  if (!sweep) throw InputError(file + ": no [sweep] table");
  for (const auto& [k, v] : *sweep) {
    const std::string key(k.str());
    if (key != "scene" && key != "out" && key != "set" && key != "grid")
      throw InputError(where(file, v, "sweep." + key) +
                       ": unknown key (allowed: scene, out, set, grid)");
  }
  const auto* scene = (*sweep)["scene"].as_string();
  if (!scene) throw InputError(file + ": sweep.scene: missing (the scene file to sweep)");
  s.scene = (fs::path(file).parent_path() / scene->get()).string();
  if (!fs::exists(s.scene))
    throw InputError(where(file, *scene, "sweep.scene") + ": no file " + s.scene);
  s.out = (*sweep)["out"].value_or(std::string("sweeps/") + fs::path(file).stem().string());
  if (const auto* sets = (*sweep)["set"].as_array())
    for (const auto& v : *sets) {
      const auto* str = v.as_string();
      if (!str || str->get().find('=') == std::string::npos)
        throw InputError(where(file, v, "sweep.set") + ": entries are \"key=value\" strings");
      s.sets.push_back(str->get());
    }
  const auto* grid = (*sweep)["grid"].as_table();
  if (!grid || grid->empty())
    throw InputError(file + ": sweep.grid: missing (a table of scene keys to lists of values)");
  std::vector<std::uint32_t> lines;
  for (const auto& [k, v] : *grid) {
    const std::string key(k.str());
    const auto* list = v.as_array();
    const std::string at = where(file, v, "sweep.grid." + key);
    if (!list || list->empty()) throw InputError(at + ": give a non-empty list of values");
    std::vector<std::string> vals;
    for (const auto& x : *list)
      vals.push_back(value_text(x, at));
    s.keys.push_back(key);
    s.values.push_back(vals);
    lines.push_back(v.source().begin.line);
  }
  // toml++ keeps a table's keys sorted; the sweep goes in the file's order.
  std::vector<std::size_t> order(s.keys.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return lines[a] < lines[b]; });
  SweepSpec sorted = s;
  for (std::size_t i = 0; i < order.size(); ++i) {
    sorted.keys[i] = s.keys[order[i]];
    sorted.values[i] = s.values[order[i]];
  }
  return sorted;
}

std::vector<std::vector<std::string>> sweep_runs(const SweepSpec& spec) {
  std::vector<std::vector<std::string>> runs{{}};
  for (std::size_t k = 0; k < spec.keys.size(); ++k) {
    std::vector<std::vector<std::string>> next;
    for (const auto& r : runs)
      for (const auto& v : spec.values[k]) {
        auto copy = r;
        copy.push_back(spec.keys[k] + "=" + v);
        next.push_back(copy);
      }
    runs = next;
  }
  return runs;
}

nlohmann::json run_sweep(const SweepOptions& o) {
  SweepSpec spec = load_sweep(o.file);
  if (!o.out.empty()) spec.out = o.out;
  std::vector<SweepRun> runs;
  for (const auto& r : sweep_runs(spec)) {
    SweepRun run{spec.scene, spec.sets, r};
    run.sets.insert(run.sets.end(), r.begin(), r.end());
    runs.push_back(run);
  }
  auto j = run_sweep_runs(spec.out, runs, spec.keys, o);
  if (!j.empty()) {
    j["sweep_file"] = spec.file;
    write_json_atomically(spec.out + "/sweep.json", j);
  }
  return j;
}

// Runs (unless it has its analysis already) and analyses one run of the sweep.
nlohmann::json run_or_reuse(const std::string& dir, const SweepRun& run, const SweepOptions& o,
                            int rank, std::size_t i, std::size_t count) {
  if (!fs::exists(fs::path(dir) / "analysis.json")) {
    if (!o.quiet) fmt::print("sweep [rank {}]: run {}/{}: {}\n", rank, i + 1, count, dir);
    std::fflush(stdout);
    RunOptions ro;
    ro.scene = run.scene;
    ro.out = dir;
    ro.sets = run.sets;
    ro.threads = o.threads;
    ro.progress = false;
    run_scene(ro);
    analyze_dir(dir);
  } else if (!o.quiet) {
    fmt::print("sweep [rank {}]: run {}/{} done before: {}\n", rank, i + 1, count, dir);
  }
  std::ifstream in(fs::path(dir) / "analysis.json");
  return row_of(dir, run.swept, nlohmann::json::parse(in));
}

namespace {

// This rank's share of the runs (every size-th from its rank), each run or
// taken from its folder; a run that fails is recorded with its reason and
// the others go on: every rank must reach the gather, or the others wait
// there for ever.
nlohmann::json run_my_share(const Mpi& mpi, const std::string& out_dir,
                            const std::vector<SweepRun>& runs, const SweepOptions& o) {
  nlohmann::json mine = nlohmann::json::array();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (int(i % std::size_t(mpi.size)) != mpi.rank) continue;
    const std::string dir = (fs::path(out_dir) / run_name(i, runs[i].swept)).string();
    nlohmann::json row;
    try {
      row = run_or_reuse(dir, runs[i], o, mpi.rank, i, runs.size());
    } catch (const std::exception& e) {
      fmt::print(stderr, "sweep [rank {}]: run {}/{} failed: {}\n", mpi.rank, i + 1, runs.size(),
                 e.what());
      row = failed_row(dir, runs[i].swept, e.what());
    }
    row["index"] = i;
    row["scene"] = runs[i].scene;
    mine.push_back(row);
  }
  return mine;
}

// The paper's relations over the runs: tan(phi_inf) = mu_i + mu_w h / W and
// gamma against h, into out["fits"]; returns the gamma line for its figure.
std::optional<LinearFit> fit_relations(const std::vector<nlohmann::json>& rows,
                                       nlohmann::json& out) {
  std::vector<double> hw, tp, hs, gs;
  for (const auto& r : rows) {
    if (usable(r, {"tan_phi_inf", "flow_height_m", "width_m"})) {
      hw.push_back(r["flow_height_m"].get<double>() / r["width_m"].get<double>());
      tp.push_back(r["tan_phi_inf"]);
    }
    if (usable(r, {"gamma_per_s", "flow_height_m"})) {
      hs.push_back(r["flow_height_m"]);
      gs.push_back(r["gamma_per_s"]);
    }
  }
  std::optional<LinearFit> gamma_line;
  try {
    const LinearFit f = fit_line(hw, tp);
    out["fits"]["tan_phi_vs_h_over_w"] = {
        {"mu_i", f.intercept},           {"mu_w", f.slope}, {"mu_i_stderr", f.intercept_stderr},
        {"mu_w_stderr", f.slope_stderr}, {"r2", f.r2},      {"runs", f.n}};
  } catch (const std::invalid_argument& e) {
    out["fits"]["tan_phi_vs_h_over_w"] = {{"error", e.what()}};
  }
  try {
    gamma_line = fit_line(hs, gs);
    out["fits"]["gamma_vs_h"] = {{"intercept_per_s", gamma_line->intercept},
                                 {"slope_per_m_s", gamma_line->slope},
                                 {"r2", gamma_line->r2},
                                 {"runs", gamma_line->n}};
  } catch (const std::invalid_argument& e) {
    out["fits"]["gamma_vs_h"] = {{"error", e.what()}};
  }
  return gamma_line;
}

// sweep.csv: the swept keys, then tau, phi_inf, h, gamma, R^2, folder and error per run.
void write_sweep_csv(const std::string& out_dir, const std::vector<nlohmann::json>& rows,
                     const std::vector<std::string>& keys) {
  std::ostringstream csv;
  for (const auto& k : keys)
    csv << k << ",";
  csv << "tau_s,phi_inf_deg,flow_height_m,gamma_per_s,growth_r2,dir,error\n";
  auto cell = [](const nlohmann::json& r, const char* k) {
    return r.contains(k) && r[k].is_number() ? fmt::format("{:.6g}", r[k].get<double>())
                                             : std::string();
  };
  for (const auto& r : rows) {
    for (const auto& k : keys)
      csv << (r.contains("set") ? r["set"].value(k, std::string()) : std::string()) << ",";
    csv << cell(r, "tau_s") << "," << cell(r, "phi_inf_deg") << "," << cell(r, "flow_height_m")
        << "," << cell(r, "gamma_per_s") << "," << cell(r, "growth_r2") << ","
        << r["dir"].get<std::string>() << ","
        << (r.contains("error") ? csv_quoted(r["error"].get<std::string>()) : std::string())
        << "\n";
  }
  write_file_atomically(out_dir + "/sweep.csv", csv.str(), "the sweep table");
}

} // namespace

nlohmann::json run_sweep_runs(const std::string& out_dir, const std::vector<SweepRun>& runs,
                              const std::vector<std::string>& keys, const SweepOptions& o) {
  Mpi mpi;
  // Check every run's scene before running any (a bad value fails at once).
  for (const auto& r : runs)
    (void)load_scene(r.scene, r.sets);
  fs::create_directories(out_dir);
  const auto gathered = mpi.gather(json_text(run_my_share(mpi, out_dir, runs, o), -1));
  if (mpi.rank != 0) return {};

  std::vector<nlohmann::json> rows(runs.size());
  for (const auto& text : gathered)
    for (const auto& r : nlohmann::json::parse(text))
      rows[r["index"].get<std::size_t>()] = r;
  nlohmann::json out;
  out["keys"] = keys;
  out["ranks"] = mpi.size;
  out["dir"] = out_dir;
  out["runs"] = rows;
  out["failed_runs"] = std::count_if(
      rows.begin(), rows.end(), [](const nlohmann::json& r) { return r.value("failed", false); });
  const std::optional<LinearFit> gamma_line = fit_relations(rows, out);
  write_json_atomically(out_dir + "/sweep.json", out);
  write_sweep_csv(out_dir, rows, keys);
  std::vector<render::RunPoint> pts;
  for (const auto& r : rows)
    if (usable(r, {"tau_s", "tan_phi_inf", "gamma_per_s", "flow_height_m"}))
      pts.push_back({r["tau_s"].get<double>(), r["tan_phi_inf"].get<double>(),
                     r["gamma_per_s"].get<double>(), r["flow_height_m"].get<double>()});
  if (!pts.empty()) {
    render::Canvas canvas(1024, 640);
    render::tau_phi_figure(canvas, pts, out_dir + "/tau_phi.png");
    render::gamma_h_figure(canvas, pts, gamma_line, out_dir + "/gamma_h.png");
  }
  return out;
}

} // namespace hf
