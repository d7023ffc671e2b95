// C3D reading: header, parameter section, and the data section streamed in whole frames.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/text_encoding.hpp"
#include "formats/c3d.hpp"
#include "formats/c3d_encoding.hpp"
#include "swh/error.hpp"

namespace swh::formats {

using namespace c3d_detail;

namespace {

// Random access to the file's bytes: from memory, or from disk a piece at a time.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual std::uint64_t size() const = 0;
  // Copies [offset, offset + count) into out; the range must lie inside the file.
  virtual void read(std::uint64_t offset, std::size_t count, std::uint8_t* out) = 0;
};

class MemorySource : public ByteSource {
 public:
  explicit MemorySource(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  std::uint64_t size() const override { return bytes_.size(); }
  void read(std::uint64_t offset, std::size_t count, std::uint8_t* out) override {
    std::memcpy(out, bytes_.data() + offset, count);
  }

 private:
  std::span<const std::uint8_t> bytes_;
};

class FileSource : public ByteSource {
 public:
  explicit FileSource(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    ErrorPosition where;
    where.source = path;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
      throw Error(Errc::not_found, "no such file", where, "check the path");
    if (!in_) throw Error(Errc::io_error, "cannot open the file", where, "check its permissions");
    size_ = std::filesystem::file_size(path, ec);
    if (ec) throw Error(Errc::io_error, "cannot read the file's size", where);
  }
  std::uint64_t size() const override { return size_; }
  void read(std::uint64_t offset, std::size_t count, std::uint8_t* out) override {
    in_.seekg(static_cast<std::streamoff>(offset));
    in_.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(count));
    if (!in_) {
      ErrorPosition where;
      where.source = path_;
      where.byte_offset = offset;
      throw Error(Errc::io_error, "read failed", where, "the file changed while it was read?");
    }
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

// The fourth word of a float-stored point is an integer written as a float: anything negative
// or not a number marks the point invalid, and values past 16 bits are damage, clamped.
int residual_word(float stored) {
  if (!(stored >= 0)) return -1;
  return stored > 32767.0f ? 32767 : static_cast<int>(stored);
}

std::string trim_right(std::string text) {
  while (!text.empty() && (text.back() == ' ' || text.back() == '\0')) text.pop_back();
  return text;
}

class C3dReader {
 public:
  // `file_` is the caller's; its data arrays keep their memory, so that reading take after take
  // into one C3dFile allocates (and faults in) nothing new.
  C3dReader(ByteSource& source, std::string name, C3dFile& out) : source_(source), file_(out) {
    std::vector<float> positions = std::move(file_.positions), analog = std::move(file_.analog);
    std::vector<std::int16_t> residuals = std::move(file_.residuals);
    std::vector<std::uint8_t> masks = std::move(file_.camera_masks);
    file_ = C3dFile{};
    file_.positions = std::move(positions);
    file_.analog = std::move(analog);
    file_.residuals = std::move(residuals);
    file_.camera_masks = std::move(masks);
    file_.source = std::move(name);
  }

  void run() {
    if (source_.size() < kBlock)
      fail(0,
           "the file holds " + std::to_string(source_.size()) +
               " bytes, less than the 512-byte C3D header",
           "it is truncated or not a C3D file");
    header_.resize(kBlock);
    source_.read(0, kBlock, header_.data());
    if (header_[1] != kMagic) {
      fail(1, "byte 2 is " + std::to_string(header_[1]) + ", where every C3D file has 80 (0x50)",
           "this is not a C3D file");
    }
    read_parameter_section();
    read_header_and_core_parameters();
    read_events();
    if (std::optional<std::string> w = text_.warning()) warn(*w);
    read_data();
  }

 private:
  [[noreturn]] void fail(std::uint64_t offset, const std::string& message,
                         const std::string& hint = {}) const {
    ErrorPosition where;
    where.source = file_.source;
    where.byte_offset = offset;
    throw Error(Errc::format_error, message, where, hint);
  }
  void warn(const std::string& message) { file_.warnings.push_back(message); }

  std::uint16_t header_word(int word) const {  // 1-based, as the C3D guide numbers them
    return load_u16(header_.data() + 2 * (word - 1), file_.processor);
  }
  float header_float(int word) const {
    return load_float(header_.data() + 2 * (word - 1), file_.processor);
  }

  // ---- parameters ---------------------------------------------------------------------------

