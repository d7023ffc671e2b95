// Programs that talk to cameras run themselves again inside a network namespace of their own,
// where only loopback exists (127.0.0.1, .2 and .3 for several fake cameras), so that nothing
// they or Aravis send (discovery broadcasts to every interface) leaves the machine. Where
// namespaces are refused, the program goes on as it is and its camera work must skip:
// `only_loopback()` says which.
//
//   int main(int argc, char** argv) { swh::testing::enter_private_network(argc, argv); ... }
#pragma once

#include <net/if.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace swh::testing {

inline bool only_loopback() {
  struct if_nameindex* interfaces = ::if_nameindex();
  bool only_lo = interfaces != nullptr;
  for (struct if_nameindex* i = interfaces; i && i->if_index != 0; ++i)
    only_lo = only_lo && std::string(i->if_name) == "lo";
  if (interfaces) ::if_freenameindex(interfaces);
  return only_lo;
}

inline bool can_make_network_namespace() {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execlp("unshare", "unshare", "--net", "true", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  return pid > 0 && ::waitpid(pid, &status, 0) == pid && WIFEXITED(status) &&
         WEXITSTATUS(status) == 0;
}

// Replaces this process by itself under `unshare --net` (once: SWH_IN_PRIVATE_NETWORK marks
// the second run); returns only where that cannot be done.
inline void enter_private_network(int argc, char** argv) {
  if (std::getenv("SWH_IN_PRIVATE_NETWORK") || !can_make_network_namespace()) return;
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

}  // namespace swh::testing
