#include "contact/RegistryDispatch.hpp"
#include "contact/tangential/TangentialCundallStrack.hpp"

namespace hf {
std::unique_ptr<ContactPass> make_pass_cundall_strack(const ContactChoice& c,
                                                      const ContactParameters& p, bool periodic,
                                                      bool walls) {
  return registry_detail::dispatch<TangentialCundallStrack>(
      c, p, periodic, walls, [](TangentialCundallStrack::Params& t, const ContactParameters& q) {
        t.k_t = q.k_t;
        t.mu = q.mu;
        t.damping_ratio = q.tangential_damping_ratio;
      });
}
} // namespace hf