  void read_parameter_section() {
    int block = header_[0];
    if (block < 2)
      fail(0,
           "the header points to block " + std::to_string(block) +
               " for the parameters, but they cannot start before block 2",
           "the header is corrupt");
    parameter_offset_ = static_cast<std::uint64_t>(block - 1) * kBlock;
    if (parameter_offset_ + 4 > source_.size())
      fail(0,
           "the header puts the parameters at byte " + std::to_string(parameter_offset_) +
               ", past the end of the " + std::to_string(source_.size()) + "-byte file",
           "the file is truncated");
    std::uint8_t head[4];
    source_.read(parameter_offset_, 4, head);
    int processor = head[3];
    if (processor < 84 || processor > 86) {
      fail(parameter_offset_ + 3,
           "the processor type is " + std::to_string(processor) +
               "; C3D knows 84 (Intel), 85 (DEC) and 86 (SGI/MIPS)",
           "the parameter section is corrupt or the header points elsewhere");
    }
    file_.processor = static_cast<C3dProcessor>(processor);
    // Parameters end where the section says, but never past the file; some writers count the
    // blocks wrongly, so the entries' own chain decides where they stop.
    std::uint64_t claimed = static_cast<std::uint64_t>(std::max<int>(head[2], 1)) * kBlock;
    std::uint64_t end = std::min<std::uint64_t>(
        source_.size(), parameter_offset_ + std::max<std::uint64_t>(claimed, 255 * kBlock));
    params_.resize(static_cast<std::size_t>(end - parameter_offset_));
    source_.read(parameter_offset_, params_.size(), params_.data());
    parse_entries(claimed);
  }

  void parse_entries(std::uint64_t claimed) {
    std::size_t pos = 4;
    std::map<int, std::string> group_names;
    struct Pending {
      C3dParameter parameter;
      int group_id;
    };
    std::vector<Pending> pending;
    std::size_t beyond_claimed = 0;  // the end of the last entry read past the claimed length
    while (pos + 2 <= params_.size()) {
      std::uint64_t at = parameter_offset_ + pos;
      int length_byte = static_cast<std::int8_t>(params_[pos]);
      int id = static_cast<std::int8_t>(params_[pos + 1]);
      if (length_byte == 0 || id == 0) break;  // the end of the chain
      int length = std::abs(length_byte);
      std::size_t name_end = pos + 2 + static_cast<std::size_t>(length);
      if (name_end + 2 > params_.size()) {
        warn("parameter section: the entry at byte " + std::to_string(at) +
             " runs past the end of the file; the parameters stop there");
        break;
      }
      std::string name(reinterpret_cast<const char*>(&params_[pos + 2]),
                       static_cast<std::size_t>(length));
      bool printable =
          std::all_of(name.begin(), name.end(), [](char c) { return c >= 0x20 && c < 0x7f; });
      if (!printable) {
        // Past the section's own length this is whatever follows it (some writers leave the
        // last entry's link pointing on); inside it, it is damage worth reporting.
        if (pos < claimed)
          warn("parameter section: the entry at byte " + std::to_string(at) +
               " has an unreadable name; the parameters stop there");
        break;
      }
      int next = load_i16(&params_[name_end], file_.processor);
      std::size_t body = name_end + 2;
      std::size_t next_pos = name_end + static_cast<std::size_t>(std::max(next, 0));
      if (next < 0 || (next > 0 && next < 2)) {
        warn("parameter section: the entry '" + name + "' at byte " + std::to_string(at) +
             " points to the next entry " + std::to_string(next) +
             " bytes on, backwards; the parameters stop there");
        break;
      }
      bool last = next == 0;
      std::size_t limit = last ? params_.size() : std::min(next_pos, params_.size());
      try {
        if (id < 0) {
          C3dGroup group;
          group.id = -id;
          group.name = trim_right(name);
          group.locked = length_byte < 0;
          group.description = read_description(name, body, limit, at);
          group_names[group.id] = group.name;
          file_.groups.push_back(std::move(group));
        } else {
          pending.push_back({read_parameter(name, length_byte < 0, body, limit, at), id});
        }
      } catch (const Error& e) {
        warn("parameter section: " + e.message() + " in the entry '" + name + "' at byte " +
             std::to_string(at) + "; the parameters stop there");
        break;
      }
      if (pos >= claimed) beyond_claimed = limit;
      if (last) break;
      pos = next_pos;
    }
    if (beyond_claimed > 0) {
      warn("the parameter section says it has " + std::to_string(claimed / kBlock) +
           " block(s) but its entries run on to byte " +
           std::to_string(parameter_offset_ + beyond_claimed));
    }
    for (Pending& p : pending) {
      auto it = group_names.find(p.group_id);
      if (it == group_names.end()) {
        warn("parameter '" + p.parameter.name + "' belongs to group " + std::to_string(p.group_id) +
             ", which is not defined");
        p.parameter.group = "GROUP" + std::to_string(p.group_id);
      } else {
        p.parameter.group = it->second;
      }
      file_.parameters.push_back(std::move(p.parameter));
    }
  }

