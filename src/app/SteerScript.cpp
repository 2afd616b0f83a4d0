#include "app/SteerScript.hpp"

#include "core/Error.hpp"

#include <fmt/core.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hf::steer {
namespace {

const char* const kUsage =
    "rate Q, gap W, tilt DEG, run, pause, reset, step N, field NAME, range LO HI | range auto, "
    "analyse, frames N, wait_wall, screenshot FILE, expect_image FILE [TOL], print, quit";

struct Line {
  const std::string& file;
  int number;
  std::vector<std::string> words;

  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(fmt::format("{}:{}: {}", file, number, why));
  }
  void arity(std::size_t lo, std::size_t hi, const char* form) const {
    if (words.size() - 1 < lo || words.size() - 1 > hi)
      fail(fmt::format("'{}' takes {}", words[0], form));
  }
  double number_at(std::size_t k) const {
    const std::string& w = words[k];
    double v = 0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || end != w.data() + w.size())
      fail(fmt::format("'{}': '{}' is not a number", words[0], w));
    return v;
  }
  std::int64_t count_at(std::size_t k) const {
    const std::string& w = words[k];
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || end != w.data() + w.size() || v < 1)
      fail(fmt::format("'{}': '{}' is not a whole number of at least 1", words[0], w));
    return v;
  }
};

std::variant<Command, WindowAction> parse_line(const Line& l) {
  const std::string& c = l.words[0];
  if (c == "rate")
    return l.arity(1, 1, "Q_in [particles/s/mm]"), Command{SetHopperRate{l.number_at(1)}};
  if (c == "gap") return l.arity(1, 1, "W [m]"), Command{SetWallGap{l.number_at(1)}};
  if (c == "tilt") return l.arity(1, 1, "theta [deg]"), Command{SetTilt{l.number_at(1)}};
  if (c == "run") return l.arity(0, 0, "nothing"), Command{Resume{}};
  if (c == "pause") return l.arity(0, 0, "nothing"), Command{Pause{}};
  if (c == "reset") return l.arity(0, 0, "nothing"), Command{Reset{}};
  if (c == "step") return l.arity(1, 1, "a number of steps"), Command{Step{l.count_at(1)}};
  if (c == "field") return l.arity(1, 1, "a field name"), Command{SetColorField{l.words[1]}};
  if (c == "range") {
    if (l.words.size() == 2 && l.words[1] == "auto") return Command{SetColorRange{}};
    l.arity(2, 2, "LO HI or auto");
    return Command{SetColorRange{std::make_pair(l.number_at(1), l.number_at(2))}};
  }
  if (c == "analyse" || c == "analyze") return l.arity(0, 0, "nothing"), Command{AnalyseGrowth{}};
  if (c == "frames")
    return l.arity(1, 1, "a number of frames"), WindowAction{Frames{l.count_at(1)}};
  if (c == "wait_wall") return l.arity(0, 0, "nothing"), WindowAction{WaitWall{}};
  if (c == "screenshot") return l.arity(1, 1, "a PNG path"), WindowAction{Screenshot{l.words[1]}};
  if (c == "expect_image") {
    l.arity(1, 2, "a baseline PNG and an optional tolerance");
    ExpectImage e{l.words[1]};
    if (l.words.size() == 3) e.tolerance = l.number_at(2);
    return WindowAction{e};
  }
  if (c == "print") return l.arity(0, 0, "nothing"), WindowAction{Print{}};
  if (c == "quit") return l.arity(0, 0, "nothing"), WindowAction{Quit{}};
  l.fail(fmt::format("unknown command '{}' (commands: {})", c, kUsage));
}

} // namespace

std::vector<ScriptLine> parse_script(const std::string& text, const std::string& file) {
  std::vector<ScriptLine> out;
  std::istringstream in(text);
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    if (const auto hash = raw.find('#'); hash != std::string::npos) raw.erase(hash);
    std::istringstream words(raw);
    Line l{file, number, {}};
    for (std::string w; words >> w;)
      l.words.push_back(w);
    if (l.words.empty()) continue;
    out.push_back({number, parse_line(l)});
  }
  return out;
}

std::vector<ScriptLine> read_script(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot read the script", path));
  std::stringstream text;
  text << in.rdbuf();
  auto lines = parse_script(text.str(), path);
  // Baselines live beside the script that names them.
  const auto dir = std::filesystem::path(path).parent_path();
  for (auto& l : lines)
    if (auto* a = std::get_if<WindowAction>(&l.action))
      if (auto* e = std::get_if<ExpectImage>(a);
          e && std::filesystem::path(e->baseline).is_relative())
        e->baseline = (dir / e->baseline).string();
  return lines;
}

} // namespace hf::steer
