#pragma once
// What render/ needs to know of a scene: walls, gravity and the box that holds
// it, read from run.h5 /scene/resolved (heapflow info --json, "geometry").
#include <array>
#include <string>
#include <vector>

namespace hf::render {

struct WallPlane {
  std::string name;
  std::array<double, 3> point{}, normal{}; // [m], unit normal into the domain
};

struct SceneGeometry {
  std::array<double, 3> gravity{0, 0, -9.81}; // [m/s^2]
  std::vector<WallPlane> walls;
  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0}; // extent [m]
  bool has_extent = false;
};

// Parses the JSON of /scene/resolved; throws std::runtime_error if malformed.
SceneGeometry parse_scene_geometry(const std::string& resolved_json);

} // namespace hf::render
