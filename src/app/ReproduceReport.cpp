#include "app/ReproduceReport.hpp"

#include "analysis/GrowthFit.hpp"
#include "analysis/LinearFit.hpp"
#include "app/Summary.hpp"
#include "io/AtomicFile.hpp"
#include "render/Canvas.hpp"
#include "render/StudyFigures.hpp"

#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hf {
namespace {
namespace fs = std::filesystem;

const nlohmann::json* quantity(const nlohmann::json& point, const std::string& q) {
  const auto& e = point["ensemble"];
  if (!e.contains("quantities") || !e["quantities"].contains(q)) return nullptr;
  return &e["quantities"][q];
}

std::optional<std::pair<double, double>> mean_se(const nlohmann::json& point,
                                                 const std::string& q) {
  const auto* s = quantity(point, q);
  if (!s || !s->contains("mean")) return std::nullopt;
  return std::pair{(*s)["mean"].get<double>(), s->value("stderr", 0.0)};
}

std::string width_group(double w, double d) {
  return fmt::format("W = {:g} R", 2 * w / d);
}

// Figs. 4a and 4b from the sweep points' ensembles.
void study_figures(const nlohmann::json& study, const std::string& results, double d) {
  std::vector<render::StudyPoint> tau_phi, gamma_h;
  for (const auto& p : study["points"]) {
    if (p["role"] != "sweep") continue;
    const auto tau = mean_se(p, "tau_s"), tp = mean_se(p, "tan_phi_inf");
    const auto g = mean_se(p, "gamma_per_s"), h = mean_se(p, "flow_height_m");
    const std::string group = width_group(p["width_m"].get<double>(), d);
    if (tau && tp) tau_phi.push_back({group, tp->first, tp->second, tau->first, tau->second});
    if (g && h) gamma_h.push_back({group, h->first * 100, h->second * 100, g->first, g->second});
  }
  std::vector<double> hs, gs;
  for (const auto& r : study["rows"])
    if (r.contains("gamma_per_s") && r["gamma_per_s"].is_number() && r.contains("flow_height_m") &&
        r["flow_height_m"].is_number()) {
      hs.push_back(r["flow_height_m"].get<double>() * 100);
      gs.push_back(r["gamma_per_s"].get<double>());
    }
  std::optional<LinearFit> line;
  try {
    line = fit_line(hs, gs);
  } catch (const std::invalid_argument&) {
  }
  render::Canvas canvas(1024, 640);
  render::study_figure(canvas, "Growth time against steady slope (Fig. 4a)", "tan(phi_inf)",
                       "tau [s]", tau_phi, std::nullopt, results + "/fig4a.png");
  render::study_figure(canvas, "Exchange rate against flow height (Fig. 4b)", "h [cm]",
                       "gamma = 1/tau [1/s]", gamma_h, line, results + "/fig4b.png");
}

std::vector<std::pair<double, double>> read_growth_csv(const fs::path& f) {
  std::vector<std::pair<double, double>> out;
  std::ifstream in(f);
  std::string line;
  std::getline(in, line); // header
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    if (comma == std::string::npos) continue;
    out.emplace_back(std::stod(line.substr(0, comma)), std::stod(line.substr(comma + 1)));
  }
  return out;
}

// Fig. 2b from the committed growth.csv of each paper channel's seeds.
void growth_figure(const ReproPlan& plan, const std::string& results, double d) {
  std::vector<render::GrowthCurve> curves;
  for (const auto& p : plan.points) {
    if (!p.paper_channel) continue;
    for (int k = 0; k < p.seeds; ++k) {
      const fs::path dir =
          fs::path(results) / p.name / ("seed_" + std::to_string(p.first_seed + k));
      if (!fs::exists(dir / "growth.csv") || !fs::exists(dir / "analysis.json")) continue;
      std::ifstream in(dir / "analysis.json");
      const auto a = nlohmann::json::parse(in);
      render::GrowthCurve c;
      c.label = fmt::format("{}, Q_in = {:g} /s/mm, seed {}", width_group(p.width_m, d),
                            p.rate_per_mm, p.first_seed + k);
      for (const auto& [t, area] : read_growth_csv(dir / "growth.csv")) {
        c.t.push_back(t);
        c.area.push_back(area);
      }
      if (a.contains("growth") && a["growth"].value("converged", false)) {
        c.a_inf = a["growth"]["a_inf_m2"];
        c.tau = a["growth"]["tau_s"];
        c.t0 = a["growth"]["t0_s"];
      }
      curves.push_back(c);
    }
  }
  if (curves.empty()) return;
  render::Canvas canvas(1024, 640);
  render::growth_curves_figure(canvas, curves, results + "/fig2b.png");
}

void write_points_csv(const nlohmann::json& study, const std::string& results) {
  std::ostringstream csv;
  const std::vector<std::string> qs = {
      "tau_s",         "gamma_per_s",    "phi_inf_deg",       "tan_phi_inf",
      "flow_height_m", "q_out_kg_per_s", "v_surface_m_per_s", "v_up_m_per_s"};
  csv << "point,role,width_m,rate_per_mm,seeds";
  for (const auto& q : qs)
    csv << "," << q << "," << q << "_stderr," << q << "_n";
  csv << "\n";
  for (const auto& p : study["points"]) {
    csv << p["name"].get<std::string>() << "," << p["role"].get<std::string>() << ","
        << p["width_m"].get<double>() << "," << p["rate_per_mm"].get<double>() << ","
        << p["ensemble"]["seeds"].size();
    for (const auto& q : qs) {
      const auto* s = quantity(p, q);
      auto num = [&](const char* k) {
        return s && s->contains(k) ? fmt::format("{:.6g}", (*s)[k].get<double>()) : std::string();
      };
      csv << "," << num("mean") << "," << num("stderr") << "," << (s ? (*s)["n"].dump() : "0");
    }
    csv << "\n";
  }
  write_file_atomically(results + "/points.csv", csv.str(), "the study's points");
}

} // namespace

std::string mean_text(const nlohmann::json& point, const std::string& q, double k, int digits) {
  const auto* s = quantity(point, q);
  if (!s || !s->contains("mean")) return "-";
  const int n = (*s)["n"].get<int>();
  const double m = (*s)["mean"].get<double>() * k;
  if (!s->contains("stderr")) return fmt::format("{:.{}f} (n = {})", m, digits, n);
  return fmt::format("{:.{}f} +- {:.{}f} (n = {})", m, digits, (*s)["stderr"].get<double>() * k,
                     digits, n);
}

void write_reproduce_outputs(const ReproPlan& plan, const nlohmann::json& study,
                             const std::string& results, const ReproduceOptions& o) {
  const double d = 0.008; // the scenes' hopper grains: R = 4 mm
  nlohmann::json claims = {{"mode", plan.mode},
                           {"levers", plan.levers},
                           {"lever_reason", plan.lever_reason},
                           {"claims", study["claims"]},
                           {"missing", study["missing"]},
                           {"failed", study["failed"]}};
  if (fs::exists(results + "/sittings.json")) {
    std::ifstream in(results + "/sittings.json");
    claims["sittings"] = nlohmann::json::parse(in);
  }
  write_json_atomically(results + "/claims.json", claims);
  write_json_atomically(results + "/study.json", study);
  write_points_csv(study, results);
  study_figures(study, results, d);
  growth_figure(plan, results, d);
  write_reproduce_html(plan, claims, study, results, o.command, o.out + "/report.html");
  if (!o.doc.empty()) write_reproduce_markdown(plan, claims, study, results, o.doc);
}

} // namespace hf
