// A program that uses every codec of swh_formats, so that the link test sees the libraries the
// whole of it needs (a linker keeps only what a program uses). It reads the file it is given
// with each codec in turn.
#include <cstdio>
#include <string>

#include "core/file.hpp"
#include "formats/audio.hpp"
#include "formats/bvh.hpp"
#include "formats/c3d.hpp"
#include "formats/eaf.hpp"
#include "formats/ltc.hpp"
#include "formats/textgrid.hpp"
#include "swh/error.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: every_codec FILE\n");
    return 2;
  }
  const std::string path = argv[1];
  int read = 0;
  auto attempt = [&](auto&& codec) {
    try {
      codec();
      ++read;
    } catch (const swh::Error&) {
    }
  };
  attempt([&] { swh::formats::read_c3d(path); });
  attempt([&] { swh::formats::read_bvh(path); });
  attempt([&] { swh::formats::read_audio_info(path); });
  attempt([&] {
    const swh::formats::AudioInfo info = swh::formats::read_audio_info(path);
    swh::formats::find_ltc_channel(swh::formats::read_audio_samples(path), info.channels,
                                   info.sample_rate);
  });
  attempt([&] { swh::formats::read_textgrid(path); });
  attempt([&] { swh::formats::parse_eaf(swh::read_file(path), path); });
  std::printf("%d codec(s) read %s\n", read, path.c_str());
  return 0;
}
