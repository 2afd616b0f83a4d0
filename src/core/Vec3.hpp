#pragma once
// Small vector type for set-up code and scene data. Hot loops do not use it:
// they work on the SoA arrays of ParticleStore directly.
#include <Eigen/Core>

namespace hf {
using Vec3 = Eigen::Vector3d;
} // namespace hf
