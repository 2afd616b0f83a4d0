#pragma once
#include "observe/Observer.hpp"
#include "scene/SceneSpec.hpp"

#include <memory>
#include <vector>

namespace hf {
std::vector<std::unique_ptr<Observer>> make_observers(const ObserveSpec& spec);
} // namespace hf
