#pragma once
// `heapflow reproduce [--quick]`: runs the scenes behind the paper's Figs. 2
// to 5 as a sweep over Q_in and W, and writes a report setting each of the
// paper's claims beside the measured result (DIR/report.html, DIR/claims.json).
#include <nlohmann/json.hpp>

#include <string>

namespace hf {

struct ReproduceOptions {
  bool quick = false; // ssh_quick variants (minutes) instead of the paper's channels (hours)
  std::string out = "reproduce";
  int threads = 0;
};

nlohmann::json run_reproduce(const ReproduceOptions& options);

} // namespace hf
