#pragma once
#include <toml++/toml.h>

#include <string>

namespace hf {

// Applies "a.b.c=value" to a parsed scene. The value is read as TOML (so
// 0.3, true, [0,0,1] and "text" work); a bare word is taken as a string.
// An integer path element indexes an array of tables: walls.0.normal=[0,0,1].
// Returns the key in the form error messages use ("walls[0].normal").
std::string apply_override(toml::table& scene, const std::string& assignment);

} // namespace hf
