#include "app/ReproduceReport.hpp"

#include "app/HtmlReport.hpp"
#include "io/AtomicFile.hpp"

#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace hf {
namespace {
namespace fs = std::filesystem;

std::string wall_text(const nlohmann::json& claims) {
  if (!claims.contains("sittings")) return "no sitting recorded (the runs were made before)";
  const auto& s = claims["sittings"];
  const double total = s.value("total_elapsed_s", 0.0);
  return fmt::format("{} h {:02d} min over {} sitting{}", int(total / 3600),
                     int(std::fmod(total, 3600) / 60), s["sittings"].size(),
                     s["sittings"].size() == 1 ? "" : "s");
}

// The paper's claim beside each figure (Taberlet et al., sections 2 to 4).
struct FigureText {
  const char* file;
  const char* title;
  const char* paper;
};
constexpr FigureText kFigures[] = {
    {"fig2b.png", "Fig. 2b: A_t against t, semi-log inset",
     "the evolution follows 1 - exp(-t/tau); the semi-log insets are straight"},
    {"fig4a.png", "Fig. 4a: tau against tan(phi_inf)",
     "for a given phi_inf, tau decreases with increasing W; for a given W, tau decreases with "
     "increasing phi_inf"},
    {"fig4b.png", "Fig. 4b: gamma = 1/tau against h",
     "gamma is a linear function of h, with no saturation up to h of about 50 d"},
};

// A table's cells, written out as Markdown for the page or HTML for the report.
struct Table {
  std::vector<std::string> head;
  std::vector<std::vector<std::string>> rows;
};

Table points_cells(const nlohmann::json& study) {
  Table t{{"point", "role", "W [R]", "Q_in [/s/mm]", "seeds", "tau [s]", "phi_inf [deg]", "h [mm]",
           "gamma [1/s]", "v_surface [cm/s]", "v_up [cm/s]"},
          {}};
  for (const auto& p : study["points"])
    t.rows.push_back(
        {p["name"].get<std::string>(), p["role"].get<std::string>(),
         fmt::format("{:g}", p["width_m"].get<double>() / 0.004),
         fmt::format("{:g}", p["rate_per_mm"].get<double>()),
         fmt::format("{} of {}", p["ensemble"]["seeds"].size(), p["seeds_planned"].get<int>()),
         mean_text(p, "tau_s", 1, 2), mean_text(p, "phi_inf_deg", 1, 1),
         mean_text(p, "flow_height_m", 1000, 1), mean_text(p, "gamma_per_s", 1, 3),
         mean_text(p, "v_surface_m_per_s", 100, 1), mean_text(p, "v_up_m_per_s", 100, 1)});
  return t;
}

Table claims_cells(const nlohmann::json& claims) {
  Table t{{"claim", "paper", "measured", "verdict"}, {}};
  for (const auto& c : claims["claims"])
    t.rows.push_back({c["claim"].get<std::string>(), c["paper"].get<std::string>(),
                      c["measured"].get<std::string>(), c["verdict"].get<std::string>()});
  return t;
}

std::string markdown(const Table& t, std::size_t bold_column = SIZE_MAX) {
  std::string out = "|", rule = "|";
  for (const auto& h : t.head) {
    out += " " + h + " |";
    rule += "---|";
  }
  out += "\n" + rule + "\n";
  for (const auto& r : t.rows) {
    out += "|";
    for (std::size_t c = 0; c < r.size(); ++c)
      out += c == bold_column ? " **" + r[c] + "** |" : " " + r[c] + " |";
    out += "\n";
  }
  return out;
}

std::string html(const Table& t, std::size_t bold_column = SIZE_MAX) {
  std::string out = "<table><tr>";
  for (const auto& h : t.head)
    out += "<th>" + html_escape(h) + "</th>";
  out += "</tr>\n";
  for (const auto& r : t.rows) {
    out += "<tr>";
    for (std::size_t c = 0; c < r.size(); ++c)
      out += c == bold_column ? "<td><b>" + html_escape(r[c]) + "</b></td>"
                              : "<td>" + html_escape(r[c]) + "</td>";
    out += "</tr>\n";
  }
  return out + "</table>\n";
}

std::string missing_text(const nlohmann::json& claims) {
  if (claims["missing"].empty()) return "Every planned run finished.";
  std::string s = fmt::format("**Incomplete:** {} planned run(s) have no result yet (",
                              claims["missing"].size());
  for (std::size_t k = 0; k < claims["missing"].size(); ++k)
    s += (k ? ", " : "") + claims["missing"][k].get<std::string>();
  return s + "); run the command again to go on. The verdicts use the runs that finished.";
}

// "Run lengths: ..." with each point's simulated time, when the plan says why.
std::string run_lengths_text(const ReproPlan& plan) {
  if (plan.length_reason.empty()) return "";
  std::string s = "Run lengths (simulated): ";
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    std::string length = "the scene's";
    for (const auto& set : plan.points[k].sets)
      if (set.rfind("time.duration=", 0) == 0) length = set.substr(14) + " s";
    s += fmt::format("{}{} {}", k ? ", " : "", plan.points[k].name, length);
  }
  return s + ": " + plan.length_reason + ".\n\n";
}

