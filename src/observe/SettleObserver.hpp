#pragma once
// Checks on a settled packing: largest speed, kinetic energy, grains outside
// the box, non-finite values, and the packing's top height.
#include "observe/Observer.hpp"

#include <limits>

namespace hf {

class SettleObserver final : public Observer {
public:
  SettleObserver(const Vec3& box_min, const Vec3& box_max) : m_min(box_min), m_max(box_max) {}
  std::int64_t interval() const override { return std::numeric_limits<std::int64_t>::max(); }
  void observe(const Simulation&) override {}
  void results(const Simulation& sim, Results& out) const override;
  std::string name() const override { return "settle"; }
  bool resumable() const override { return true; } // reads only the final state

private:
  Vec3 m_min, m_max;
};

} // namespace hf
