// C3D motion capture files (c3d.org, "The C3D File Format User Guide"): reader and writer of the
// whole format — header and parameter section wherever their pointers put them; every parameter
// type and dimension; Intel, DEC/VAX and SGI/MIPS processors; int16 (POINT:SCALE) or float
// storage; residual and camera-mask words; analog channels with OFFSET, SCALE, GEN_SCALE and
// FORMAT; more than 65535 frames and more than 255 labels; events. Layout notes with byte
// offsets: docs/formats/c3d.md.
//
//   C3dFile take = read_c3d("take7.c3d");
//   take.point(frame, marker)  ->  {x, y, z} in POINT:UNITS, valid unless residual < 0
//   write_c3d_file(take, "copy.c3d", {C3dProcessor::mips, C3dStorage::integer});
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace swh::formats {

enum class C3dProcessor : std::uint8_t { intel = 84, dec = 85, mips = 86 };
enum class C3dStorage { integer, real };

const char* c3d_processor_name(C3dProcessor processor);  // "Intel", "DEC (VAX)", "SGI/MIPS"

struct C3dParameter {
  enum class Type : std::int8_t { character = -1, byte = 1, integer = 2, real = 4 };
  std::string group;
  std::string name;
  std::string description;
  bool locked = false;
  Type type = Type::integer;
  std::vector<int> dimensions;       // empty for a scalar; each 0–255
  std::vector<double> numbers;       // byte (unsigned), integer (signed int16) or real values
  std::vector<std::string> strings;  // character: one entry per column, trailing spaces removed

  std::size_t element_count() const;  // product of the dimensions (1 for a scalar)
  // The first value; integers read as unsigned 16-bit when `as_unsigned`.
  double number(std::size_t index = 0, bool as_unsigned = false) const;
};

struct C3dGroup {
  int id = 0;  // positive
  std::string name;
  std::string description;
  bool locked = false;
};

struct C3dEvent {
  std::string label;
  std::string context;  // EVENT:CONTEXTS, e.g. "Left"
  std::string description;
  double time_s = 0;  // from the start of the trial
  bool displayed = true;
};

struct C3dFile {
  std::string source;
  C3dProcessor processor = C3dProcessor::intel;
  C3dStorage storage = C3dStorage::real;
  double point_scale = -1;       // POINT:SCALE; |scale| is the int16 unit and the residual unit
  double point_rate = 0;         // frames per second
  std::int64_t first_frame = 1;  // as recorded (1-based by convention)
  std::int64_t frame_count = 0;  // the whole frames the file holds
  // Frames the header declares past the end of the file: a short file, read as far as it goes.
  std::int64_t missing_frames = 0;
  int max_interpolation_gap = 0;
  std::string point_units;  // POINT:UNITS, usually "mm"
  std::vector<std::string> point_labels;
  std::vector<std::string> point_descriptions;

  // Per frame and point, struct of arrays: positions (x, y, z); the residual as C3D stores it,
  // a byte in units of |point_scale| (-1: the point is invalid); the mask of cameras that saw
  // it. Both storages hold the residual as that byte, so keeping it so loses nothing.
  std::vector<float> positions;
  std::vector<std::int16_t> residuals;
  std::vector<std::uint8_t> camera_masks;
  // Every residual word was -1 (invalid, by the C3D guide) though the points have coordinates:
  // some writers fill the word so. Such points are read as valid wherever they are not at the
  // origin, with no residual (0) and no camera mask.
  bool residuals_unrecorded = false;

  double analog_rate = 0;
  int analog_samples_per_frame = 0;  // analog samples of each channel per point frame
  std::vector<std::string> analog_labels;
  std::vector<std::string> analog_units;
  std::vector<std::string> analog_descriptions;
  std::vector<double> analog_offsets, analog_scales;  // per channel
  double analog_general_scale = 1;
  bool analog_unsigned = false;
  // Scaled values: (raw − offset) × scale × general scale, per analog sample and channel.
  std::vector<float> analog;

  std::vector<C3dGroup> groups;
  std::vector<C3dParameter> parameters;  // every parameter of the file, in file order
  std::vector<C3dEvent> events;
  std::vector<std::string> warnings;  // what looked wrong but could be read

  std::size_t point_count() const { return point_labels.size(); }
  std::size_t analog_channel_count() const { return analog_labels.size(); }
  std::size_t analog_sample_count() const {
    return static_cast<std::size_t>(frame_count) *
           static_cast<std::size_t>(analog_samples_per_frame);
  }
  std::array<float, 3> point(std::int64_t frame, std::size_t marker) const;
  bool valid(std::int64_t frame, std::size_t marker) const;
  // The residual in POINT:UNITS, or -1 for an invalid point.
  float residual(std::int64_t frame, std::size_t marker) const;
  float analog_value(std::size_t sample, std::size_t channel) const;
  const C3dParameter* parameter(const std::string& group, const std::string& name) const;
  int point_index(const std::string& label) const;  // -1 if absent
};

// Reads a file, streaming its data section; throws swh::Error (format_error with the byte
// offset, not_found, io_error) for what cannot be read, and records in `warnings` what could.
C3dFile read_c3d(const std::string& path);
// The same into an existing C3dFile, reusing the memory of its data arrays: what a daemon
// ingesting take after take calls. On error `file` holds no valid take.
void read_c3d_into(const std::string& path, C3dFile& file);
C3dFile parse_c3d(std::span<const std::uint8_t> bytes, std::string source);

struct C3dWriteOptions {
  C3dProcessor processor = C3dProcessor::intel;
  C3dStorage storage = C3dStorage::real;
  // For integer storage: the int16 unit in POINT:UNITS; 0 picks the finest that holds the data.
  double point_scale = 0;
};

std::vector<std::uint8_t> write_c3d(const C3dFile& file, const C3dWriteOptions& options = {});
void write_c3d_file(const C3dFile& file, const std::string& path,
                    const C3dWriteOptions& options = {});

}  // namespace swh::formats