  void need(std::size_t pos, std::size_t count, std::size_t limit, std::uint64_t at) const {
    if (pos + count > limit) {
      throw Error(Errc::format_error,
                  "its data needs " + std::to_string(count) + " byte(s) at byte " +
                      std::to_string(parameter_offset_ + pos) + " but the entry ends at byte " +
                      std::to_string(parameter_offset_ + limit) + " (entry at byte " +
                      std::to_string(at) + ")");
    }
  }

  // The text of `length` bytes at `pos` of the parameter section, trailing blanks dropped.
  std::string parameter_text(std::size_t pos, std::size_t length, const std::string& field) {
    return text_.decode(
        trim_right(std::string(reinterpret_cast<const char*>(&params_[pos]), length)), field,
        parameter_offset_ + pos);
  }

  std::string read_description(const std::string& name, std::size_t pos, std::size_t limit,
                               std::uint64_t at) {
    if (pos >= limit) return {};
    std::size_t length = params_[pos];
    need(pos + 1, length, limit, at);
    return parameter_text(pos + 1, length, "the description of " + trim_right(name));
  }

  C3dParameter read_parameter(const std::string& name, bool locked, std::size_t pos,
                              std::size_t limit, std::uint64_t at) {
    C3dParameter p;
    p.name = trim_right(name);
    p.locked = locked;
    need(pos, 2, limit, at);
    int type = static_cast<std::int8_t>(params_[pos]);
    if (type != -1 && type != 1 && type != 2 && type != 4) {
      throw Error(Errc::format_error, "type " + std::to_string(type) +
                                          " is none of -1 (char), 1 (byte), 2 (int16), 4 (float)");
    }
    p.type = static_cast<C3dParameter::Type>(type);
    int dimension_count = params_[pos + 1];
    if (dimension_count > 7)
      throw Error(Errc::format_error,
                  std::to_string(dimension_count) + " dimensions, more than the 7 C3D allows");
    pos += 2;
    need(pos, static_cast<std::size_t>(dimension_count), limit, at);
    for (int d = 0; d < dimension_count; ++d)
      p.dimensions.push_back(params_[pos + static_cast<std::size_t>(d)]);
    pos += static_cast<std::size_t>(dimension_count);
    std::size_t elements = p.element_count();  // at most 255^7, but checked against the entry next
    std::size_t width = static_cast<std::size_t>(std::abs(type));
    if (elements > (limit - std::min(limit, pos)) / width) {
      throw Error(Errc::format_error, "its " + std::to_string(elements) + " values of " +
                                          std::to_string(width) +
                                          " byte(s) do not fit in the entry");
    }
    const std::uint8_t* data = &params_[pos];
    switch (p.type) {
      case C3dParameter::Type::character: {
        // The first dimension is the length of each string; a 0- or 1-dimensional parameter is
        // one string.
        std::size_t column =
            p.dimensions.size() <= 1 ? elements : static_cast<std::size_t>(p.dimensions[0]);
        std::size_t columns = p.dimensions.size() <= 1 ? 1 : (column == 0 ? 0 : elements / column);
        const std::size_t first = static_cast<std::size_t>(data - params_.data());
        for (std::size_t c = 0; c < columns; ++c) {
          p.strings.push_back(parameter_text(first + c * column, column,
                                             p.name + "[" + std::to_string(c + 1) + "]"));
        }
        break;
      }
      case C3dParameter::Type::byte:
        for (std::size_t i = 0; i < elements; ++i) p.numbers.push_back(data[i]);
        break;
      case C3dParameter::Type::integer:
        for (std::size_t i = 0; i < elements; ++i)
          p.numbers.push_back(load_i16(data + 2 * i, file_.processor));
        break;
      case C3dParameter::Type::real:
        for (std::size_t i = 0; i < elements; ++i)
          p.numbers.push_back(load_float(data + 4 * i, file_.processor));
        break;
    }
    p.description = read_description(p.name, pos + elements * width, limit, at);
    return p;
  }

  const C3dParameter* find(const std::string& group, const std::string& name) const {
    return file_.parameter(group, name);
  }

  // Labels of a group: NAME, then NAME2, NAME3, ... for files with more than 255 of them.
  std::vector<std::string> strings(const std::string& group, const std::string& name) const {
    std::vector<std::string> all;
    for (int part = 1; part < 100; ++part) {
      const C3dParameter* p = find(group, part == 1 ? name : name + std::to_string(part));
      if (p == nullptr) break;
      all.insert(all.end(), p->strings.begin(), p->strings.end());
    }
    return all;
  }

  std::vector<double> numbers(const std::string& group, const std::string& name) const {
    std::vector<double> all;
    for (int part = 1; part < 100; ++part) {
      const C3dParameter* p = find(group, part == 1 ? name : name + std::to_string(part));
      if (p == nullptr) break;
      all.insert(all.end(), p->numbers.begin(), p->numbers.end());
    }
    return all;
  }

  // ---- header and the parameters it is checked against ---------------------------------------

