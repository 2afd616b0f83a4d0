#include "boundary/Outlet.hpp"

#include "core/BinaryIO.hpp"

namespace hf {

void Outlet::apply(const ParticleStore& s, double, double, BoundaryChange& c) {
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.state[i] == ParticleState::free && s.x[i] > m_x_out && !c.remove[i]) {
      c.remove[i] = 1;
      ++m_removed;
      m_mass_out += s.mass[i];
    }
}

void Outlet::counters(Counters& out) const {
  out.emplace_back("removed", static_cast<double>(m_removed));
  out.emplace_back("m_out_kg", m_mass_out);
}

void Outlet::write_state(std::ostream& out) const {
  write_pod(out, m_removed);
  write_pod(out, m_mass_out);
}
void Outlet::read_state(std::istream& in) {
  read_pod(in, m_removed);
  read_pod(in, m_mass_out);
}

} // namespace hf
