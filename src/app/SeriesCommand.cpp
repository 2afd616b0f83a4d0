#include "app/SeriesCommand.hpp"

#include "core/Error.hpp"
#include "io/UndoLog.hpp"
#include "io/XdmfIndex.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>

namespace hf {

std::string series_table(const std::string& dir, const std::vector<std::string>& names, int every) {
  const std::string path = dir + "/series.json";
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open (is {} a run directory?)", path, dir));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
  std::string available;
  for (const auto& [k, v] : j.items())
    available += (available.empty() ? "" : ", ") + k;
  for (const auto& n : names)
    if (!j.contains(n))
      throw InputError(fmt::format("{}: no series \"{}\" (recorded: {})", path, n, available));
  // Rows follow the first series' times; the others are looked up at those times.
  const auto& t = j[names.front()]["t_s"];
  std::string out = fmt::format("{:>10}", "t_s");
  for (const auto& n : names)
    out += fmt::format(" {:>22}", n);
  out += "\n";
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (k % static_cast<std::size_t>(every) != 0 && k + 1 != t.size()) continue;
    const double tk = t[k].get<double>();
    out += fmt::format("{:>10.4f}", tk);
    for (const auto& n : names) {
      const auto& ts = j[n]["t_s"];
      const auto& vs = j[n]["value"];
      std::string cell = "-";
      for (std::size_t q = 0; q < ts.size(); ++q)
        if (ts[q].get<double>() == tk) {
          cell = vs[q].is_null() ? "nan" : fmt::format("{:.6g}", vs[q].get<double>());
          break;
        }
      out += fmt::format(" {:>22}", cell);
    }
    out += "\n";
  }
  return out;
}

std::string recover_run_file(const std::string& dir) {
  const std::string path = dir + "/run.h5";
  const h5::RollBack undo = h5::roll_back(path);
  if (undo == h5::RollBack::busy)
    throw RunError(path + ": a running heapflow is writing it; nothing to recover");
  // A kill in the middle of an index append can tear it: make both again.
  const std::size_t frames = rebuild_indexes(dir);
  return fmt::format(
      "{}: {}; run.xdmf indexes its {} frames", path,
      undo == h5::RollBack::undone
          ? "undid the flush a killed run left unfinished, so it holds its last flush"
          : "no unfinished flush",
      frames);
}

} // namespace hf
