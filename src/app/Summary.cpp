#include "app/Summary.hpp"

#include "core/Error.hpp"

#include <filesystem>
#include <fstream>

namespace hf {

void write_json_atomically(const std::string& path, const nlohmann::json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw RunError("cannot write " + tmp);
    out << j.dump(2) << "\n";
    if (!out) throw RunError("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

} // namespace hf
