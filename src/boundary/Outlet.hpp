#pragma once
#include "boundary/BoundaryOperator.hpp"

namespace hf {

// Removes free grains whose centre passed x > x_out (the channel's end) and
// counts them into m_out, the mass that has left [kg].
class Outlet final : public BoundaryOperator {
public:
  explicit Outlet(double x_out) : m_x_out(x_out) {}
  std::string name() const override { return "outlet"; }
  void apply(const ParticleStore& s, double time, double elapsed, BoundaryChange& c) override;
  void counters(Counters& out) const override;
  void write_state(std::ostream& out) const override;
  void read_state(std::istream& in) override;
  double x_out() const { return m_x_out; }

private:
  double m_x_out; // [m]
  std::int64_t m_removed = 0;
  double m_mass_out = 0; // [kg]
};

} // namespace hf
