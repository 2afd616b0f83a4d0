#pragma once
#include <nlohmann/json.hpp>

#include <string>

namespace hf {
// Writes JSON to path atomically (temporary file, then rename), so a reader
// never sees half a file.
void write_json_atomically(const std::string& path, const nlohmann::json& j);
} // namespace hf