  void read_header_and_core_parameters() {
    std::size_t header_points = header_word(2);
    std::size_t header_analog_per_frame = header_word(3);
    file_.first_frame = header_word(4);
    std::int64_t last_frame = header_word(5);
    file_.max_interpolation_gap = header_word(6);
    file_.point_scale = header_float(7);
    data_block_ = header_word(9);
    std::size_t header_analog_samples = header_word(10);
    file_.point_rate = header_float(11);

    std::size_t points = header_points;
    if (const C3dParameter* used = find("POINT", "USED"); used && !used->numbers.empty()) {
      points = static_cast<std::size_t>(used->number(0, true));
      if (points != header_points)
        warn("the header says " + std::to_string(header_points) + " points but POINT:USED says " +
             std::to_string(points) + "; POINT:USED is used");
    }
    if (const C3dParameter* scale = find("POINT", "SCALE"); scale && !scale->numbers.empty()) {
      double value = scale->number();
      if (value != file_.point_scale && std::isfinite(value)) {
        if (std::fabs(value - file_.point_scale) > 1e-6 * std::fabs(value))
          warn("the header's scale " + std::to_string(file_.point_scale) +
               " differs from POINT:SCALE " + std::to_string(value) + "; POINT:SCALE is used");
        file_.point_scale = value;
      }
    }
    if (!std::isfinite(file_.point_scale) || file_.point_scale == 0)
      fail(12,
           "the point scale is " + std::to_string(file_.point_scale) +
               ", which can be neither int16 units nor the float marker",
           "the header is corrupt");
    file_.storage = file_.point_scale < 0 ? C3dStorage::real : C3dStorage::integer;
    if (const C3dParameter* rate = find("POINT", "RATE");
        rate && !rate->numbers.empty() && rate->number() > 0) {
      if (std::fabs(rate->number() - file_.point_rate) > 1e-3)
        warn("the header's frame rate " + std::to_string(file_.point_rate) +
             " differs from POINT:RATE " + std::to_string(rate->number()) + "; POINT:RATE is used");
      file_.point_rate = rate->number();
    }
    if (const C3dParameter* start = find("POINT", "DATA_START"); start && !start->numbers.empty()) {
      std::size_t block = static_cast<std::size_t>(start->number(0, true));
      if (block != data_block_ && block > 0) {
        warn("the header puts the data at block " + std::to_string(data_block_) +
             " but POINT:DATA_START says " + std::to_string(block) + "; POINT:DATA_START is used");
        data_block_ = block;
      }
    }
    // Frames: the header holds 16 bits and saturates at 65535; longer files, or files whose
    // frame numbers pass 65535, say more in TRIAL and POINT:LONG_FRAMES.
    std::int64_t frames = last_frame - file_.first_frame + 1;
    bool header_saturated = file_.first_frame == 65535 || last_frame == 65535;
    if (const C3dParameter* f = find("POINT", "FRAMES"); f && !f->numbers.empty()) {
      std::int64_t value = static_cast<std::int64_t>(
          f->type == C3dParameter::Type::real ? f->number() : f->number(0, true));
      if (value != frames && value > 0) {
        if (frames > 0 && !header_saturated)
          warn("the header's frames " + std::to_string(file_.first_frame) + "–" +
               std::to_string(last_frame) + " disagree with POINT:FRAMES " + std::to_string(value) +
               "; POINT:FRAMES is used");
        frames = value;
      }
    }
    const C3dParameter* actual_start = find("TRIAL", "ACTUAL_START_FIELD");
    const C3dParameter* actual_end = find("TRIAL", "ACTUAL_END_FIELD");
    if (actual_start && actual_end && actual_start->numbers.size() >= 2 &&
        actual_end->numbers.size() >= 2) {
      auto field = [](const C3dParameter* p) {
        return static_cast<std::int64_t>(p->number(0, true)) +
               65536 * static_cast<std::int64_t>(p->number(1, true));
      };
      std::int64_t first = field(actual_start), last = field(actual_end);
      if (last >= first) {
        file_.first_frame = first;
        frames = last - first + 1;
      } else {
        warn("TRIAL:ACTUAL_END_FIELD " + std::to_string(last) +
             " comes before ACTUAL_START_FIELD " + std::to_string(first) + "; they are ignored");
      }
    }
    if (const C3dParameter* long_frames = find("POINT", "LONG_FRAMES");
        long_frames && !long_frames->numbers.empty()) {
      std::int64_t value = static_cast<std::int64_t>(long_frames->number());
      if (long_frames->type == C3dParameter::Type::integer && long_frames->numbers.size() >= 2) {
        value = static_cast<std::int64_t>(long_frames->number(0, true)) +
                65536 * static_cast<std::int64_t>(long_frames->number(1, true));
      }
      if (value > frames) frames = value;
    }
    if (frames < 0)
      fail(6,
           "the header's first frame " + std::to_string(file_.first_frame) +
               " comes after its last frame " + std::to_string(last_frame),
           "the header is corrupt");
    file_.frame_count = frames;

    file_.point_labels = strings("POINT", "LABELS");
    file_.point_descriptions = strings("POINT", "DESCRIPTIONS");
    if (const C3dParameter* units = find("POINT", "UNITS"); units && !units->strings.empty())
      file_.point_units = units->strings[0];
    if (file_.point_labels.size() > points) file_.point_labels.resize(points);
    if (file_.point_labels.size() < points && !find("POINT", "LABELS")) {
      warn("POINT:LABELS is missing; the points are named by number");
    }
    for (std::size_t i = file_.point_labels.size(); i < points; ++i) {
      file_.point_labels.push_back("P" + std::to_string(i + 1));
    }
    file_.point_descriptions.resize(points);

    // Analog channels.
    std::size_t channels = 0;
    if (const C3dParameter* used = find("ANALOG", "USED"); used && !used->numbers.empty())
      channels = static_cast<std::size_t>(used->number(0, true));
    std::size_t samples = header_analog_samples;
    if (const C3dParameter* rate = find("ANALOG", "RATE");
        rate && !rate->numbers.empty() && rate->number() > 0) {
      file_.analog_rate = rate->number();
      if (file_.point_rate > 0) {
        double ratio = file_.analog_rate / file_.point_rate;
        std::size_t from_rates = static_cast<std::size_t>(std::lround(ratio));
        if (channels > 0 && from_rates != samples &&
            std::fabs(ratio - static_cast<double>(from_rates)) < 1e-6) {
          if (samples != 0)
            warn("the header says " + std::to_string(samples) +
                 " analog samples per frame but ANALOG:RATE / POINT:RATE gives " +
                 std::to_string(from_rates) + "; the rates are used");
          samples = from_rates;
        }
      }
    }
    if (channels == 0 && header_analog_per_frame > 0 && samples > 0) {
      channels = header_analog_per_frame / samples;
      warn("ANALOG:USED is missing; " + std::to_string(channels) +
           " channels are inferred from the header");
    }
    if (channels > 0 && samples == 0)
      fail(18, std::to_string(channels) + " analog channels but 0 analog samples per frame",
           "the header's word 10 or ANALOG:RATE is wrong");
    if (channels > 0 && header_analog_per_frame != channels * samples) {
      warn("the header says " + std::to_string(header_analog_per_frame) +
           " analog values per frame but " + std::to_string(channels) + " channels × " +
           std::to_string(samples) + " samples is " + std::to_string(channels * samples));
    }
    if (channels == 0) samples = 0;
    file_.analog_samples_per_frame = static_cast<int>(samples);
    if (file_.analog_rate == 0) file_.analog_rate = file_.point_rate * static_cast<double>(samples);
    file_.analog_labels = strings("ANALOG", "LABELS");
    file_.analog_labels.resize(channels);
    for (std::size_t i = 0; i < channels; ++i) {
      if (file_.analog_labels[i].empty()) file_.analog_labels[i] = "A" + std::to_string(i + 1);
    }
    file_.analog_units = strings("ANALOG", "UNITS");
    file_.analog_units.resize(channels);
    file_.analog_descriptions = strings("ANALOG", "DESCRIPTIONS");
    file_.analog_descriptions.resize(channels);
    file_.analog_offsets = numbers("ANALOG", "OFFSET");
    file_.analog_scales = numbers("ANALOG", "SCALE");
    if (channels > 0 && file_.analog_offsets.size() < channels)
      warn("ANALOG:OFFSET has " + std::to_string(file_.analog_offsets.size()) + " values for " +
           std::to_string(channels) + " channels; the rest are 0");
    if (channels > 0 && file_.analog_scales.size() < channels)
      warn("ANALOG:SCALE has " + std::to_string(file_.analog_scales.size()) + " values for " +
           std::to_string(channels) + " channels; the rest are 1");
    file_.analog_offsets.resize(channels, 0.0);
    file_.analog_scales.resize(channels, 1.0);
    if (const C3dParameter* general = find("ANALOG", "GEN_SCALE");
        general && !general->numbers.empty())
      file_.analog_general_scale = general->number();
    if (const C3dParameter* format = find("ANALOG", "FORMAT"); format && !format->strings.empty())
      file_.analog_unsigned = format->strings[0] == "UNSIGNED";
    if (file_.analog_unsigned) {
      // An unsigned offset above 32767 is stored as a negative int16.
      for (double& offset : file_.analog_offsets) {
        if (offset < 0) offset += 65536;
      }
    }
  }

