#pragma once
// Scene keywords -> one instantiated ContactForcePass, chosen once at build
// time. The models are those whose headers register themselves
// (HF_CONTACT_MODEL, contact/ModelDecl.hpp); CMake lists them per role.
#include "contact/ContactPass.hpp"
#include "contact/ModelDecl.hpp"

#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace hf {

// The chosen model of each role, by its keyword; the normal model also by
// whether it clips the total force at zero (contact.clip_normal).
struct ContactChoice {
  std::string normal = "hooke";
  bool clip_normal = false;
  std::string damping = "restitution";
  std::string tangential = "none";
  std::string rolling = "none";
  // The pair pass's law in float over double positions and sums
  // ([numerics] precision = "mixed"; docs/precision.md).
  bool mixed_precision = false;
};

// Every registered model of a role, in registration order.
std::span<const ModelInfo> contact_models(Role role);
// The model of `role` called `keyword` (and, for a normal model, clipping or
// not), or null.
const ModelInfo* find_contact_model(Role role, std::string_view keyword, bool clips = false);
const char* role_key(Role role); // "normal", "damping", "tangential", "rolling"

// Every declared [contact] key with a default, at its default: what a
// program that builds a law without a scene starts from (tests, benches).
ContactInputs contact_defaults();

// The pass for a choice the loader validated (a choice no registered model
// combination serves throws std::logic_error). The inputs hold every
// parameter the chosen models declare.
std::unique_ptr<ContactPass> make_contact_pass(const ContactChoice& choice,
                                               const ContactInputs& inputs, bool periodic,
                                               bool walls);

// The pair pass's kernel in this build: "avx512", "avx2" or "scalar"
// (contact/PairKernel.hpp; the results are the same with any).
std::string pair_kernel_name();

} // namespace hf
