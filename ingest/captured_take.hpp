// A take that swh-captured recorded: what the report it stored at the take's stop says was lost,
// as the warning the take is ingested with.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "store/catalog.hpp"

namespace swh::ingest {

// Nothing when the session has no capture of that take, or when it lost nothing.
std::optional<std::string> capture_loss_warning(store::Catalog& catalog, std::int64_t session_id,
                                                int line, int take);

}  // namespace swh::ingest