  void read_events() {
    if (const C3dParameter* used = find("EVENT", "USED"); used && !used->numbers.empty()) {
      std::size_t count = static_cast<std::size_t>(used->number(0, true));
      std::vector<double> times = numbers("EVENT", "TIMES");
      std::vector<std::string> labels = strings("EVENT", "LABELS");
      std::vector<std::string> contexts = strings("EVENT", "CONTEXTS");
      std::vector<std::string> descriptions = strings("EVENT", "DESCRIPTIONS");
      if (times.size() < 2 * count)
        warn("EVENT:TIMES holds " + std::to_string(times.size() / 2) + " times for " +
             std::to_string(count) + " events; the rest are dropped");
      count = std::min(count, times.size() / 2);
      for (std::size_t i = 0; i < count; ++i) {
        C3dEvent e;
        e.time_s = 60.0 * times[2 * i] + times[2 * i + 1];  // minutes, seconds
        e.label = i < labels.size() ? labels[i] : "E" + std::to_string(i + 1);
        e.context = i < contexts.size() ? contexts[i] : "";
        e.description = i < descriptions.size() ? descriptions[i] : "";
        file_.events.push_back(std::move(e));
      }
      return;
    }
    if (header_word(150) != kEventKey) return;
    std::size_t count = std::min<std::size_t>(header_word(151), 18);
    for (std::size_t i = 0; i < count; ++i) {
      C3dEvent e;
      e.time_s = load_float(header_.data() + 304 + 4 * i, file_.processor);
      e.displayed = header_[376 + i] != 0;
      e.label = text_.decode(
          trim_right(std::string(reinterpret_cast<const char*>(header_.data() + 396 + 4 * i), 4)),
          "the header's event label " + std::to_string(i + 1), 396 + 4 * i);
      file_.events.push_back(std::move(e));
    }
  }

