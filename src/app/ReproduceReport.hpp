#pragma once
// What `heapflow reproduce` writes from a study's results (app/ReproducePlan.hpp):
// RESULTS/claims.json, RESULTS/points.csv, the figures RESULTS/fig2b.png,
// fig4a.png, fig4b.png (fig5_<point>.png are drawn as the runs finish),
// OUT/report.html and, with --doc, the Markdown page.
#include "app/ReproduceCommand.hpp"
#include "app/ReproducePlan.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace hf {

void write_reproduce_outputs(const ReproPlan& plan, const nlohmann::json& study,
                             const std::string& results, const ReproduceOptions& options);

// OUT/report.html and the Markdown page (app/ReproduceDoc.cpp).
void write_reproduce_html(const ReproPlan& plan, const nlohmann::json& claims,
                          const nlohmann::json& study, const std::string& results,
                          const std::string& command, const std::string& html);
void write_reproduce_markdown(const ReproPlan& plan, const nlohmann::json& claims,
                              const nlohmann::json& study, const std::string& results,
                              const std::string& md);

// The "mean +- standard error (n)" text of one quantity of a point's
// ensemble, scaled by `k` (units), or "-" when no seed has it.
std::string mean_text(const nlohmann::json& point, const std::string& quantity, double k,
                      int digits);

} // namespace hf
