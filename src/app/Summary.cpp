#include "app/Summary.hpp"

#include "io/AtomicFile.hpp"

#include <filesystem>

namespace hf {

void write_json_atomically(const std::string& path, const nlohmann::json& j) {
  write_file_atomically(path, j.dump(2) + "\n", std::filesystem::path(path).filename().string());
}

} // namespace hf