  // ---- data ----------------------------------------------------------------------------------

  void read_data() {
    std::size_t points = file_.point_count();
    std::size_t channels = file_.analog_channel_count();
    std::size_t samples = static_cast<std::size_t>(file_.analog_samples_per_frame);
    std::size_t width = file_.storage == C3dStorage::real ? 4 : 2;
    std::size_t frame_bytes = (points * 4 + channels * samples) * width;
    std::uint64_t frames = static_cast<std::uint64_t>(file_.frame_count);
    if (data_block_ < 2)
      fail(16, "the data is said to start at block " + std::to_string(data_block_),
           "the header is corrupt");
    std::uint64_t offset = static_cast<std::uint64_t>(data_block_ - 1) * kBlock;
    if (offset < parameter_offset_ + 4)
      fail(16,
           "the data is said to start at byte " + std::to_string(offset) +
               ", inside the header or before the parameters at byte " +
               std::to_string(parameter_offset_),
           "the header is corrupt");
    if (frame_bytes == 0 || frames == 0) {
      file_.positions.clear();
      file_.residuals.clear();
      file_.camera_masks.clear();
      file_.analog.clear();
      return;
    }
    std::uint64_t available =
        offset <= source_.size() ? (source_.size() - offset) / frame_bytes : 0;
    if (available < frames) {
      const std::string held = "the data section holds " + std::to_string(available) +
                               " whole frame(s) of the " + std::to_string(frames) +
                               " the file declares (" + std::to_string(frame_bytes) +
                               " bytes each, from byte " + std::to_string(offset) + ")";
      if (available == 0)
        fail(offset, held, "the file is truncated: copy it again from the capture machine");
      file_.missing_frames = static_cast<std::int64_t>(frames - available);
      char missing[64] = "";
      if (file_.point_rate > 0)
        std::snprintf(missing, sizeof missing, " (%.3f s)",
                      static_cast<double>(file_.missing_frames) / file_.point_rate);
      warn(held + ": the file is short by " + std::to_string(file_.missing_frames) + " frame(s)" +
           missing + "; the " + std::to_string(available) + " are read");
      frames = available;
      file_.frame_count = static_cast<std::int64_t>(available);
    }
    // Sized only now, by counts checked against the bytes that are really there.
    file_.positions.resize(frames * points * 3);
    file_.residuals.resize(frames * points);
    file_.camera_masks.resize(frames * points);
    file_.analog.resize(frames * samples * channels);
    std::size_t chunk_frames = std::max<std::size_t>(1, (256u << 10) / frame_bytes);
    std::vector<std::uint8_t> chunk(chunk_frames * frame_bytes);
    for (std::uint64_t frame = 0; frame < frames; frame += chunk_frames) {
      std::size_t count =
          static_cast<std::size_t>(std::min<std::uint64_t>(chunk_frames, frames - frame));
      source_.read(offset + frame * frame_bytes, count * frame_bytes, chunk.data());
      decode_chunk(chunk.data(), static_cast<std::size_t>(frame), count, frame_bytes);
    }
    read_unrecorded_residuals();
    if (file_.storage == C3dStorage::integer) drop_wrapped_coordinates();
  }

