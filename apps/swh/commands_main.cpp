// swh-commands: every swh command. `swh` answers its quick commands itself and runs this
// program for the rest (apps/swh/main.cpp), so that `swh --version` loads no codec or database.
#include "apps/swh/cli.hpp"

int main(int argc, char** argv) {
  return swh::cli::run_every_command(argc, argv);
}
