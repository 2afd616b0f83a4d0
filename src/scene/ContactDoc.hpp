#pragma once
// docs/scene-format.md's contact tables, written from the models'
// declarations (contact/ModelDecl.hpp): `heapflow models` prints them and
// `heapflow models --update FILE` rewrites them in place; a test checks that
// the file holds what the declarations give.
#include <string>

namespace hf {

// The [contact] keys and the models, as markdown tables.
std::string contact_tables_markdown();
// The contact models' keys of a [[materials]] table, as a markdown table.
std::string material_keys_markdown();
// `text` with the blocks between "<!-- contact-models:NAME -->" and
// "<!-- contact-models:end -->" (NAME = contact, materials) rewritten.
// Throws std::runtime_error if a marker is missing.
std::string with_contact_tables(const std::string& text);

} // namespace hf
