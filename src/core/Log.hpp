#pragma once
#include <fmt/core.h>
#include <string_view>

namespace hf::log {
enum class Level { quiet, info, debug };
void set_level(Level level);
Level level();
void write(Level at, std::string_view text);

template <typename... Args> void info(fmt::format_string<Args...> f, Args&&... args) {
  write(Level::info, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args> void warn(fmt::format_string<Args...> f, Args&&... args) {
  write(Level::quiet, "warning: " + fmt::format(f, std::forward<Args>(args)...));
}
} // namespace hf::log
