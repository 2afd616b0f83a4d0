#pragma once
// [contact] and the contact models' keys in [[materials]], read from the
// models' own declarations (contact/ModelDecl.hpp): no key is listed here.
#include "scene/SceneSpec.hpp"
#include "scene/TomlReader.hpp"

namespace hf {

// One [[materials]] table's contact-model keys (any registered model's), each
// checked against its declared range; which are required is known only once
// [contact] is read (require_material_keys).
void read_material_keys(TomlReader& m, MaterialSpec& spec);

// [contact]: the models, by keyword, and every declared key.
void read_contact(TomlReader& c, SceneSpec& s);

// Every material gives the keys the chosen models declare per material.
void require_material_keys(TomlReader& top, const SceneSpec& s);

} // namespace hf
