#pragma once
// Final over initial speed of one grain (slide-to-roll: 5/7 for a solid sphere
// that ends rolling without slipping), and its final slip speed at the contact
// with the plane below, |v - w x (-R e_z)| relative to the initial speed.
#include "observe/Observer.hpp"

#include <limits>

namespace hf {

class SpeedRatioObserver final : public Observer {
public:
  explicit SpeedRatioObserver(std::int64_t id) : m_id(id) {}
  std::int64_t interval() const override { return std::numeric_limits<std::int64_t>::max(); }
  void observe(const Simulation& sim) override;
  void results(const Simulation& sim, Results& out) const override;
  std::string name() const override { return "speed_ratio"; }

private:
  std::int64_t m_id;
  double m_initial_speed = -1;
};

} // namespace hf
