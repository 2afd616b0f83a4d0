#include "app/Summary.hpp"

#include "io/AtomicFile.hpp"

#include <filesystem>
#include <string>

namespace hf {

std::string json_text(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

void write_json_atomically(const std::string& path, const nlohmann::json& j) {
  write_file_atomically(path, json_text(j) + "\n", std::filesystem::path(path).filename().string());
}

std::string threads_used(const nlohmann::json& summary) {
  const int most = summary.value("threads", 0);
  const int fewest = summary.value("threads_fewest", most);
  return fewest < most ? std::to_string(fewest) + "-" + std::to_string(most) : std::to_string(most);
}

} // namespace hf
