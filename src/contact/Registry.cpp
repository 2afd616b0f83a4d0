#include "contact/Registry.hpp"

#include "contact/PairKernel.hpp"

#include <cmath>

namespace hf {

double normal_damping(const ContactChoice& c, const ContactParameters& p, double m_eff) {
  return c.damping == DampingKind::restitution ? 2.0 * p.zeta * std::sqrt(p.k_n * m_eff)
                                               : p.gamma_n * m_eff;
}

std::unique_ptr<ContactPass> make_contact_pass(const ContactChoice& choice,
                                               const ContactParameters& params, bool periodic,
                                               bool walls) {
  switch (choice.tangential) {
  case TangentialKind::none:
    return make_pass_no_tangential(choice, params, periodic, walls);
  case TangentialKind::linear_nohistory:
    return make_pass_coulomb_viscous(choice, params, periodic, walls);
  case TangentialKind::linear_history:
    return make_pass_cundall_strack(choice, params, periodic, walls);
  }
  return nullptr;
}

std::string pair_kernel_name() {
  return PairKernel::name;
}

std::string to_string(DampingKind k) {
  return k == DampingKind::restitution ? "restitution" : "mass_scaled";
}
std::string to_string(TangentialKind k) {
  switch (k) {
  case TangentialKind::none:
    return "none";
  case TangentialKind::linear_nohistory:
    return "linear_nohistory";
  case TangentialKind::linear_history:
    return "linear_history";
  }
  return "?";
}
std::string to_string(RollingKind k) {
  return k == RollingKind::none              ? "none"
         : k == RollingKind::constant_torque ? "constant_torque"
                                             : "spring_dashpot";
}

} // namespace hf
