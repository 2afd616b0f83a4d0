#pragma once
#include <nlohmann/json.hpp>

#include <string>

namespace hf {
// Writes JSON to path atomically (temporary file, then rename), so a reader
// never sees half a file.
void write_json_atomically(const std::string& path, const nlohmann::json& j);
// The threads a run's summary.json says it used: "2", or "1-2" when it ran
// on fewer while other processes kept cores busy (core/CoreShare).
std::string threads_used(const nlohmann::json& summary);
} // namespace hf
