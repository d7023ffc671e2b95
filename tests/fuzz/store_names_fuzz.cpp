// Fuzzes what the session store reads from people and devices as text: the config file
// (`store = PATH`) and the names that carry a take's line and take ("S01_L003_T02"). Any text
// must parse to a non-empty store path or be refused with swh::Error, and a name gives a
// positive take and a line that appear in it, or nothing.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "store/session.hpp"
#include "store/store.hpp"
#include "swh/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  try {
    std::optional<std::string> store = swh::store::parse_store_config(text, "fuzz.conf");
    if (store && (store->empty() || text.find(*store) == std::string::npos)) std::abort();
  } catch (const swh::Error& e) {
    if (e.code() != swh::Errc::parse_error || !e.where().line) std::abort();
  }
  if (std::optional<std::pair<int, int>> take = swh::store::line_and_take_from_name(text)) {
    if (take->second <= 0 || take->first < 0) std::abort();
    if (text.find(std::to_string(take->second)) == std::string::npos) std::abort();
  }
  return 0;
}
