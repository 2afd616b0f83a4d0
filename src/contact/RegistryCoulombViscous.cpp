#include "contact/RegistryDispatch.hpp"
#include "contact/tangential/TangentialCoulombViscous.hpp"

namespace hf {
std::unique_ptr<ContactPass> make_pass_coulomb_viscous(const ContactChoice& c,
                                                       const ContactParameters& p, bool periodic,
                                                       bool walls) {
  return registry_detail::dispatch<TangentialCoulombViscous>(
      c, p, periodic, walls, [](TangentialCoulombViscous::Params& t, const ContactParameters& q) {
        t.mu = q.mu;
        t.damping_ratio = q.tangential_damping_ratio;
      });
}
} // namespace hf
