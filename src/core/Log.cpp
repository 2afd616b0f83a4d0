#include "core/Log.hpp"

#include <cstdio>

namespace hf::log {
namespace {
Level g_level = Level::info;
}
void set_level(Level level) {
  g_level = level;
}
Level level() {
  return g_level;
}
void write(Level at, std::string_view text) {
  if (static_cast<int>(at) > static_cast<int>(g_level)) return;
  std::fwrite(text.data(), 1, text.size(), stderr);
  std::fputc('\n', stderr);
}
} // namespace hf::log
