// Audio files: field recorders' Broadcast WAVs with bext and iXML timecode, the same audio as
// FLAC and AIFF, cue markers, the Broadcast WAV writer (RIFF and RF64), and damaged input.
#include "formats/audio.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/file.hpp"
#include "support/temp_folder.hpp"
#include "swh/error.hpp"

namespace swh::formats {
namespace {

const std::string kBwf = SWH_SHARED_FIXTURES "/bwf/";

#define REQUIRE_FILE(path)            \
  if (!std::filesystem::exists(path)) \
  GTEST_SKIP() << (path) << " is absent (../shared/fixtures): skipped"

class AudioFiles : public swh::testing::TempFolderTest {};

struct Recorder {
  const char* file;
  int channels, rate;
  double seconds;
  std::uint64_t time_reference;
  const char* rate_text;
  const char* start;  // expected label
  const char* scene;
  const char* take;
  friend void PrintTo(const Recorder& row, std::ostream* out) { *out << row.file; }
};

class FieldRecorders : public ::testing::TestWithParam<Recorder> {};

TEST_P(FieldRecorders, TimeReferenceRateAndStartTimecode) {
  const Recorder& r = GetParam();
  REQUIRE_FILE(kBwf + r.file);
  AudioInfo info = read_audio_info(kBwf + r.file);
  EXPECT_EQ(info.channels, r.channels);
  EXPECT_EQ(info.sample_rate, r.rate);
  EXPECT_NEAR(info.duration_s(), r.seconds, 0.001);
  EXPECT_EQ(info.encoding, "PCM 24-bit");
  ASSERT_TRUE(info.bext.has_value());
  EXPECT_EQ(info.bext->time_reference, r.time_reference);
  ASSERT_TRUE(info.ixml.has_value());
  EXPECT_EQ(info.ixml->timecode_rate, r.rate_text);
  EXPECT_EQ(info.ixml->timecode_flag, "NDF");
  EXPECT_EQ(info.ixml->scene, r.scene);
  EXPECT_EQ(info.ixml->take, r.take);
  std::optional<StartTimecode> start = info.start_timecode();
  ASSERT_TRUE(start.has_value()) << info.timecode_problem();
  EXPECT_EQ(start->timecode.to_string(), r.start);
  EXPECT_NE(start->source.find("bext TimeReference"), std::string::npos);
  EXPECT_TRUE(info.warnings.empty()) << info.warnings.front();
}

INSTANTIATE_TEST_SUITE_P(
    Rows, FieldRecorders,
    ::testing::Values(
        // Sound Devices 702T: 2190940753 samples is 45644.599 s; at 23.976 labels run 1.001×
        // slow, so the label is 12:39:59:00 (swh timecode 2190940753 --from samples --rate 23.976).
        Recorder{"sounddevices_A101_1.WAV", 2, 48000, 5.005, 2190940753ULL, "24000/1001",
                 "12:39:59:00", "A101", "1"},
        Recorder{"zoom_F8_DISCRETE_Scene_1_2AG-T001.TAKE_Scene_1_2AG-T001_Tr1.WAV", 1, 48000, 11.0,
                 3917280000ULL, "25/1", "22:40:10:00", "Scene_1_2AG", "001"},
        Recorder{"metacorder_Sr001-2C-01_01.WAV", 1, 48000, 7.0, 2354414956ULL, "25/1",
                 "13:37:30:07", "2C", "01"}),
    [](const ::testing::TestParamInfo<Recorder>& row) {
      return std::string(row.param.file).substr(0, 5);
    });

TEST(Audio, ChunkLayoutsOfRealRecorders) {
  REQUIRE_FILE(kBwf + "metacorder_Sr001-2C-01_01.WAV");
  AudioInfo zoom =
      read_audio_info(kBwf + "zoom_F8_DISCRETE_Scene_1_2AG-T001.TAKE_Scene_1_2AG-T001_Tr1.WAV");
  EXPECT_EQ(zoom.chunks, (std::vector<std::string>{"bext", "iXML", "fmt ", "PAD ", "data"}));
  AudioInfo meta = read_audio_info(kBwf + "metacorder_Sr001-2C-01_01.WAV");
  EXPECT_EQ(meta.bext->version, 0);
  EXPECT_EQ(meta.chunks, (std::vector<std::string>{"bext", "fmt ", "data", "iXML", "iXTC"}))
      << "data precedes iXML";
  AudioInfo sd = read_audio_info(kBwf + "sounddevices_A101_1.WAV");
  EXPECT_EQ(sd.bext->originator, "Sound Dev: 702T S#GR1112089007");
  EXPECT_EQ(sd.bext->origination_date, "2018-12-31");
  EXPECT_EQ(sd.bext->origination_time, "12:40:00");
  EXPECT_EQ(sd.bext->coding_history.rfind("A=PCM,F=48000,W=24", 0), 0u);
}

TEST(Audio, ProToolsHasATimeReferenceButNoRate) {
  REQUIRE_FILE(kBwf + "protools_umid.wav");
  AudioInfo info = read_audio_info(kBwf + "protools_umid.wav");
  EXPECT_EQ(info.sample_rate, 44100);
  EXPECT_NEAR(info.duration_s(), 1.0, 1e-9);
  EXPECT_EQ(info.chunks.front(), "JUNK");
  ASSERT_TRUE(info.bext.has_value());
  EXPECT_EQ(info.bext->version, 1);
  EXPECT_EQ(info.bext->time_reference, 676200u);
  EXPECT_EQ(info.bext->umid.size(), 128u);
  EXPECT_FALSE(info.start_timecode().has_value());
  EXPECT_NE(info.timecode_problem().find("TimeReference 676200 samples (15.333 s after midnight)"),
            std::string::npos)
      << info.timecode_problem();
}

TEST(Audio, AFileWithoutBextOrIxmlSaysItCarriesNoTimecode) {
  REQUIRE_FILE(kBwf + "sound_grinder_pro_new_camera_bumb_1.wav");
  AudioInfo info = read_audio_info(kBwf + "sound_grinder_pro_new_camera_bumb_1.wav");
  EXPECT_FALSE(info.bext.has_value());
  EXPECT_FALSE(info.ixml.has_value());
  EXPECT_FALSE(info.start_timecode().has_value());
  EXPECT_EQ(info.timecode_problem(),
            "the file carries no timecode: it has neither a bext chunk nor an iXML timestamp");
}

TEST_F(AudioFiles, SameAudioAsFlacAndAiffDecodesTheSame) {
  REQUIRE_FILE(kBwf + "sounddevices_A101_1.WAV");
  if (std::system("command -v sox >/dev/null 2>&1") != 0) GTEST_SKIP() << "sox is not installed";
  std::vector<float> wav = read_audio_samples(kBwf + "sounddevices_A101_1.WAV");
  for (const char* extension : {"flac", "aiff"}) {
    std::string converted = path(std::string("a101.") + extension);
    ASSERT_EQ(
        std::system(("sox '" + kBwf + "sounddevices_A101_1.WAV' '" + converted + "'").c_str()), 0);
    AudioInfo info = read_audio_info(converted);
    EXPECT_EQ(info.container, std::string(extension) == "flac" ? "FLAC" : "AIFF");
    EXPECT_EQ(info.channels, 2);
    EXPECT_EQ(info.frames, 240239);
    EXPECT_TRUE(info.chunks.empty()) << "not a RIFF file";
    EXPECT_EQ(read_audio_samples(converted), wav) << extension;
  }
  std::vector<float> right = read_audio_channel(kBwf + "sounddevices_A101_1.WAV", 1);
  ASSERT_EQ(right.size(), 240239u);
  EXPECT_EQ(right[1000], wav[2 * 1000 + 1]);
  EXPECT_THROW(read_audio_channel(kBwf + "sounddevices_A101_1.WAV", 2), Error);
}

std::vector<float> tone(std::size_t frames, int channels) {
  std::vector<float> s(frames * static_cast<std::size_t>(channels));
  for (std::size_t i = 0; i < s.size(); ++i)
    s[i] = static_cast<float>(0.5 * std::sin(0.01 * static_cast<double>(i)));
  return s;
}

TEST_F(AudioFiles, BroadcastWavWriterRoundTrip) {
  BroadcastWavOptions o;
  o.sample_rate = 48000;
  o.channels = 2;
  o.bits = 24;
  o.bext = BroadcastExtension{"take 3 of line 12",
                              "swh simulate",
                              "swh-0001",
                              "2026-12-14",
                              "10:00:00",
                              1728000000ULL,
                              1,
                              "",
                              "A=PCM,F=48000,W=24,M=stereo"};
  IxmlMetadata ixml;
  ixml.project = "tutor & co";
  ixml.scene = "12";
  ixml.take = "3";
  ixml.tape = "day1";
  ixml.timecode_rate = "30000/1001";
  ixml.timecode_flag = "DF";
  o.ixml = ixml;
  std::vector<float> samples = tone(4800, 2);
  write_broadcast_wav(path("take.wav"), samples, o);
  AudioInfo info = read_audio_info(path("take.wav"));
  EXPECT_EQ(info.container, "WAV");
  EXPECT_EQ(info.encoding, "PCM 24-bit");
  EXPECT_EQ(info.frames, 4800);
  EXPECT_EQ(info.bext->time_reference, 1728000000ULL);
  EXPECT_EQ(info.bext->originator, "swh simulate");
  EXPECT_EQ(info.bext->coding_history, "A=PCM,F=48000,W=24,M=stereo");
  EXPECT_EQ(info.ixml->project, "tutor & co");
  EXPECT_EQ(info.ixml->samples_since_midnight, 1728000000ULL);
  std::optional<StartTimecode> start = info.start_timecode();
  ASSERT_TRUE(start.has_value());
  // 36000 s of clock: drop-frame labels keep to the clock, 1078921.08 frames in.
  EXPECT_EQ(start->timecode.to_string(), "10:00:00;01");
  std::vector<float> back = read_audio_samples(path("take.wav"));
  ASSERT_EQ(back.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
    ASSERT_NEAR(back[i], samples[i], 1.0 / (1 << 23)) << i;
  EXPECT_TRUE(info.warnings.empty());
}

// A WAV with an iXML chunk as some recorder wrote it appended (the RIFF size kept true).
void append_ixml(const std::string& wav, const std::string& ixml) {
  std::string bytes = read_file(wav);
  std::string chunk = "iXML";
  for (int shift = 0; shift < 32; shift += 8)
    chunk += static_cast<char>((ixml.size() >> shift) & 0xff);
  chunk += ixml;
  if (ixml.size() % 2) chunk += '\0';
  bytes += chunk;
  const std::uint32_t riff = static_cast<std::uint32_t>(bytes.size() - 8);
  for (int i = 0; i < 4; ++i) bytes[4 + i] = static_cast<char>((riff >> (8 * i)) & 0xff);
  write_file(wav, bytes);
}

TEST_F(AudioFiles, IxmlIsReadAsXmlNotAsText) {
  write_broadcast_wav(path("ixml.wav"), tone(480, 1), BroadcastWavOptions{});
  // A commented-out rate, CDATA, entities, attributes and NUL padding, as recorders write them.
  append_ixml(path("ixml.wav"),
              "<?xml version=\"1.0\"?>\n<BWFXML>\n"
              "<!-- <SPEED><TIMECODE_RATE>25</TIMECODE_RATE></SPEED> -->\n"
              "<PROJECT>Tom &amp; Jerry</PROJECT><SCENE><![CDATA[12<a>]]></SCENE>\n"
              "<TAKE type=\"number\"> 3 </TAKE>\n"
              "<SPEED><TIMECODE_RATE>24000/1001</TIMECODE_RATE><TIMECODE_FLAG>NDF</TIMECODE_FLAG>"
              "<TIMESTAMP_SAMPLES_SINCE_MIDNIGHT_HI>0</TIMESTAMP_SAMPLES_SINCE_MIDNIGHT_HI>"
              "<TIMESTAMP_SAMPLES_SINCE_MIDNIGHT_LO>172800000</TIMESTAMP_SAMPLES_SINCE_MIDNIGHT_LO>"
              "<TIMESTAMP_SAMPLE_RATE>48000</TIMESTAMP_SAMPLE_RATE></SPEED>\n</BWFXML>" +
                  std::string(7, '\0'));
  const AudioInfo info = read_audio_info(path("ixml.wav"));
  ASSERT_TRUE(info.ixml.has_value());
  EXPECT_EQ(info.ixml->timecode_rate, "24000/1001") << "not the commented-out 25";
  EXPECT_EQ(info.ixml->project, "Tom & Jerry");
  EXPECT_EQ(info.ixml->scene, "12<a>");
  EXPECT_EQ(info.ixml->take, "3");
  EXPECT_EQ(info.ixml->samples_since_midnight, 172800000u);
  EXPECT_EQ(info.ixml->timestamp_sample_rate, 48000);
  ASSERT_TRUE(info.start_timecode());
  EXPECT_EQ(info.start_timecode()->timecode.to_string(),
            "00:59:56:09");  // 86313 frames of 24000/1001

  write_broadcast_wav(path("junk.wav"), tone(480, 1), BroadcastWavOptions{});
  append_ixml(path("junk.wav"), "TIMECODE_RATE 25 <<<");
  const AudioInfo junk = read_audio_info(path("junk.wav"));
  EXPECT_FALSE(junk.ixml.has_value());
  ASSERT_EQ(junk.warnings.size(), 1u);
  EXPECT_NE(junk.warnings[0].find("iXML chunk"), std::string::npos) << junk.warnings[0];
}

TEST_F(AudioFiles, FloatSamplesReadBackExactlyAndUnclipped) {
  std::vector<float> samples = tone(3000, 1);
  samples[10] = 1.75f;  // synthesized audio may overshoot: kept, not clipped
  samples[11] = -2.5f;
  write_broadcast_wav(path("float.wav"), samples, BroadcastWavOptions::float32(44100));
  const AudioInfo info = read_audio_info(path("float.wav"));
  EXPECT_EQ(info.encoding, "float 32-bit");
  EXPECT_EQ(info.sample_rate, 44100);
  EXPECT_EQ(info.frames, 3000);
  EXPECT_EQ(info.chunks, (std::vector<std::string>{"fmt ", "fact", "data"}));
  EXPECT_TRUE(info.warnings.empty());
  EXPECT_EQ(read_audio_samples(path("float.wav")), samples);
  BroadcastWavOptions float24 = BroadcastWavOptions::float32(44100);
  float24.bits = 24;
  EXPECT_THROW(write_broadcast_wav(path("f24.wav"), samples, float24), Error);
}

TEST_F(AudioFiles, Rf64LayoutReadsBack) {
  BroadcastWavOptions o;
  o.channels = 3;
  o.bits = 16;
  o.rf64 = true;
  o.bext = BroadcastExtension{};
  o.bext->time_reference = 96000;
  std::vector<float> samples = tone(2000, 3);
  write_broadcast_wav(path("big.wav"), samples, o);
  AudioInfo info = read_audio_info(path("big.wav"));
  EXPECT_EQ(info.container, "RF64");
  EXPECT_EQ(info.channels, 3);
  EXPECT_EQ(info.frames, 2000);
  EXPECT_EQ(info.chunks, (std::vector<std::string>{"ds64", "fmt ", "bext", "data"}));
  EXPECT_EQ(info.bext->time_reference, 96000u);
  std::vector<float> back = read_audio_samples(path("big.wav"));
  ASSERT_EQ(back.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
    ASSERT_NEAR(back[i], samples[i], 1.0 / (1 << 15)) << i;
}

TEST_F(AudioFiles, CueMarkersWithLabels) {
  BroadcastWavOptions o;
  std::vector<float> samples = tone(1000, 1);
  write_broadcast_wav(path("cues.wav"), samples, o);
  // Append a cue chunk with two points and their adtl labels, and fix the RIFF size.
  std::string bytes = read_file(path("cues.wav"));
  auto u32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v), static_cast<char>(v >> 8), static_cast<char>(v >> 16),
                       static_cast<char>(v >> 24)};
  };
  std::string cue = "cue " + u32(4 + 2 * 24) + u32(2);
  for (std::uint32_t id : {1u, 2u})
    cue += u32(id) + u32(0) + "data" + u32(0) + u32(0) + u32(id == 1 ? 120 : 640);
  std::string labl1 = "labl" + u32(4 + 6) + u32(1) + std::string("start\0", 6);
  std::string labl2 = "labl" + u32(4 + 4) + u32(2) + std::string("end\0", 4);
  std::string list = "LIST" + u32(static_cast<std::uint32_t>(4 + labl1.size() + labl2.size())) +
                     "adtl" + labl1 + labl2;
  bytes += cue + list;
  bytes.replace(4, 4, u32(static_cast<std::uint32_t>(bytes.size() - 8)));
  std::ofstream(path("cues.wav"), std::ios::binary) << bytes;
  AudioInfo info = read_audio_info(path("cues.wav"));
  ASSERT_EQ(info.cues.size(), 2u);
  EXPECT_EQ(info.cues[0].sample, 120u);
  EXPECT_EQ(info.cues[0].label, "start");
  EXPECT_EQ(info.cues[1].sample, 640u);
  EXPECT_EQ(info.cues[1].label, "end");
  EXPECT_TRUE(info.warnings.empty()) << info.warnings.front();
}

TEST_F(AudioFiles, DamagedAndForeignFiles) {
  BroadcastWavOptions o;
  write_broadcast_wav(path("whole.wav"), tone(48000, 1), o);
  std::string bytes = read_file(path("whole.wav"));
  std::ofstream(path("cut.wav"), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  AudioInfo cut = read_audio_info(path("cut.wav"));
  ASSERT_FALSE(cut.warnings.empty());
  EXPECT_NE(cut.warnings.back().find("chunk 'data' at byte"), std::string::npos)
      << cut.warnings.back();
  EXPECT_NE(cut.warnings.back().find("truncated"), std::string::npos);
  std::ofstream(path("notes.wav")) << "these are not samples";
  try {
    read_audio_info(path("notes.wav"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::format_error);
    EXPECT_EQ(e.where().source, path("notes.wav"));
  }
  try {
    read_audio_info(path("absent.wav"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::not_found);
  }
  EXPECT_THROW(write_broadcast_wav(path("bad.wav"), tone(3, 1),
                                   BroadcastWavOptions{48000, 2, 24, {}, {}, false}),
               Error);
  EXPECT_THROW(write_broadcast_wav(path("bad.wav"), tone(4, 1),
                                   BroadcastWavOptions{48000, 1, 12, {}, {}, false}),
               Error);
}

}  // namespace
}  // namespace swh::formats
