#include "contact/Registry.hpp"

#include "contact/PairKernel.hpp"
#include "contact_models/ContactModels.hpp"

#include <array>
#include <stdexcept>

namespace hf {
namespace {

using namespace registry_detail;

template <class... M> constexpr std::array<ModelInfo, sizeof...(M)> infos(ModelList<M...>) {
  return {model_info<M>()...};
}
constexpr auto kNormal = infos(NormalModels{});
constexpr auto kDamping = infos(DampingModels{});
constexpr auto kTangential = infos(TangentialModels{});
constexpr auto kRolling = infos(RollingModels{});

} // namespace

std::span<const ModelInfo> contact_models(Role role) {
  switch (role) {
  case Role::normal:
    return kNormal;
  case Role::damping:
    return kDamping;
  case Role::tangential:
    return kTangential;
  case Role::rolling:
    return kRolling;
  }
  return {};
}

const ModelInfo* find_contact_model(Role role, std::string_view keyword, bool clips) {
  for (const ModelInfo& m : contact_models(role))
    if (keyword == m.keyword && (role != Role::normal || m.clips == clips)) return &m;
  return nullptr;
}

const char* role_key(Role role) {
  constexpr const char* keys[] = {"normal", "damping", "tangential", "rolling"};
  return keys[static_cast<int>(role)];
}

ContactInputs contact_defaults() {
  ContactInputs in;
  for (Role role : {Role::normal, Role::damping, Role::tangential, Role::rolling})
    for (const ModelInfo& m : contact_models(role))
      for (const ParamDecl& p : m.params)
        if (!p.required) in.set(p.key, p.default_value);
  return in;
}

std::unique_ptr<ContactPass> make_contact_pass(const ContactChoice& choice,
                                               const ContactInputs& inputs, bool periodic,
                                               bool walls) {
  PassPtr pass = first_of(TangentialModels{}, [&]<class T>() -> PassPtr {
    return choice.tangential == T::name ? make_pass<T>(choice, inputs, periodic, walls) : nullptr;
  });
  if (!pass)
    throw std::logic_error("contact: no registered law combines normal = " + choice.normal +
                           ", damping = " + choice.damping + ", tangential = " + choice.tangential +
                           ", rolling = " + choice.rolling);
  return pass;
}

std::string pair_kernel_name() {
  return PairKernel::name;
}

} // namespace hf
