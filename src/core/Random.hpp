#pragma once
#include <cstdint>
#include <random>

namespace hf {

// Seeded generator whose numbers are the same on every platform: the engine is
// std::mt19937_64 (fully specified by the standard); the conversion to doubles is
// done here because std::uniform_real_distribution is implementation-defined.
class Random {
public:
  explicit Random(std::uint64_t seed) : m_engine(seed) {}
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(m_engine() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  std::mt19937_64& engine() { return m_engine; }
  const std::mt19937_64& engine_const() const { return m_engine; }

private:
  std::mt19937_64 m_engine;
};

} // namespace hf
