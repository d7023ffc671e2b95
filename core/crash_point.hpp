// Fault injection for crash-safety tests, in the manner of SQLite's test hooks: a process
// started with SWH_CRASH_AT=<name> kills itself with SIGKILL when it reaches the crash point
// of that name, as a power cut or `kill -9` would stop it there. Without the variable a crash
// point costs one comparison.
//
//   crash_point("ingest.copied");   // between the copy of the media and the catalog write
#pragma once

namespace swh {

void crash_point(const char* name);

}  // namespace swh
