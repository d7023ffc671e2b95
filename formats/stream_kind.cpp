#include "formats/stream_kind.hpp"

#include <array>
#include <utility>

namespace swh::formats {
namespace {

constexpr std::array<std::pair<StreamKind, const char*>, 4> kNames = {{
    {StreamKind::audio, "audio"},
    {StreamKind::video, "video"},
    {StreamKind::markers, "markers"},
    {StreamKind::motion, "motion"},
}};

}  // namespace

const char* stream_kind_name(StreamKind kind) {
  for (const auto& [k, name] : kNames)
    if (k == kind) return name;
  return "?";
}

}  // namespace swh::formats
