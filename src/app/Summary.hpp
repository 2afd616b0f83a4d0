#pragma once
#include <nlohmann/json.hpp>

#include <string>

namespace hf {
// JSON text in which bytes that are not UTF-8 (a path on Linux may hold any)
// become U+FFFD instead of an exception from nlohmann::json.
std::string json_text(const nlohmann::json& j, int indent = 2);
// Writes JSON to path atomically (temporary file, then rename), so a reader
// never sees half a file.
void write_json_atomically(const std::string& path, const nlohmann::json& j);
// The threads a run's summary.json says it used: "2", or "1-2" when it ran
// on fewer while other processes kept cores busy (core/CoreShare).
std::string threads_used(const nlohmann::json& summary);
} // namespace hf