  // A writer whose scale is too fine for the lab (0.049 mm reaches only 1.6 m) lets a
  // coordinate overflow its int16 and wrap to the other end of the range: the point jumps by
  // metres between two frames. Such a jump (more than half the range) starts a run of wrapped
  // samples, which the jump back ends; they are read as missing, not as a point 3 m away.
  void drop_wrapped_coordinates() {
    const std::size_t points = file_.point_count();
    const std::size_t frames = static_cast<std::size_t>(file_.frame_count);
    const float scale = static_cast<float>(std::fabs(file_.point_scale));
    if (scale <= 0) return;
    const float half_range = 32768.0f * scale;
    for (std::size_t m = 0; m < points; ++m) {
      bool inside_wrap = false, previous_seen = false;
      std::size_t wrapped = 0, first_wrapped = 0, last_wrapped = 0;
      for (std::size_t f = 0; f < frames; ++f) {
        const std::size_t i = f * points + m;
        const bool seen = file_.residuals[i] >= 0;
        if (seen && previous_seen) {
          const float* xyz = file_.positions.data() + 3 * i;
          for (int axis = 0; axis < 3; ++axis)
            if (std::fabs(xyz[axis] - xyz[axis - 3 * static_cast<int>(points)]) > half_range) {
              inside_wrap = !inside_wrap;
              break;
            }
        }
        previous_seen = seen;
        if (!seen || !inside_wrap) continue;
        if (wrapped++ == 0) first_wrapped = f;
        last_wrapped = f;
        file_.residuals[i] = -1;
        file_.camera_masks[i] = 0;
      }
      if (wrapped == 0) continue;
      char range[160];
      std::snprintf(range, sizeof range,
                    "%zu sample(s) in frames %lld-%lld overflow the int16 range (+-%.0f mm at "
                    "this file's scale of %g mm) and wrap around",
                    wrapped, static_cast<long long>(file_.first_frame + first_wrapped),
                    static_cast<long long>(file_.first_frame + last_wrapped), half_range,
                    static_cast<double>(scale));
      const std::string label =
          m < file_.point_labels.size() ? file_.point_labels[m] : "#" + std::to_string(m + 1);
      warn("point " + label + ": " + range +
           "; they are read as missing (export the take as float C3D to keep them)");
    }
  }

  // A file whose every residual word is -1 while its points have coordinates did not record
  // residuals at all: its points are valid wherever they are not at the origin (where the C3D
  // guide puts invalid ones), rather than the whole capture occluded.
  void read_unrecorded_residuals() {
    const std::vector<std::int16_t>& r = file_.residuals;
    if (r.empty() || std::any_of(r.begin(), r.end(), [](std::int16_t v) { return v >= 0; })) return;
    const std::vector<float>& p = file_.positions;
    if (std::all_of(p.begin(), p.end(), [](float v) { return v == 0; })) return;
    file_.residuals_unrecorded = true;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const bool at_origin = p[3 * i] == 0 && p[3 * i + 1] == 0 && p[3 * i + 2] == 0;
      file_.residuals[i] = at_origin ? -1 : 0;
    }
  }

  // One instantiation per processor and storage, so that the inner loops hold no branch on
  // either.
  void decode_chunk(const std::uint8_t* bytes, std::size_t first, std::size_t count,
                    std::size_t frame_bytes) {
    bool real = file_.storage == C3dStorage::real;
    switch (file_.processor) {
      case C3dProcessor::intel:
        return real ? decode<true, C3dProcessor::intel>(bytes, first, count, frame_bytes)
                    : decode<false, C3dProcessor::intel>(bytes, first, count, frame_bytes);
      case C3dProcessor::dec:
        return real ? decode<true, C3dProcessor::dec>(bytes, first, count, frame_bytes)
                    : decode<false, C3dProcessor::dec>(bytes, first, count, frame_bytes);
      case C3dProcessor::mips:
        return real ? decode<true, C3dProcessor::mips>(bytes, first, count, frame_bytes)
                    : decode<false, C3dProcessor::mips>(bytes, first, count, frame_bytes);
    }
  }

