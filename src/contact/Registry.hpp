#pragma once
// Scene keywords -> one instantiated ContactForcePass, chosen once at build time.
#include "contact/ContactPass.hpp"

#include <memory>
#include <string>
#include <vector>

namespace hf {

enum class DampingKind { restitution, mass_scaled };
enum class TangentialKind { none, linear_nohistory, linear_history };
enum class RollingKind { none, constant_torque, spring_dashpot };

struct ContactChoice {
  bool clip_normal = false;
  DampingKind damping = DampingKind::restitution;
  TangentialKind tangential = TangentialKind::none;
  RollingKind rolling = RollingKind::none;
};

// Resolved SI parameters of the one contact law a scene uses.
struct ContactParameters {
  double k_n = 0;                        // normal stiffness [N/m]
  double zeta = 0;                       // damping ratio, restitution damping [-]
  double gamma_n = 0;                    // mass-scaled damping, c_n = gamma_n m* [1/s]
  double mu = 0;                         // friction coefficient [-]
  double k_t = 0;                        // tangential stiffness [N/m], linear_history
  double tangential_damping_ratio = 0.5; // c_t / c_n [-]
  double mu_r = 0;                       // rolling friction coefficient [-], any rolling model
  double rolling_damping_ratio = 0.3;    // eta_r [-], spring_dashpot
};

// Normal damping coefficient c_n [kg/s] for a contact of reduced mass m_eff.
double normal_damping(const ContactChoice& c, const ContactParameters& p, double m_eff);

std::unique_ptr<ContactPass> make_contact_pass(const ContactChoice& choice,
                                               const ContactParameters& params, bool periodic,
                                               bool walls);

// Per tangential model (one translation unit each, so they compile in parallel).
std::unique_ptr<ContactPass> make_pass_no_tangential(const ContactChoice&, const ContactParameters&,
                                                     bool, bool);
std::unique_ptr<ContactPass> make_pass_coulomb_viscous(const ContactChoice&,
                                                       const ContactParameters&, bool, bool);
std::unique_ptr<ContactPass> make_pass_cundall_strack(const ContactChoice&,
                                                      const ContactParameters&, bool, bool);

// The pair pass's kernel in this build: "avx512", "avx2" or "scalar"
// (contact/PairKernel.hpp; the results are the same with any).
std::string pair_kernel_name();

std::string to_string(DampingKind k);
std::string to_string(TangentialKind k);
std::string to_string(RollingKind k);

} // namespace hf
