// A take's video as a browser plays it: camcorders write DV, MPEG-4 part 2 or MJPEG (as
// swh-captured does), none of which a browser decodes, so the studio shows a copy re-encoded as
// VP8 in WebM, scaled down, at the source's nominal rate with every frame at its own time (a
// frame the camera dropped is filled by the one before), so that a time in the copy is the same
// time in the source.
//
//   write_browser_video("cam1.mov", "/cache/ab12.webm");   // 640 pixels wide at most
#pragma once

#include <string>

namespace swh::formats {

struct BrowserVideoOptions {
  int max_width = 640;
  int bit_rate = 900000;
};

// Writes to `out` through a temporary beside it, renamed when whole. Throws swh::Error:
// not_found, format_error (the source cannot be decoded or has no frame), io_error.
void write_browser_video(const std::string& source, const std::string& out,
                         const BrowserVideoOptions& options = {});

}  // namespace swh::formats
