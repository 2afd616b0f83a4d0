#pragma once
// Expands the runtime choices that remain (clipping, damping form, periodic
// images, walls) into template arguments. Included by the Registry*.cpp files.
#include "contact/ContactForcePass.hpp"
#include "contact/Registry.hpp"
#include "contact/damping/DampingMassScaled.hpp"
#include "contact/damping/DampingRestitution.hpp"
#include "contact/normal/NormalHooke.hpp"
#include "contact/rolling/RollingConstantTorque.hpp"
#include "contact/rolling/RollingSpringDashpot.hpp"

#include <cmath>

namespace hf::registry_detail {

template <class Law> typename Law::Params base_params(const ContactParameters& p) {
  typename Law::Params out{};
  out.normal.k_n = p.k_n;
  if constexpr (std::is_same_v<typename Law::DampingModel, DampingRestitution>)
    out.damping.two_zeta_sqrt_kn = 2.0 * p.zeta * std::sqrt(p.k_n);
  else
    out.damping.gamma_n = p.gamma_n;
  return out;
}

template <class Law>
std::unique_ptr<ContactPass> with_geometry(const typename Law::Params& p, bool periodic,
                                           bool walls) {
  if (periodic && walls) return std::make_unique<ContactForcePass<Law, true, true>>(p);
  if (periodic) return std::make_unique<ContactForcePass<Law, true, false>>(p);
  if (walls) return std::make_unique<ContactForcePass<Law, false, true>>(p);
  return std::make_unique<ContactForcePass<Law, false, false>>(p);
}

// SetTangential(params&, const ContactParameters&) fills the tangential role.
template <class Tangential, class SetTangential>
std::unique_ptr<ContactPass> dispatch(const ContactChoice& c, const ContactParameters& p,
                                      bool periodic, bool walls, SetTangential set) {
  auto build = [&]<class Normal, class Damping, class Rolling>() {
    using Law = ContactLaw<Normal, Damping, Tangential, Rolling>;
    auto params = base_params<Law>(p);
    set(params.tangential, p);
    if constexpr (Rolling::enabled) params.rolling.mu_r = p.mu_r;
    if constexpr (std::is_same_v<Rolling, RollingSpringDashpot>) {
      params.rolling.k_r_per_r2 = 2.25 * p.k_n * p.mu_r * p.mu_r; // k_r / R*^2, Ai et al. 2011
      params.rolling.eta_r = p.rolling_damping_ratio;
    }
    return with_geometry<Law>(params, periodic, walls);
  };
  auto with_rolling = [&]<class Normal, class Damping>() {
    if (c.rolling == RollingKind::constant_torque)
      return build.template operator()<Normal, Damping, RollingConstantTorque>();
    if (c.rolling == RollingKind::spring_dashpot)
      return build.template operator()<Normal, Damping, RollingSpringDashpot>();
    return build.template operator()<Normal, Damping, RollingNone>();
  };
  const bool restitution = c.damping == DampingKind::restitution;
  if (c.clip_normal)
    return restitution ? with_rolling.template operator()<NormalHookeClipped, DampingRestitution>()
                       : with_rolling.template operator()<NormalHookeClipped, DampingMassScaled>();
  return restitution ? with_rolling.template operator()<NormalHooke, DampingRestitution>()
                     : with_rolling.template operator()<NormalHooke, DampingMassScaled>();
}

} // namespace hf::registry_detail
