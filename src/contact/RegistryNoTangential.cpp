#include "contact/RegistryDispatch.hpp"
#include "contact/tangential/TangentialNone.hpp"

namespace hf {
std::unique_ptr<ContactPass> make_pass_no_tangential(const ContactChoice& c,
                                                     const ContactParameters& p, bool periodic,
                                                     bool walls) {
  return registry_detail::dispatch<TangentialNone>(
      c, p, periodic, walls, [](TangentialNone::Params&, const ContactParameters&) {});
}
} // namespace hf
