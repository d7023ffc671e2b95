// The main of test programs that talk to cameras: the program runs itself again inside a
// network namespace of its own, where only loopback exists (127.0.0.1, .2 and .3 for several
// fake cameras), so that nothing it or Aravis sends (discovery broadcasts to every interface)
// leaves the machine. Where namespaces are refused it runs as it is, and its camera tests skip.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace {

bool can_make_network_namespace() {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execlp("unshare", "unshare", "--net", "true", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  return pid > 0 && ::waitpid(pid, &status, 0) == pid && WIFEXITED(status) &&
         WEXITSTATUS(status) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (!std::getenv("SWH_IN_PRIVATE_NETWORK") && can_make_network_namespace()) {
    ::setenv("SWH_IN_PRIVATE_NETWORK", "1", 1);
    std::vector<std::string> args = {
        "unshare",
        "--net",
        "--",
        "bash",
        "-c",
        "ip link set lo up && ip addr add 127.0.0.2/32 dev lo && ip addr add 127.0.0.3/32 dev lo "
        "&& exec \"$@\"",
        "bash"};
    for (int i = 0; i < argc; ++i) args.push_back(argv[i]);
    std::vector<char*> exec_argv;
    for (std::string& a : args) exec_argv.push_back(a.data());
    exec_argv.push_back(nullptr);
    ::execvp("unshare", exec_argv.data());
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
