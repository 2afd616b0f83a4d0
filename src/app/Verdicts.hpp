#pragma once
// The paper's claims judged on a table of runs (`heapflow reproduce`,
// docs/analysis.md "Verdicts"). Each claim reads sweep rows (sweep.json's
// `runs`: tau_s, growth_r2, semilog_r2, tan_phi_inf, flow_height_m, width_m,
// gamma_per_s, surface_fit_residual_m, v_surface_m_per_s, v_up_m_per_s; a
// wave speed is null unless its family was detected and resolved) and gives
// one verdict: "holds", "does not hold (by how much)" or "cannot tell (why)".
// Intervals are 95 % Student-t intervals of ordinary least squares.
#include <nlohmann/json.hpp>

namespace hf {

// The paper's numbers the verdicts compare with (Taberlet et al.; mu_i and
// mu_w from the authors' earlier PRL, experiments).
struct PaperNumbers {
  double mu_i = 0.4307;    // tan 23.3 deg [-]
  double mu_w = 0.6669;    // tan 33.7 deg [-]
  double v_surface = 0.82; // [m/s], Fig. 5
  double v_up = 0.118;     // [m/s], Fig. 5
};

// A run's row from its analysis.json: the quantities above (width_m is the
// caller's: the analysis does not hold it).
nlohmann::json claim_row(const nlohmann::json& analysis);

// `diameter` is the grain diameter d [m] the flat-surface claim measures in.
nlohmann::json judge_claims(const nlohmann::json& runs, double diameter,
                            const PaperNumbers& paper = {});

} // namespace hf
