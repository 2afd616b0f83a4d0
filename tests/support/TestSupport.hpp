#pragma once
#include "app/RunCommand.hpp"
#include "scene/Build.hpp"
#include "sim/Simulation.hpp"

#include <memory>

#include <string>
#include <vector>

namespace hf::test {

// scenes/<name>.toml, or <name>.toml for an absolute name.
std::string scene_path(const std::string& name);
// Runs a scene in-process with overrides; returns summary.json's content.
nlohmann::json run(const std::string& scene, const std::vector<std::string>& sets = {},
                   int threads = 0, std::int64_t steps = 0);
BuiltScene build_scene(const std::string& scene, const std::vector<std::string>& sets = {});

// Hand-built grains in a channel as [channel] builds one: gravity tilted by
// theta_deg in the channel frame, side walls y = 0 ("side_y0") and y = gap
// ("side_yW"); a gap of 0 leaves gravity and walls out. A soft linear contact
// (k_n = 1e3 N/m), dt = 1e-6 s: for measuring states, not for running them.
std::unique_ptr<Simulation> channel_simulation(ParticleStore grains, double theta_deg, double gap);

std::string slurp(const std::string& path); // a whole file, "" if absent

struct CommandResult {
  int exit_code;
  std::string out, err;
};
// Runs the heapflow binary with arguments (shell-quoted by the caller).
CommandResult heapflow(const std::string& args);
// Runs any shell command line the same way.
CommandResult command(const std::string& line);

} // namespace hf::test
