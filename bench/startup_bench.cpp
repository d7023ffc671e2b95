// Whole-process start-up of the commands a capture day's scripts call thousands of times: swh
// spawned, run to its exit, waited for (issue 19's target: under 30 ms each on one core).
// "commands" is a command that swh hands to swh-commands, for comparison.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace {

// Runs the program with its output discarded; throws when it fails.
void run_quietly(const std::vector<std::string>& command) {
  std::vector<char*> argv;
  for (const std::string& word : command) argv.push_back(const_cast<char*>(word.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw std::runtime_error("cannot run " + command[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(command[0] + " " + command[1] + " failed");
}

void run_swh(benchmark::State& state, const std::vector<std::string>& arguments) {
  std::vector<std::string> command = {SWH_PROGRAM};
  command.insert(command.end(), arguments.begin(), arguments.end());
  for (auto _ : state) run_quietly(command);
}

void BM_StartupVersion(benchmark::State& state) {
  run_swh(state, {"--version"});
}
BENCHMARK(BM_StartupVersion)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StartupTimecode(benchmark::State& state) {
  run_swh(state, {"timecode", "01:00:00;00", "--rate", "29.97df", "--to", "frames"});
}
BENCHMARK(BM_StartupTimecode)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StartupProbeSmallC3d(benchmark::State& state) {
  const std::string c3d = SWH_SHARED_FIXTURES "/c3d/Eb015pi.c3d";  // 153 KiB
  if (!std::filesystem::exists(c3d)) {
    state.SkipWithError("../shared/fixtures is absent: no C3D to probe");
    return;
  }
  run_swh(state, {"probe", c3d});
}
BENCHMARK(BM_StartupProbeSmallC3d)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StartupCommandsProgram(benchmark::State& state) {
  run_swh(state, {"grammar", "--help"});
}
BENCHMARK(BM_StartupCommandsProgram)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
