#pragma once
// The parts of build() for the inclined channel: its walls, the rough base,
// the hopper and the outlet (scene/Build.cpp calls these).
#include "boundary/BoundaryOperator.hpp"
#include "core/Plane.hpp"
#include "scene/SceneSpec.hpp"

#include <memory>
#include <vector>

namespace hf {

// Index of a material by name; InputError naming where and key if undefined.
std::uint16_t material_index(const SceneSpec& s, const std::string& name, const std::string& where,
                             const std::string& key);

// The scene's [[walls]] followed by the channel's base, side and end walls.
std::vector<Plane> scene_walls(const SceneSpec& s);

// Adds the rough base's frozen grains (its own seeded generator, so adding a
// base does not change the fills).
void add_rough_base(const SceneSpec& s, ParticleStore& store);

// Smallest and largest radius the hopper can insert, or {0, 0} without one.
std::pair<double, double> hopper_radius_range(const SceneSpec& s);

// The hopper's rate in particles per second over the channel's width.
double hopper_rate(const SceneSpec& s);

// Hopper first, then outlet, as the scene names them.
std::vector<std::unique_ptr<BoundaryOperator>> make_boundaries(const SceneSpec& s);

} // namespace hf
