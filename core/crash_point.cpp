// SWH_CRASH_AT is read once; the names are listed where the points are (docs/sync.md).
#include "core/crash_point.hpp"

#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace swh {

void crash_point(const char* name) {
  static const char* const wanted = std::getenv("SWH_CRASH_AT");
  if (wanted && std::strcmp(wanted, name) == 0) ::kill(::getpid(), SIGKILL);
}

}  // namespace swh