  template <bool kReal, C3dProcessor processor>
  void decode(const std::uint8_t* bytes, std::size_t first, std::size_t count,
              std::size_t frame_bytes) {
    const std::size_t points = file_.point_count();
    const std::size_t channels = file_.analog_channel_count();
    const std::size_t samples = static_cast<std::size_t>(file_.analog_samples_per_frame);
    const float coordinate_scale = kReal ? 1.0f : static_cast<float>(std::fabs(file_.point_scale));
    auto value = [](const std::uint8_t* p) -> float {
      if constexpr (kReal)
        return load_float(p, processor);
      else
        return static_cast<float>(load_i16(p, processor));
    };
    constexpr std::size_t width = kReal ? 4 : 2;
    std::vector<float> analog_gain(channels), analog_offset(channels);
    for (std::size_t c = 0; c < channels; ++c) {
      analog_gain[c] = static_cast<float>(file_.analog_scales[c] * file_.analog_general_scale);
      analog_offset[c] = static_cast<float>(file_.analog_offsets[c]);
    }
    for (std::size_t f = 0; f < count; ++f) {
      const std::uint8_t* p = bytes + f * frame_bytes;
      std::size_t base = (first + f) * points;
      float* position = file_.positions.data() + 3 * base;
      for (std::size_t m = 0; m < points; ++m, p += 4 * width) {
        // The fourth word: camera mask in the high byte, residual (in |scale| units) in the low
        // byte; negative means the point is invalid. Float files store the same word as a float.
        int word = kReal ? residual_word(load_float(p + 3 * width, processor))
                         : static_cast<int>(load_i16(p + 3 * width, processor));
        bool invalid = word < 0;
        position[3 * m] = value(p) * coordinate_scale;
        position[3 * m + 1] = value(p + width) * coordinate_scale;
        position[3 * m + 2] = value(p + 2 * width) * coordinate_scale;
        file_.residuals[base + m] = static_cast<std::int16_t>(invalid ? -1 : word & 0xff);
        file_.camera_masks[base + m] = invalid ? 0 : static_cast<std::uint8_t>((word >> 8) & 0x7f);
      }
      float* analog = file_.analog.data() + (first + f) * samples * channels;
      for (std::size_t s = 0, c = 0; s < samples * channels;
           ++s, p += width, c = c + 1 == channels ? 0 : c + 1) {
        float raw = kReal ? load_float(p, processor)
                          : (file_.analog_unsigned ? static_cast<float>(load_u16(p, processor))
                                                   : static_cast<float>(load_i16(p, processor)));
        analog[s] = (raw - analog_offset[c]) * analog_gain[c];
      }
    }
  }

  ByteSource& source_;
  C3dFile& file_;
  std::vector<std::uint8_t> header_;
  std::vector<std::uint8_t> params_;
  FileTextDecoder text_;
  std::uint64_t parameter_offset_ = 0;
  std::size_t data_block_ = 0;
};

}  // namespace

const char* c3d_processor_name(C3dProcessor processor) {
  switch (processor) {
    case C3dProcessor::intel:
      return "Intel";
    case C3dProcessor::dec:
      return "DEC (VAX)";
    case C3dProcessor::mips:
      return "SGI/MIPS";
  }
  return "unknown";
}

std::size_t C3dParameter::element_count() const {
  std::size_t count = 1;
  for (int d : dimensions) count *= static_cast<std::size_t>(d);
  return count;
}

double C3dParameter::number(std::size_t index, bool as_unsigned) const {
  if (index >= numbers.size()) return 0;
  double value = numbers[index];
  if (as_unsigned && type == Type::integer && value < 0) value += 65536;
  return value;
}

std::array<float, 3> C3dFile::point(std::int64_t frame, std::size_t marker) const {
  std::size_t i = (static_cast<std::size_t>(frame) * point_count() + marker) * 3;
  return {positions[i], positions[i + 1], positions[i + 2]};
}

bool C3dFile::valid(std::int64_t frame, std::size_t marker) const {
  return residuals[static_cast<std::size_t>(frame) * point_count() + marker] >= 0;
}

float C3dFile::residual(std::int64_t frame, std::size_t marker) const {
  std::int16_t code = residuals[static_cast<std::size_t>(frame) * point_count() + marker];
  return code < 0 ? -1.0f : static_cast<float>(code * std::fabs(point_scale));
}

float C3dFile::analog_value(std::size_t sample, std::size_t channel) const {
  return analog[sample * analog_channel_count() + channel];
}

const C3dParameter* C3dFile::parameter(const std::string& group, const std::string& name) const {
  for (const C3dParameter& p : parameters) {
    if (p.group == group && p.name == name) return &p;
  }
  return nullptr;
}

int C3dFile::point_index(const std::string& label) const {
  for (std::size_t i = 0; i < point_labels.size(); ++i) {
    if (point_labels[i] == label) return static_cast<int>(i);
  }
  return -1;
}

C3dFile read_c3d(const std::string& path) {
  C3dFile file;
  read_c3d_into(path, file);
  return file;
}

void read_c3d_into(const std::string& path, C3dFile& file) {
  FileSource source(path);
  C3dReader(source, path, file).run();
}

C3dFile parse_c3d(std::span<const std::uint8_t> bytes, std::string source) {
  MemorySource memory(bytes);
  C3dFile file;
  C3dReader(memory, std::move(source), file).run();
  return file;
}

}  // namespace swh::formats
