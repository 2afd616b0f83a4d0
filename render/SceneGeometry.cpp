#include "SceneGeometry.hpp"

#include <nlohmann/json.hpp>

#include <stdexcept>

namespace hf::render {
namespace {
std::array<double, 3> vec(const nlohmann::json& j) {
  return {j.at(0), j.at(1), j.at(2)};
}
} // namespace

SceneGeometry parse_scene_geometry(const std::string& resolved_json) {
  SceneGeometry g;
  try {
    const auto j = nlohmann::json::parse(resolved_json);
    if (!j.contains("geometry")) return g; // a run written before geometry was recorded
    const auto& geo = j.at("geometry");
    g.gravity = vec(geo.at("gravity_m_per_s2"));
    for (const auto& w : geo.at("walls"))
      g.walls.push_back({w.value("name", ""), vec(w.at("point")), vec(w.at("normal"))});
    if (geo.contains("extent_m")) {
      g.lo = vec(geo.at("extent_m").at("min"));
      g.hi = vec(geo.at("extent_m").at("max"));
      g.has_extent = true;
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("run.h5 /scene/resolved: ") + e.what());
  }
  return g;
}

} // namespace hf::render
