// heapflow: the command line (README.md lists the commands). The commands
// that draw are there only in a build with render/ (HEAPFLOW_RENDER=ON).
#include "app/Cli.hpp"

int main(int argc, char** argv) {
  hf::Cli cli;
#if HEAPFLOW_HAVE_RENDER
  hf::add_frame_drawer(cli);
#endif
  hf::add_run_command(cli);
#if HEAPFLOW_HAVE_RENDER
  hf::add_render_commands(cli);
#endif
  hf::add_inspect_commands(cli);
  return hf::run_cli(cli, argc, argv);
}
