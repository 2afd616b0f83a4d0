#include "support/TestSupport.hpp"

#include "contact/Registry.hpp"
#include "contact/Restitution.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <sys/wait.h>

namespace hf::test {

std::string scene_path(const std::string& name) {
  if (!name.empty() && name.front() == '/') return name + ".toml";
  return std::string(HEAPFLOW_SOURCE_DIR) + "/scenes/" + name + ".toml";
}

nlohmann::json run(const std::string& scene, const std::vector<std::string>& sets, int threads,
                   std::int64_t steps) {
  RunOptions o;
  o.scene = scene_path(scene);
  o.sets = sets;
  o.threads = threads;
  o.steps = steps;
  o.progress = false;
  return run_scene(o);
}

BuiltScene build_scene(const std::string& scene, const std::vector<std::string>& sets) {
  return build(load_scene(scene_path(scene), sets));
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CommandResult heapflow(const std::string& args) {
  return command(std::string(HEAPFLOW_BINARY) + " " + args);
}

CommandResult command(const std::string& line) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("hf_cmd_" + std::to_string(::getpid()) + "_" + std::to_string(std::rand()));
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "out").string(), err = (dir / "err").string();
  const std::string cmd = line + " > " + out + " 2> " + err + " < /dev/null";
  const int status = std::system(cmd.c_str());
  CommandResult r{WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), slurp(out),
                  slurp(err)};
  std::filesystem::remove_all(dir);
  return r;
}

std::unique_ptr<Simulation> channel_simulation(ParticleStore grains, double theta_deg, double gap) {
  SimulationSetup setup;
  setup.particles = std::move(grains);
  if (gap > 0) {
    const double t = theta_deg * std::numbers::pi / 180;
    setup.gravity = 9.81 * Vec3(std::sin(t), 0, -std::cos(t));
    setup.walls.push_back(Plane{Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3::Zero(), "side_y0"});
    setup.walls.push_back(Plane{Vec3(0, gap, 0), Vec3(0, -1, 0), Vec3::Zero(), "side_yW"});
  }
  setup.dt = 1e-6;
  setup.skin = 1e-4;
  ContactInputs in = contact_defaults();
  in.set("k_n", 1e3);
  in.set("restitution", restitution_from_damping_ratio(0.3)); // zeta = 0.3
  setup.contact = make_contact_pass(ContactChoice{}, in, false, false);
  return std::make_unique<Simulation>(std::move(setup));
}

} // namespace hf::test
