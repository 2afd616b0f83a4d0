#pragma once
// heapflow-ui --script FILE: one command per line, '#' starts a comment.
//
//   rate Q            hopper rate Q_in [particles/s/mm]
//   gap W             wall gap W [m] (the side wall moves there)
//   tilt DEG          theta [deg]
//   run | pause | reset
//   step N            N simulation steps
//   field NAME        colour field (speed, vx, vy, vz, radius, id, state)
//   range LO HI | range auto
//   analyse           fit the A_t recorded so far
//   frames N          N window frames (running: steps_per_frame steps each)
//   wait_wall         frames until the side wall has reached its gap
//   screenshot FILE   the window as a PNG
//   expect_image FILE [TOL]  the last screenshot against a baseline PNG
//                     (FILE relative to the script's directory)
//   print             one line of state on standard output
//   quit
//
// The session commands are the same Commands the window's widgets send;
// the rest act on the window.
#include "app/SteerSession.hpp"

#include <string>
#include <variant>
#include <vector>

namespace hf::steer {

struct Frames {
  std::int64_t count = 1;
};
struct WaitWall {};
struct Screenshot {
  std::string path;
};
struct ExpectImage {
  std::string baseline;
  double tolerance = 2.0; // ImageCompare's thresholded error
};
struct Print {};
struct Quit {};

using WindowAction = std::variant<Frames, WaitWall, Screenshot, ExpectImage, Print, Quit>;

struct ScriptLine {
  int line = 0; // 1-based, for messages
  std::variant<Command, WindowAction> action;
};

// Throws InputError "FILE:LINE: ..." naming the command and what it takes.
std::vector<ScriptLine> parse_script(const std::string& text, const std::string& file);
std::vector<ScriptLine> read_script(const std::string& path);

} // namespace hf::steer