// Markdown's ** markers dropped, for the HTML page.
std::string without_bold(std::string s) {
  for (std::size_t at; (at = s.find("**")) != std::string::npos;)
    s.erase(at, 2);
  return s;
}

} // namespace

void write_reproduce_markdown(const ReproPlan& plan, const nlohmann::json& claims,
                              const nlohmann::json& study, const std::string& results,
                              const std::string& md) {
  const std::string rel = fs::relative(results, fs::absolute(md).parent_path()).string();
  std::ostringstream o;
  o << "<!-- generated by `heapflow reproduce" << (plan.mode == "quick" ? " --quick" : "")
    << "`: do not edit by hand -->\n# Reproducing the paper (" << plan.mode << " mode)\n\n"
    << "Generated by `heapflow reproduce" << (plan.mode == "quick" ? " --quick" : "")
    << " --results " << rel << " --doc " << fs::path(md).filename().string()
    << "` (docs/analysis.md says how each quantity is measured). Wall time on 2 cores: "
    << wall_text(claims) << ". " << missing_text(claims) << "\n\n"
    << "Each point is an ensemble of seeds run side by side, one thread each; a value is the "
       "mean over the seeds +- its standard error (n seeds with it; a wave speed counts only "
       "the seeds where its family was detected and resolved).\n\n";
  o << "Cost levers (`--set` on every run): `";
  for (std::size_t k = 0; k < plan.levers.size(); ++k)
    o << (k ? "`, `" : "") << plan.levers[k];
  o << "`: " << plan.lever_reason << ". The stiffness check below runs the paper's k_n.\n\n"
    << run_lengths_text(plan) << "## Verdicts\n\n"
    << markdown(claims_cells(claims), 3) << "\n## Points\n\n"
    << markdown(points_cells(study)) << "\nPer run: `" << rel
    << "/<point>/seed_<s>/analysis.json` and `run.json`; the table: `" << rel
    << "/points.csv`; the verdicts: `" << rel << "/claims.json`.\n\n## Figures\n\n";
  for (const auto& f : kFigures)
    if (fs::exists(fs::path(results) / f.file))
      o << "### " << f.title << "\n\nThe paper: " << f.paper << ".\n\n![" << f.title << "](" << rel
        << "/" << f.file << ")\n\n";
  for (const auto& p : plan.points)
    if (fs::exists(fs::path(results) / ("fig5_" + p.name + ".png")))
      o << "### Fig. 5: space-time diagram of h(x, t) - <h>(x), " << p.name
        << "\n\nThe paper: narrow lines moving down at v_surface = 82 cm/s and wide stripes moving "
           "up at v_up = 11.8 cm/s. Drawn from run.h5 as the run finished (seed "
        << p.first_seed << "; run.h5 is not committed).\n\n![Fig. 5](" << rel << "/fig5_" << p.name
        << ".png)\n\n";
  write_file_atomically(md, o.str(), "the reproduction page");
}

void write_reproduce_html(const ReproPlan& plan, const nlohmann::json& claims,
                          const nlohmann::json& study, const std::string& results,
                          const std::string& command, const std::string& path) {
  std::string figs;
  for (const auto& f : kFigures)
    if (fs::exists(fs::path(results) / f.file))
      figs += fmt::format("<h3>{}</h3><p>The paper: {}.</p>\n", f.title, f.paper) +
              html_figure((fs::path(results) / f.file).string(), f.file);
  for (const auto& p : plan.points) {
    const fs::path png = fs::path(results) / ("fig5_" + p.name + ".png");
    if (fs::exists(png))
      figs += fmt::format("<h3>Fig. 5: {}</h3>\n", p.name) +
              html_figure(png.string(), png.filename().string());
  }
  std::string levers;
  for (const auto& l : plan.levers)
    levers += (levers.empty() ? "" : ", ") + l;
  const std::string page =
      html_page_start("heapflow reproduce (" + plan.mode + ")") +
      fmt::format("<h1>The paper's claims against heapflow ({} mode)</h1>\n"
                  "<p>Made by <code>{}</code>. Wall time: {}. {}</p>\n"
                  "<p>Cost levers on every run: <code>{}</code>: {}.</p>\n<h2>Verdicts</h2>\n",
                  html_escape(plan.mode), html_escape(command), html_escape(wall_text(claims)),
                  html_escape(without_bold(missing_text(claims))), html_escape(levers),
                  html_escape(plan.lever_reason)) +
      html(claims_cells(claims), 3) +
      "<h2>Points</h2>\n<p>Each value is the mean over the seeds &plusmn; its standard error "
      "(n seeds with it; a wave speed counts only the seeds where its family was detected and "
      "resolved). Per run: <code>" +
      html_escape(results) + "/&lt;point&gt;/seed_&lt;s&gt;/analysis.json</code>.</p>\n" +
      html(points_cells(study)) + "<h2>Figures</h2>\n" + figs + html_page_end();
  write_file_atomically(path, page, "the report");
}

} // namespace hf
