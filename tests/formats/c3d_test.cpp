// C3D reading and writing: the C3D.ORG sample sets in every processor and storage, moved
// sections, a damaged file, Debian's dart-doc captures, round trips, and malformed input.
#include "formats/c3d.hpp"
#include "formats/point_tracks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>

#include "core/file.hpp"
#include "swh/error.hpp"

namespace swh::formats {
namespace {

const std::string kShared = SWH_SHARED_FIXTURES "/c3d/";
const std::string kDart = "/usr/share/doc/dart/data/c3d/";

#define REQUIRE_FILE(path)                          \
  if (!std::filesystem::exists(path))               \
  GTEST_SKIP() << (path)                            \
               << " is absent (../shared/fixtures " \
                  "or Debian's dart-doc): skipped"

std::vector<std::uint8_t> bytes_of(const std::string& path) {
  std::string text = read_file(path);
  return std::vector<std::uint8_t>(text.begin(), text.end());
}

void expect_same_data(const C3dFile& a, const C3dFile& b, double tolerance,
                      const std::string& what) {
  ASSERT_EQ(a.point_count(), b.point_count()) << what;
  ASSERT_EQ(a.frame_count, b.frame_count) << what;
  ASSERT_EQ(a.analog_channel_count(), b.analog_channel_count()) << what;
  EXPECT_EQ(a.point_labels, b.point_labels) << what;
  EXPECT_DOUBLE_EQ(a.point_rate, b.point_rate) << what;
  double worst = 0;
  std::size_t validity_differs = 0;
  for (std::size_t i = 0; i < a.residuals.size(); ++i) {
    if ((a.residuals[i] < 0) != (b.residuals[i] < 0)) ++validity_differs;
    if (a.residuals[i] < 0 || b.residuals[i] < 0) continue;
    for (int k = 0; k < 3; ++k)
      worst = std::max(
          worst, static_cast<double>(std::fabs(a.positions[3 * i + k] - b.positions[3 * i + k])));
  }
  EXPECT_EQ(validity_differs, 0u) << what;
  EXPECT_LE(worst, tolerance) << what;
  double worst_analog = 0;
  for (std::size_t i = 0; i < a.analog.size(); ++i)
    worst_analog =
        std::max(worst_analog, static_cast<double>(std::fabs(a.analog[i] - b.analog[i])));
  EXPECT_LE(worst_analog, 1e-3) << what;
}

TEST(C3d, Eb015InSixEncodingsReadsTheSame) {
  REQUIRE_FILE(kShared + "Eb015pi.c3d");
  C3dFile reference = read_c3d(kShared + "Eb015pi.c3d");
  EXPECT_EQ(reference.point_count(), 26u);
  EXPECT_EQ(reference.frame_count, 450);
  EXPECT_DOUBLE_EQ(reference.point_rate, 50.0);
  EXPECT_EQ(reference.analog_channel_count(), 16u);
  EXPECT_DOUBLE_EQ(reference.analog_rate, 200.0);
  EXPECT_EQ(reference.analog_samples_per_frame, 4);
  struct Variant {
    const char* file;
    C3dProcessor processor;
    C3dStorage storage;
  };
  for (Variant v : {Variant{"Eb015pi.c3d", C3dProcessor::intel, C3dStorage::integer},
                    Variant{"Eb015pr.c3d", C3dProcessor::intel, C3dStorage::real},
                    Variant{"Eb015si.c3d", C3dProcessor::mips, C3dStorage::integer},
                    Variant{"Eb015sr.c3d", C3dProcessor::mips, C3dStorage::real},
                    Variant{"Eb015vi.c3d", C3dProcessor::dec, C3dStorage::integer},
                    Variant{"Eb015vr.c3d", C3dProcessor::dec, C3dStorage::real}}) {
    C3dFile f = read_c3d(kShared + v.file);
    EXPECT_EQ(f.processor, v.processor) << v.file;
    EXPECT_EQ(f.storage, v.storage) << v.file;
    EXPECT_TRUE(f.warnings.empty()) << v.file << ": " << f.warnings.front();
    std::array<float, 3> p = f.point(0, 0);
    EXPECT_NEAR(p[0], 248.58, 0.005) << v.file;
    EXPECT_NEAR(p[1], 226.83, 0.005) << v.file;
    EXPECT_NEAR(p[2], 37.42, 0.005) << v.file;
    expect_same_data(reference, f, std::fabs(reference.point_scale) / 2 + 1e-3, v.file);
    ASSERT_EQ(f.events.size(), 3u) << v.file;
    EXPECT_EQ(f.events[1].label, "RHS");
    EXPECT_NEAR(f.events[1].time_s, 5.40, 1e-4);
  }
}

TEST(C3d, PointTracksInMetresWithOcclusions) {
  REQUIRE_FILE(kShared + "Eb015pi.c3d");
  const C3dFile file = read_c3d(kShared + "Eb015pi.c3d");
  const PointTracks t = point_tracks(file);
  ASSERT_EQ(t.frames, static_cast<std::size_t>(file.frame_count));
  ASSERT_EQ(t.labels, file.point_labels);
  EXPECT_DOUBLE_EQ(t.rate_hz, 50);
  EXPECT_NEAR(t.positions[t.index(0, 0)][0], 0.24858, 1e-5);  // 248.58 mm
  EXPECT_NEAR(t.positions[t.index(0, 0)][2], 0.03742, 1e-5);
  for (std::size_t f = 0; f < t.frames; ++f)
    for (std::size_t p = 0; p < t.labels.size(); ++p)
      ASSERT_EQ(t.seen[t.index(f, p)], file.valid(static_cast<std::int64_t>(f), p));
  C3dFile inches = file;
  inches.point_units = "in";
  EXPECT_THROW(point_tracks(inches), Error);
}

TEST(C3d, SecondSixWaySet) {
  REQUIRE_FILE(kShared + "pc_int.c3d");
  C3dFile reference = read_c3d(kShared + "pc_real.c3d");
  EXPECT_EQ(reference.point_count(), 36u);
  EXPECT_EQ(reference.frame_count, 89);
  EXPECT_EQ(reference.analog_channel_count(), 16u);
  EXPECT_DOUBLE_EQ(reference.analog_rate, 200.0);
  for (const char* name :
       {"pc_int.c3d", "sgi_int.c3d", "sgi_real.c3d", "dec_int.c3d", "dec_real.c3d"}) {
    C3dFile f = read_c3d(kShared + name);
    // The float files hold values the integer files round to one unit of POINT:SCALE.
    expect_same_data(reference, f, std::fabs(reference.point_scale) + 1e-3, name);
    ASSERT_GE(f.events.size(), 8u) << name;
    for (std::size_t e = 0; e < 8; ++e) {
      EXPECT_EQ(f.events[e].label, reference.events[e].label) << name;
      EXPECT_NEAR(f.events[e].time_s, reference.events[e].time_s, 1e-4) << name;
    }
  }
}

TEST(C3d, FollowsHeaderPointersWhereverTheSectionsAre) {
  REQUIRE_FILE(kShared + "TESTAPI.c3d");
  C3dFile reference = read_c3d(kShared + "Eb015pi.c3d");
  for (const char* name : {"TESTAPI.c3d", "TESTBPI.c3d", "TESTCPI.c3d", "TESTDPI.c3d"}) {
    C3dFile f = read_c3d(kShared + name);
    EXPECT_EQ(f.positions, reference.positions) << name;
    EXPECT_EQ(f.analog, reference.analog) << name;
    EXPECT_EQ(f.point_labels, reference.point_labels) << name;
  }
}

TEST(C3d, WholeBodyAndFacialCaptures) {
  REQUIRE_FILE(kShared + "Facial-Sing.c3d");
  struct Expect {
    const char* file;
    std::size_t points;
    double rate;
    C3dStorage storage;
  };
  for (Expect e : {Expect{"ART-Human_real.c3d", 63, 60, C3dStorage::real},
                   Expect{"ART-Human_2persons_integer.c3d", 126, 60, C3dStorage::integer},
                   Expect{"ART-Human_hands_real_no6dof.c3d", 61, 60, C3dStorage::real},
                   Expect{"ART-Human_tools_integer_6dofLimbs.c3d", 37, 60, C3dStorage::integer},
                   Expect{"Facial-Sing.c3d", 38, 100, C3dStorage::real}}) {
    C3dFile f = read_c3d(kShared + e.file);
    EXPECT_EQ(f.point_count(), e.points) << e.file;
    EXPECT_DOUBLE_EQ(f.point_rate, e.rate) << e.file;
    EXPECT_EQ(f.storage, e.storage) << e.file;
    double seconds = static_cast<double>(f.frame_count) / f.point_rate;
    EXPECT_GT(seconds, 15.0) << e.file;
    // An integer take's one warning is its wrapped head point (below).
    EXPECT_EQ(f.warnings.size(), e.storage == C3dStorage::integer ? 1u : 0u) << e.file;
  }
  EXPECT_EQ(read_c3d(kShared + "Facial-Sing.c3d").frame_count, 3000);
}

TEST(C3d, DamagedParameterSectionIsReadWithWarnings) {
  REQUIRE_FILE(kShared + "bad_parameter_section.c3d");
  C3dFile f = read_c3d(kShared + "bad_parameter_section.c3d");
  ASSERT_FALSE(f.warnings.empty());
  EXPECT_NE(f.warnings[0].find("byte 5564"), std::string::npos) << f.warnings[0];
  EXPECT_EQ(f.point_count(), 45u);
  EXPECT_EQ(f.frame_count, 332);
}

TEST(C3d, DebianDartCaptures) {
  REQUIRE_FILE(kDart + "squat.c3d");
  C3dFile squat = read_c3d(kDart + "squat.c3d");
  EXPECT_EQ(squat.point_count(), 53u);
  EXPECT_EQ(squat.frame_count, 2539);
  EXPECT_DOUBLE_EQ(squat.point_rate, 120.0);
  C3dFile free = read_c3d(kDart + "nick_freeform_001.c3d");
  EXPECT_EQ(free.point_count(), 53u);
  EXPECT_EQ(free.frame_count, 1101);
  EXPECT_EQ(free.point_labels[0], "Nick01:ARIEL");
  EXPECT_GE(free.point_index("Nick01:ARIEL"), 0);
}

TEST(C3d, RoundTripsThroughEveryProcessorAndStorage) {
  REQUIRE_FILE(kShared + "Eb015pi.c3d");
  C3dFile original = read_c3d(kShared + "Eb015pi.c3d");
  for (C3dProcessor processor : {C3dProcessor::intel, C3dProcessor::dec, C3dProcessor::mips}) {
    for (C3dStorage storage : {C3dStorage::integer, C3dStorage::real}) {
      std::string what = std::string(c3d_processor_name(processor)) +
                         (storage == C3dStorage::real ? " real" : " integer");
      std::vector<std::uint8_t> bytes = write_c3d(original, {processor, storage, 0});
      C3dFile again = parse_c3d(bytes, what);
      EXPECT_EQ(again.processor, processor) << what;
      EXPECT_EQ(again.storage, storage) << what;
      EXPECT_TRUE(again.warnings.empty()) << what << ": " << again.warnings.front();
      expect_same_data(original, again, storage == C3dStorage::integer ? 1e-4 : 0.0, what);
      EXPECT_EQ(again.analog_labels, original.analog_labels) << what;
      EXPECT_EQ(again.analog_scales, original.analog_scales) << what;
      ASSERT_EQ(again.events.size(), original.events.size()) << what;
      EXPECT_NEAR(again.events[2].time_s, original.events[2].time_s, 1e-4) << what;
      // Parameters the writer does not compute come through unchanged.
      for (const C3dParameter& p : original.parameters) {
        const C3dParameter* copy = again.parameter(p.group, p.name);
        ASSERT_NE(copy, nullptr) << what << " lost " << p.group << ":" << p.name;
        if (p.group != "POINT" && p.group != "ANALOG") {
          EXPECT_EQ(copy->strings, p.strings) << p.group << ":" << p.name;
          EXPECT_EQ(copy->numbers, p.numbers) << p.group << ":" << p.name;
          EXPECT_EQ(copy->dimensions, p.dimensions) << p.group << ":" << p.name;
          EXPECT_EQ(copy->description, p.description) << p.group << ":" << p.name;
          EXPECT_EQ(copy->locked, p.locked) << p.group << ":" << p.name;
        }
      }
      // Writing the read-back file again gives the same bytes.
      EXPECT_EQ(write_c3d(again, {processor, storage, 0}), bytes) << what;
    }
  }
}

C3dFile synthetic(std::size_t points, std::int64_t frames, std::int64_t first_frame) {
  C3dFile f;
  f.point_rate = 120;
  f.point_scale = -0.1;
  f.first_frame = first_frame;
  f.frame_count = frames;
  f.point_units = "mm";
  for (std::size_t m = 0; m < points; ++m) f.point_labels.push_back("M" + std::to_string(m));
  f.point_descriptions.assign(points, "");
  f.positions.resize(static_cast<std::size_t>(frames) * points * 3);
  f.residuals.assign(static_cast<std::size_t>(frames) * points, 5);  // 0.5 mm
  f.camera_masks.assign(static_cast<std::size_t>(frames) * points, 0x15);
  for (std::size_t i = 0; i < f.positions.size(); ++i)
    f.positions[i] = static_cast<float>(std::sin(0.001 * static_cast<double>(i)) * 1000.0);
  f.residuals[1] = -1;  // one occluded point, whose coordinates C3D stores as zeros
  for (int k = 0; k < 3; ++k) f.positions[3 + static_cast<std::size_t>(k)] = 0;
  return f;
}

TEST(C3d, MoreThan65535FramesAnd255PointsAndALateFirstFrame) {
  C3dFile longer = synthetic(2, 70000, 5);
  C3dFile read_back =
      parse_c3d(write_c3d(longer, {C3dProcessor::intel, C3dStorage::real, 0}), "long");
  EXPECT_EQ(read_back.frame_count, 70000);
  EXPECT_EQ(read_back.first_frame, 5);
  EXPECT_EQ(read_back.positions, longer.positions);
  EXPECT_FALSE(read_back.valid(0, 1));
  EXPECT_TRUE(read_back.valid(0, 0));
  EXPECT_EQ(read_back.camera_masks[0], 0x15);
  EXPECT_FLOAT_EQ(read_back.residual(0, 0), 0.5f);
  EXPECT_FLOAT_EQ(read_back.residual(0, 1), -1.0f);

  // Frame numbers past 65535 in a short take: a capture started 10 hours into the day at 120 Hz.
  C3dFile late = synthetic(2, 50, 4320000);
  C3dFile late_back =
      parse_c3d(write_c3d(late, {C3dProcessor::intel, C3dStorage::real, 0}), "late");
  EXPECT_EQ(late_back.first_frame, 4320000);
  EXPECT_EQ(late_back.frame_count, 50);
  EXPECT_TRUE(late_back.warnings.empty()) << late_back.warnings.front();

  C3dFile wide = synthetic(300, 3, 1);
  C3dFile wide_back =
      parse_c3d(write_c3d(wide, {C3dProcessor::mips, C3dStorage::integer, 0}), "wide");
  EXPECT_EQ(wide_back.point_labels, wide.point_labels);
  EXPECT_NE(wide_back.parameter("POINT", "LABELS2"), nullptr);
  expect_same_data(wide, wide_back, 1000.0 / 32000.0, "wide");
}

TEST(C3d, AnalogBeyond255ChannelsSignedAndUnsigned) {
  C3dFile f = synthetic(1, 4, 1);
  const std::size_t channels = 300;
  f.analog_samples_per_frame = 2;
  f.analog_rate = 240;
  for (std::size_t c = 0; c < channels; ++c) {
    f.analog_labels.push_back("EMG" + std::to_string(c));
    f.analog_units.push_back("V");
    f.analog_descriptions.push_back("");
    f.analog_offsets.push_back(c % 2 ? 2048 : 0);
    f.analog_scales.push_back(0.001 * static_cast<double>(c + 1));
  }
  f.analog.resize(4 * 2 * channels);
  for (std::size_t i = 0; i < f.analog.size(); ++i) {
    std::size_t c = i % channels;
    f.analog[i] = static_cast<float>((static_cast<double>(i % 50) - 25.0) *
                                     f.analog_scales[c]);  // whole raw steps
  }
  for (bool unsigned_format : {false, true}) {
    f.analog_unsigned = unsigned_format;
    for (C3dStorage storage : {C3dStorage::integer, C3dStorage::real}) {
      C3dFile back = parse_c3d(write_c3d(f, {C3dProcessor::intel, storage, 0}), "analog");
      ASSERT_EQ(back.analog_channel_count(), channels);
      EXPECT_EQ(back.analog_labels, f.analog_labels);
      EXPECT_EQ(back.analog_unsigned, unsigned_format);
      EXPECT_NE(back.parameter("ANALOG", "LABELS2"), nullptr);
      EXPECT_NE(back.parameter("ANALOG", "SCALE2"), nullptr);
      ASSERT_EQ(back.analog.size(), f.analog.size());
      for (std::size_t i = 0; i < f.analog.size(); ++i) {
        // Unsigned storage cannot hold the negative raw values of the offset-free channels.
        bool representable = !unsigned_format || f.analog_offsets[i % channels] > 0;
        if (representable) {
          ASSERT_NEAR(back.analog[i], f.analog[i], 1e-4) << i;
        }
      }
    }
  }
}

TEST(C3d, ParametersOfEveryTypeDimensionAndLock) {
  C3dFile f = synthetic(1, 2, 1);
  f.groups.push_back({7, "SWH", "made by the tests", true});
  C3dParameter bytes;
  bytes.group = "SWH";
  bytes.name = "CUBE";
  bytes.type = C3dParameter::Type::byte;
  bytes.dimensions = {2, 3, 2};
  for (int i = 0; i < 12; ++i) bytes.numbers.push_back(200 + i);
  bytes.locked = true;
  bytes.description = "a locked 2×3×2 byte array";
  C3dParameter words;
  words.group = "SWH";
  words.name = "NAMES";
  words.type = C3dParameter::Type::character;
  words.dimensions = {5, 2};
  words.strings = {"ALPHA", "BETA"};
  C3dParameter real;
  real.group = "SWH";
  real.name = "GAIN";
  real.type = C3dParameter::Type::real;
  real.numbers = {-2.5};
  f.parameters = {bytes, words, real};
  for (C3dProcessor processor : {C3dProcessor::intel, C3dProcessor::dec, C3dProcessor::mips}) {
    C3dFile back = parse_c3d(write_c3d(f, {processor, C3dStorage::real, 0}), "params");
    const C3dParameter* cube = back.parameter("SWH", "CUBE");
    ASSERT_NE(cube, nullptr);
    EXPECT_EQ(cube->numbers, bytes.numbers);
    EXPECT_EQ(cube->dimensions, bytes.dimensions);
    EXPECT_TRUE(cube->locked);
    EXPECT_EQ(cube->description, bytes.description);
    EXPECT_EQ(back.parameter("SWH", "NAMES")->strings, words.strings);
    EXPECT_DOUBLE_EQ(back.parameter("SWH", "GAIN")->number(), -2.5);
    bool group_locked = false;
    for (const C3dGroup& g : back.groups)
      group_locked |= g.name == "SWH" && g.locked && g.description == "made by the tests";
    EXPECT_TRUE(group_locked);
  }
}

// A.R.T.'s integer takes are int16 at 0.049 and 0.048 mm, which reach 1606 and 1573 mm: a head
// point (HEADZ, above the head) rises past that and wraps to -1600 mm. Those samples are read
// as missing with a warning, every other sample as it is.
TEST(C3d, CoordinatesWrappedPastTheInt16RangeAreMissing) {
  REQUIRE_FILE(kShared + "ART-Human_tools_integer_6dofLimbs.c3d");
  const C3dFile tools = read_c3d(kShared + "ART-Human_tools_integer_6dofLimbs.c3d");
  ASSERT_EQ(tools.warnings.size(), 1u);
  EXPECT_NE(tools.warnings[0].find("point Human3:HEADZ: 62 sample(s) in frames 23-84 overflow"),
            std::string::npos)
      << tools.warnings[0];

  const C3dFile f = read_c3d(kShared + "ART-Human_2persons_integer.c3d");
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_NE(f.warnings[0].find("point Human1:HEADZ: 10 sample(s) in frames 963-972 overflow"),
            std::string::npos)
      << f.warnings[0];
  const std::size_t headz = 20;
  ASSERT_EQ(f.point_labels[headz], "Human1:HEADZ");
  for (std::int64_t frame = 0; frame < f.frame_count; ++frame) {
    EXPECT_EQ(f.valid(frame, headz), frame < 962) << frame;
    if (f.valid(frame, headz)) {
      EXPECT_GT(f.positions[3 * (static_cast<std::size_t>(frame) * f.point_count() + headz) + 2],
                1000.0f);
    }
  }
}

// The same on a file of known values: a point whose z is pushed past +3276.7 mm (scale 0.1)
// for frames 10-14 of 30, written as the overflowing writer writes it (wrapped to negative).
TEST(C3d, AWrapAroundIsFoundInAnyEncoding) {
  C3dFile f = synthetic(2, 30, 1);
  for (std::size_t i = 0; i < f.positions.size(); ++i) f.positions[i] = 3000.0f;
  for (C3dProcessor processor : {C3dProcessor::intel, C3dProcessor::dec, C3dProcessor::mips}) {
    std::vector<std::uint8_t> bytes = write_c3d(f, {processor, C3dStorage::integer, 0.1});
    C3dFile plain = parse_c3d(bytes, "plain.c3d");
    ASSERT_TRUE(plain.warnings.empty());
    // The data starts at the block header word 9 names; point 1's z is the third int16 of the
    // point's four, in the file's byte order.
    const bool big_endian = processor == C3dProcessor::mips;
    const std::size_t block = big_endian ? bytes[16] << 8 | bytes[17] : bytes[16] | bytes[17] << 8;
    const std::size_t data = (block - 1) * 512;
    const std::size_t frame_bytes = 2 * 4 * 2;
    for (std::size_t frame = 10; frame < 15; ++frame) {
      const std::size_t z = data + frame * frame_bytes + 4 * 2 + 2 * 2;
      const std::uint16_t wrapped = static_cast<std::uint16_t>(-30000);
      bytes[z] = static_cast<std::uint8_t>(big_endian ? wrapped >> 8 : wrapped & 0xff);
      bytes[z + 1] = static_cast<std::uint8_t>(big_endian ? wrapped & 0xff : wrapped >> 8);
    }
    const C3dFile read = parse_c3d(bytes, "wrapped.c3d");
    ASSERT_EQ(read.warnings.size(), 1u);
    EXPECT_NE(read.warnings[0].find("point M1: 5 sample(s) in frames 11-15"), std::string::npos)
        << read.warnings[0];
    for (std::int64_t frame = 0; frame < 30; ++frame) {
      EXPECT_EQ(read.valid(frame, 1), plain.valid(frame, 1) && (frame < 10 || frame >= 15))
          << frame;
      EXPECT_EQ(read.valid(frame, 0), plain.valid(frame, 0)) << frame;
    }
  }
}

TEST(C3d, RefusesIntegerScaleTooFineForTheData) {
  C3dFile f = synthetic(1, 2000, 1);  // coordinates up to 1000 mm
  EXPECT_THROW(write_c3d(f, {C3dProcessor::intel, C3dStorage::integer, 0.001}), Error);
  EXPECT_NO_THROW(write_c3d(f, {C3dProcessor::intel, C3dStorage::integer, 0.05}));
}

struct Damage {
  const char* name;
  std::size_t keep;  // bytes kept (0: all)
  std::size_t offset;
  std::uint8_t value;
  const char* says;
  friend void PrintTo(const Damage& row, std::ostream* out) { *out << row.name; }
};

class C3dMalformed : public ::testing::TestWithParam<Damage> {};

TEST_P(C3dMalformed, IsAClearErrorWithAByteOffset) {
  REQUIRE_FILE(kShared + "Eb015pi.c3d");
  std::vector<std::uint8_t> bytes = bytes_of(kShared + "Eb015pi.c3d");
  const Damage& d = GetParam();
  if (d.keep > 0) bytes.resize(d.keep);
  if (d.offset < bytes.size()) bytes[d.offset] = d.value;
  try {
    C3dFile f = parse_c3d(bytes, "damaged.c3d");
    ADD_FAILURE() << d.name << ": read " << f.frame_count << " frames";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::format_error) << e.what();
    EXPECT_TRUE(e.where().byte_offset.has_value()) << e.what();
    EXPECT_EQ(e.where().source, "damaged.c3d");
    EXPECT_NE(std::string(e.what()).find(d.says), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Rows, C3dMalformed,
    ::testing::Values(Damage{"truncated before its first frame", 5300, SIZE_MAX, 0,
                             "the file is truncated"},
                      Damage{"shorter than a header", 300, SIZE_MAX, 0, "less than the 512-byte"},
                      Damage{"not c3d", 0, 1, 0x51, "byte 2 is 81"},
                      Damage{"parameters past the end", 20000, 0, 100, "past the end"},
                      Damage{"header points at data", 0, 0, 250, "processor type is"},
                      Damage{"parameters in the header", 0, 0, 1, "cannot start before block 2"},
                      Damage{"unknown processor", 0, 515, 90, "processor type is 90"}),
    [](const ::testing::TestParamInfo<Damage>& row) {
      std::string name = row.param.name;
      for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return name;
    });

TEST(C3d, OversizedCountIsCheckedBeforeAnythingIsAllocated) {
  std::vector<std::uint8_t> bytes =
      write_c3d(synthetic(2, 10, 1), {C3dProcessor::intel, C3dStorage::real, 0});
  // Find POINT:USED (name length 4, "USED") and claim 30000 points.
  const std::string used = "USED";
  auto it = std::search(bytes.begin() + 512, bytes.end(), used.begin(), used.end());
  ASSERT_NE(it, bytes.end());
  std::size_t value =
      static_cast<std::size_t>(it - bytes.begin()) + 4 + 2 + 2;  // link, type, dimensions
  bytes[value] = 0x30;
  bytes[value + 1] = 0x75;
  try {
    parse_c3d(bytes, "oversized.c3d");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("of the 10 the file declares"), std::string::npos)
        << e.what();
  }
}

TEST(C3d, FloatResidualWordsOutOfRangeMarkOrClampTheirPoint) {
  // Found by c3d_fuzz: a float fourth word of 3.3e9 (or NaN) must not be converted to int
  // unchecked. fixtures/fuzz/c3d_fuzz/residual_overflow.c3d is this file.
  C3dFile f = synthetic(2, 2, 1);
  std::vector<std::uint8_t> bytes = write_c3d(f, {C3dProcessor::intel, C3dStorage::real, 0});
  std::size_t data = bytes.size() - 512;  // 2 frames × 2 points × 16 bytes fit in the last block
  auto put = [&](std::size_t at, float value) {
    std::uint32_t bits = std::bit_cast<std::uint32_t>(value);
    for (int i = 0; i < 4; ++i)
      bytes[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(bits >> (8 * i));
  };
  put(data + 12, 3.3e9f);
  put(data + 28, std::nanf(""));
  C3dFile read = parse_c3d(bytes, "residuals.c3d");
  EXPECT_TRUE(read.valid(0, 0));
  EXPECT_EQ(read.camera_masks[0], 0x7f);
  EXPECT_FALSE(read.valid(0, 1));
}

TEST(C3d, AShortFileIsReadAsFarAsItGoes) {
  const C3dFile whole = synthetic(2, 100, 1);
  std::vector<std::uint8_t> bytes = write_c3d(whole, {C3dProcessor::intel, C3dStorage::real, 0});
  // 100 frames of 2 points × 16 bytes, padded to 7 blocks; cut inside the 97th frame.
  const std::size_t data = bytes.size() - 7 * 512;
  bytes.resize(data + 96 * 32 + 5);
  const C3dFile read = parse_c3d(bytes, "short.c3d");
  EXPECT_EQ(read.frame_count, 96);
  EXPECT_EQ(read.missing_frames, 4);
  EXPECT_EQ(read.positions,
            std::vector<float>(whole.positions.begin(), whole.positions.begin() + 96 * 2 * 3));
  ASSERT_FALSE(read.warnings.empty());
  EXPECT_NE(read.warnings.back().find("short by 4 frame(s) (0.033 s); the 96 are read"),
            std::string::npos)
      << read.warnings.back();
}

TEST(C3d, ResidualWordsAllMinusOneWhilePointsMoveAreUnrecorded) {
  // Some writers fill every fourth word with -1: by the letter of the C3D guide the whole
  // capture is occluded, though every point moves. Points at the origin stay invalid.
  std::vector<std::uint8_t> bytes =
      write_c3d(synthetic(2, 2, 1), {C3dProcessor::intel, C3dStorage::real, 0});
  const std::size_t data = bytes.size() - 512;
  for (std::size_t k = 0; k < 4; ++k) {
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(-1.0f);
    for (int i = 0; i < 4; ++i)
      bytes[data + 12 + 16 * k + static_cast<std::size_t>(i)] =
          static_cast<std::uint8_t>(bits >> (8 * i));
  }
  const C3dFile read = parse_c3d(bytes, "unrecorded.c3d");
  EXPECT_TRUE(read.residuals_unrecorded);
  EXPECT_TRUE(read.valid(0, 0));
  EXPECT_FALSE(read.valid(0, 1)) << "at the origin: invalid, as the writer stored it";
  EXPECT_TRUE(read.valid(1, 0));
  EXPECT_TRUE(read.valid(1, 1));
  EXPECT_EQ(read.residual(1, 1), 0.0f);
  // One real residual anywhere, and the words mean what the guide says.
  std::vector<std::uint8_t> one = bytes;
  one[data + 12] = 0, one[data + 13] = 0, one[data + 14] = 0, one[data + 15] = 0;  // 0.0f
  const C3dFile literal = parse_c3d(one, "literal.c3d");
  EXPECT_FALSE(literal.residuals_unrecorded);
  EXPECT_FALSE(literal.valid(1, 1));
}

TEST(C3d, ReadingIntoAnExistingFileReusesItsMemory) {
  REQUIRE_FILE(kShared + "Eb015pi.c3d");
  C3dFile take;
  read_c3d_into(kShared + "Facial-Sing.c3d", take);
  const float* memory = take.positions.data();
  read_c3d_into(kShared + "Eb015vr.c3d", take);  // fewer points and frames: fits
  EXPECT_EQ(take.positions.data(), memory);
  C3dFile fresh = read_c3d(kShared + "Eb015vr.c3d");
  EXPECT_EQ(take.positions, fresh.positions);
  EXPECT_EQ(take.point_labels, fresh.point_labels);
  EXPECT_EQ(take.parameters.size(), fresh.parameters.size())
      << "nothing of the earlier take remains";
  EXPECT_EQ(take.events.size(), fresh.events.size());
  EXPECT_EQ(take.analog, fresh.analog);
}

TEST(C3d, MissingFileIsNotFound) {
  try {
    read_c3d("/nonexistent/take.c3d");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::not_found);
  }
}

}  // namespace
}  // namespace swh::formats
