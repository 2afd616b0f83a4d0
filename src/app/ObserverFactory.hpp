#pragma once
#include "observe/Observer.hpp"
#include "observe/SeriesStore.hpp"
#include "scene/SceneSpec.hpp"

#include <memory>
#include <vector>

namespace hf {
// Observers that record series write them into `series`, which must outlive them.
std::vector<std::unique_ptr<Observer>> make_observers(const SceneSpec& scene, const Simulation& sim,
                                                      SeriesStore& series);
} // namespace hf
