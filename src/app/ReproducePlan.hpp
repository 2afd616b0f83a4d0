#pragma once
// What `heapflow reproduce` runs (docs/reproduction.md): points of the
// paper's study, each an ensemble of seeds, and the bookkeeping that lets the
// full mode run across several sittings, on another machine if need be.
//
// A point is a scene with overrides at one (W, Q_in), run at `seeds` seeds.
// Its role says what it is for: "sweep" (Figs. 2b, 4a, 4b, 5 and the
// verdicts), or a check against the sweep point `against`: "stiffness" (the
// paper's k_n instead of the softened one), "friction" (a tangential spring
// instead of the paper's springless law), "theta" and "length" (the paper's
// claim that phi_inf and h do not depend on them).
//
// Results are kept in a results folder meant to be committed: per run its
// analysis.json (and, for the paper's channels, a thinned A_t series for
// Fig. 2b); a run is done when that file exists, whatever happened to its
// run folder. sittings.json records each sitting's wall time, so the full
// mode's cost is the sum over sittings.
#include "app/RunPool.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace hf {

struct ReproPoint {
  std::string name;              // its folder, e.g. "w10_q225"
  std::string scene;             // scene name (scenes/NAME.toml)
  std::vector<std::string> sets; // overrides after the plan's levers
  double width_m = 0;            // W [m]
  double rate_per_mm = 0;        // Q_in [particles/s/mm]
  std::int64_t first_seed = 1;
  int seeds = 3;
  std::string role = "sweep"; // sweep | stiffness | friction | theta | length
  std::string against;        // for a check: the sweep point it is compared with
  bool paper_channel = false; // one of the paper's Fig. 2b channels
  // The expected wall time of one run on one thread [s]; plan_jobs starts the
  // longest first, so that the last runs of a sitting are short and no slot
  // idles for long while the other finishes (longest-processing-time first).
  double cost_s = 1;
};

struct ReproPlan {
  std::string mode;                // "quick" or "full"
  std::vector<std::string> levers; // cost levers, --set before each point's own
  std::string lever_reason;        // why these, in a sentence
  std::string length_reason;       // why the runs last as long as they do, or empty
  std::vector<ReproPoint> points;
};

ReproPlan reproduce_plan(bool quick);

// The pool jobs of a plan: one per point and seed, into OUT/<point>/seed_<s>/,
// analysed; `scene_file(name)` resolves a scene name; the costliest first.
// Jobs whose result is in `results` already are left out; a kept result made
// with other settings than the plan's (another plan's folder) is a RunError
// naming it, so that one study never mixes two plans.
std::vector<PoolJob> plan_jobs(const ReproPlan& plan, const std::string& out,
                               const std::string& results,
                               const std::function<std::string(const std::string&)>& scene_file);

// Copies a finished job's small results into RESULTS/<point>/seed_<s>/.
void keep_results(const PoolJob& job, const std::string& out, const std::string& results,
                  bool paper_channel);

// Per point: its seeds' analysis.json from `results` and their ensemble
// summary (app/Ensemble.hpp), plus the rows judge_claims reads (one per
// run of the sweep points). Missing runs are listed under "missing".
nlohmann::json collect_results(const ReproPlan& plan, const std::string& results);

// A check point against its sweep point: for each quantity, the difference
// of the means with a 95 % Welch interval; "holds" when every interval
// contains 0 (app/Verdicts.hpp's verdict strings).
nlohmann::json compare_points(const std::string& what, const nlohmann::json& point,
                              const nlohmann::json& against,
                              const std::vector<std::string>& quantities);

// The verdicts of a study (collect_results' document): judge_claims on the
// sweep's rows, then each check point against its sweep point.
nlohmann::json judge_study(const nlohmann::json& study, double diameter);

// sittings.json: appends or updates this sitting's entry (started at
// `started`, an ISO time, `elapsed_s` so far, `runs` finished) and returns
// the file's content with the total.
nlohmann::json record_sitting(const std::string& results, const std::string& started,
                              double elapsed_s, std::size_t runs, int slots);

} // namespace hf
