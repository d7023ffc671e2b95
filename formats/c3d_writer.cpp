// C3D writing: the parameters of the file regenerated where they describe the data, the data in
// the chosen processor's encoding and storage.
#include <algorithm>
#include <cmath>
#include <set>

#include "core/file.hpp"
#include "formats/c3d.hpp"
#include "formats/c3d_encoding.hpp"
#include "swh/error.hpp"

namespace swh::formats {

using namespace c3d_detail;

namespace {

// Parameters the writer computes from the data; the file's own copies of them are dropped.
bool regenerated(const C3dParameter& p) {
  static const std::set<std::pair<std::string, std::string>> exact = {
      {"POINT", "USED"},
      {"POINT", "FRAMES"},
      {"POINT", "SCALE"},
      {"POINT", "RATE"},
      {"POINT", "DATA_START"},
      {"POINT", "UNITS"},
      {"POINT", "LONG_FRAMES"},
      {"ANALOG", "USED"},
      {"ANALOG", "RATE"},
      {"ANALOG", "GEN_SCALE"},
      {"ANALOG", "FORMAT"},
      {"TRIAL", "ACTUAL_START_FIELD"},
      {"TRIAL", "ACTUAL_END_FIELD"},
      {"EVENT", "USED"},
      {"EVENT", "TIMES"},
      {"EVENT", "LABELS"},
      {"EVENT", "CONTEXTS"},
      {"EVENT", "DESCRIPTIONS"}};
  if (exact.contains({p.group, p.name})) return true;
  // LABELS, LABELS2, LABELS3, ... and the like.
  auto numbered = [&](const std::string& group, const std::string& base) {
    if (p.group != group || !p.name.starts_with(base)) return false;
    std::string rest = p.name.substr(base.size());
    return rest.empty() || rest.find_first_not_of("0123456789") == std::string::npos;
  };
  return numbered("POINT", "LABELS") || numbered("POINT", "DESCRIPTIONS") ||
         numbered("ANALOG", "LABELS") || numbered("ANALOG", "UNITS") ||
         numbered("ANALOG", "DESCRIPTIONS") || numbered("ANALOG", "SCALE") ||
         numbered("ANALOG", "OFFSET");
}

C3dParameter number_parameter(const std::string& group, const std::string& name,
                              C3dParameter::Type type, std::vector<double> values,
                              std::vector<int> dimensions) {
  C3dParameter p;
  p.group = group;
  p.name = name;
  p.type = type;
  p.numbers = std::move(values);
  p.dimensions = std::move(dimensions);
  return p;
}

C3dParameter scalar(const std::string& group, const std::string& name, C3dParameter::Type type,
                    double value) {
  return number_parameter(group, name, type, {value}, {});
}

C3dParameter text(const std::string& group, const std::string& name, const std::string& value) {
  C3dParameter p;
  p.group = group;
  p.name = name;
  p.type = C3dParameter::Type::character;
  p.strings = {value};
  p.dimensions = {static_cast<int>(value.size())};
  return p;
}

// Strings as C3D stores them: [longest, count], split into NAME, NAME2, ... of 255 each.
void add_strings(std::vector<C3dParameter>& out, const std::string& group, const std::string& name,
                 const std::vector<std::string>& values) {
  std::size_t longest = 1;
  for (const std::string& v : values) longest = std::max(longest, v.size());
  if (longest > 255)
    throw Error(Errc::invalid_argument,
                group + ":" + name + " has a string of " + std::to_string(longest) +
                    " characters; C3D stores at most 255",
                {}, "shorten the label");
  for (std::size_t part = 0; part * 255 < std::max<std::size_t>(values.size(), 1); ++part) {
    C3dParameter p;
    p.group = group;
    p.name = part == 0 ? name : name + std::to_string(part + 1);
    p.type = C3dParameter::Type::character;
    std::size_t begin = part * 255, end = std::min(values.size(), begin + 255);
    p.strings.assign(values.begin() + static_cast<std::ptrdiff_t>(begin),
                     values.begin() + static_cast<std::ptrdiff_t>(end));
    p.dimensions = {static_cast<int>(longest), static_cast<int>(end - begin)};
    out.push_back(std::move(p));
  }
}

void add_numbers(std::vector<C3dParameter>& out, const std::string& group, const std::string& name,
                 C3dParameter::Type type, const std::vector<double>& values) {
  for (std::size_t part = 0; part * 255 < std::max<std::size_t>(values.size(), 1); ++part) {
    std::size_t begin = part * 255, end = std::min(values.size(), begin + 255);
    out.push_back(
        number_parameter(group, part == 0 ? name : name + std::to_string(part + 1), type,
                         std::vector<double>(values.begin() + static_cast<std::ptrdiff_t>(begin),
                                             values.begin() + static_cast<std::ptrdiff_t>(end)),
                         {static_cast<int>(end - begin)}));
  }
}

class Bytes {
 public:
  explicit Bytes(C3dProcessor processor) : processor_(processor) {}
  void u8(std::uint8_t v) { data.push_back(v); }
  void i8(int v) { data.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(v))); }
  void u16(std::uint16_t v) {
    std::size_t at = data.size();
    data.resize(at + 2);
    store_u16(v, data.data() + at, processor_);
  }
  void f32(float v) {
    std::size_t at = data.size();
    data.resize(at + 4);
    store_float(v, data.data() + at, processor_);
  }
  void patch_u16(std::size_t at, std::uint16_t v) { store_u16(v, data.data() + at, processor_); }
  void chars(const std::string& s, std::size_t width) {
    for (std::size_t i = 0; i < width; ++i)
      data.push_back(static_cast<std::uint8_t>(i < s.size() ? s[i] : ' '));
  }
  std::vector<std::uint8_t> data;

 private:
  C3dProcessor processor_;
};

std::uint16_t int16_bits(double value, const std::string& what) {
  double rounded = std::nearbyint(value);
  if (rounded < -32768 || rounded > 65535) {
    throw Error(Errc::invalid_argument,
                what + " " + std::to_string(value) + " does not fit in 16 bits", {},
                "store it as a float parameter");
  }
  return static_cast<std::uint16_t>(static_cast<std::int32_t>(rounded) & 0xffff);
}

void serialise_parameter(Bytes& out, const C3dParameter& p, int group_id, bool last) {
  std::string name = p.name.substr(0, 127);
  out.i8(p.locked ? -static_cast<int>(name.size()) : static_cast<int>(name.size()));
  out.i8(group_id);
  out.chars(name, name.size());
  std::size_t offset_at = out.data.size();
  out.u16(0);
  out.i8(static_cast<int>(p.type));
  out.u8(static_cast<std::uint8_t>(p.dimensions.size()));
  for (int d : p.dimensions) out.u8(static_cast<std::uint8_t>(d));
  std::size_t elements = p.element_count();
  switch (p.type) {
    case C3dParameter::Type::character: {
      std::size_t width =
          p.dimensions.size() <= 1 ? elements : static_cast<std::size_t>(p.dimensions[0]);
      std::size_t count = p.dimensions.size() <= 1 ? 1 : (width == 0 ? 0 : elements / width);
      for (std::size_t i = 0; i < count; ++i)
        out.chars(i < p.strings.size() ? p.strings[i] : "", width);
      break;
    }
    case C3dParameter::Type::byte:
      for (std::size_t i = 0; i < elements; ++i)
        out.u8(static_cast<std::uint8_t>(i < p.numbers.size() ? p.numbers[i] : 0));
      break;
    case C3dParameter::Type::integer:
      for (std::size_t i = 0; i < elements; ++i)
        out.u16(int16_bits(i < p.numbers.size() ? p.numbers[i] : 0, p.group + ":" + p.name));
      break;
    case C3dParameter::Type::real:
      for (std::size_t i = 0; i < elements; ++i)
        out.f32(static_cast<float>(i < p.numbers.size() ? p.numbers[i] : 0));
      break;
  }
  std::string description = p.description.substr(0, 255);
  out.u8(static_cast<std::uint8_t>(description.size()));
  out.chars(description, description.size());
  // The offset to the next entry counts from the offset word itself.
  out.patch_u16(offset_at, static_cast<std::uint16_t>(last ? 0 : out.data.size() - offset_at));
}

void serialise_group(Bytes& out, const C3dGroup& g, bool last) {
  std::string name = g.name.substr(0, 127);
  out.i8(g.locked ? -static_cast<int>(name.size()) : static_cast<int>(name.size()));
  out.i8(-g.id);
  out.chars(name, name.size());
  std::size_t offset_at = out.data.size();
  out.u16(0);
  std::string description = g.description.substr(0, 255);
  out.u8(static_cast<std::uint8_t>(description.size()));
  out.chars(description, description.size());
  out.patch_u16(offset_at, static_cast<std::uint16_t>(last ? 0 : out.data.size() - offset_at));
}

double choose_scale(const C3dFile& file, const C3dWriteOptions& options) {
  if (options.storage == C3dStorage::real) {
    double unit = std::fabs(file.point_scale);
    return -(unit > 0 && std::isfinite(unit) ? unit : 0.1);
  }
  float largest = 0;
  for (std::size_t i = 0; i < file.residuals.size(); ++i) {
    if (file.residuals[i] < 0) continue;
    for (int axis = 0; axis < 3; ++axis)
      largest =
          std::max(largest, std::fabs(file.positions[3 * i + static_cast<std::size_t>(axis)]));
  }
  if (options.point_scale > 0) {
    if (largest / options.point_scale > 32767) {
      throw Error(Errc::invalid_argument,
                  "a coordinate of " + std::to_string(largest) +
                      " does not fit in int16 units of " + std::to_string(options.point_scale),
                  {}, "choose a larger scale, or float storage");
    }
    return options.point_scale;
  }
  double source = std::fabs(file.point_scale);
  if (file.storage == C3dStorage::integer && source > 0 && largest / source <= 32767) return source;
  return largest > 0 ? static_cast<double>(largest) / 32000.0 : 0.1;
}

}  // namespace

std::vector<std::uint8_t> write_c3d(const C3dFile& file, const C3dWriteOptions& options) {
  const std::size_t points = file.point_count();
  const std::size_t channels = file.analog_channel_count();
  const std::size_t samples = static_cast<std::size_t>(file.analog_samples_per_frame);
  const std::size_t frames = static_cast<std::size_t>(file.frame_count);
  if (file.positions.size() != frames * points * 3 || file.residuals.size() != frames * points ||
      file.analog.size() != frames * samples * channels) {
    throw Error(Errc::invalid_argument, "the C3D data arrays do not match its " +
                                            std::to_string(frames) + " frames, " +
                                            std::to_string(points) + " points and " +
                                            std::to_string(channels) + " analog channels");
  }
  if (points > 65535 || channels * samples > 65535)
    throw Error(Errc::invalid_argument,
                "more points or analog values per frame than a C3D header can count (65535)");
  const bool real = options.storage == C3dStorage::real;
  const double scale = choose_scale(file, options);
  const std::int64_t first = file.first_frame;
  const std::int64_t last = first + static_cast<std::int64_t>(frames) - 1;

  // Parameters: the file's own, less those computed here, then the computed ones.
  std::vector<C3dParameter> parameters;
  for (const C3dParameter& p : file.parameters) {
    if (!regenerated(p)) parameters.push_back(p);
  }
  using Type = C3dParameter::Type;
  parameters.push_back(scalar("POINT", "USED", Type::integer, static_cast<double>(points)));
  parameters.push_back(scalar("POINT", "FRAMES", Type::integer,
                              static_cast<double>(std::min<std::size_t>(frames, 65535))));
  parameters.push_back(scalar("POINT", "SCALE", Type::real, scale));
  parameters.push_back(scalar("POINT", "RATE", Type::real, file.point_rate));
  parameters.push_back(scalar("POINT", "DATA_START", Type::integer, 0));  // set below
  parameters.push_back(text("POINT", "UNITS", file.point_units.empty() ? "mm" : file.point_units));
  add_strings(parameters, "POINT", "LABELS", file.point_labels);
  add_strings(parameters, "POINT", "DESCRIPTIONS", file.point_descriptions);
  if (last > 65535) {
    // Beyond 16 bits the header saturates; TRIAL and POINT:LONG_FRAMES carry the truth.
    auto field = [](std::int64_t v) {
      return std::vector<double>{static_cast<double>(v % 65536), static_cast<double>(v / 65536)};
    };
    parameters.push_back(
        number_parameter("TRIAL", "ACTUAL_START_FIELD", Type::integer, field(first), {2}));
    parameters.push_back(
        number_parameter("TRIAL", "ACTUAL_END_FIELD", Type::integer, field(last), {2}));
    parameters.push_back(scalar("POINT", "LONG_FRAMES", Type::real, static_cast<double>(frames)));
  }
  parameters.push_back(scalar("ANALOG", "USED", Type::integer, static_cast<double>(channels)));
  parameters.push_back(scalar("ANALOG", "RATE", Type::real, file.analog_rate));
  parameters.push_back(scalar("ANALOG", "GEN_SCALE", Type::real, file.analog_general_scale));
  parameters.push_back(text("ANALOG", "FORMAT", file.analog_unsigned ? "UNSIGNED" : "SIGNED"));
  std::vector<double> offsets = file.analog_offsets, scales = file.analog_scales;
  offsets.resize(channels, 0.0);
  scales.resize(channels, 1.0);
  add_numbers(parameters, "ANALOG", "SCALE", Type::real, scales);
  // An unsigned offset above 32767 is written as its int16 bit pattern.
  add_numbers(parameters, "ANALOG", "OFFSET", Type::integer, offsets);
  add_strings(parameters, "ANALOG", "LABELS", file.analog_labels);
  add_strings(parameters, "ANALOG", "UNITS", file.analog_units);
  add_strings(parameters, "ANALOG", "DESCRIPTIONS", file.analog_descriptions);
  if (!file.events.empty()) {
    std::vector<double> times;
    std::vector<std::string> labels, contexts, descriptions;
    for (const C3dEvent& e : file.events) {
      double minutes = std::floor(e.time_s / 60.0);
      times.push_back(minutes);
      times.push_back(e.time_s - 60.0 * minutes);
      labels.push_back(e.label);
      contexts.push_back(e.context);
      descriptions.push_back(e.description);
    }
    parameters.push_back(
        scalar("EVENT", "USED", Type::integer, static_cast<double>(file.events.size())));
    parameters.push_back(number_parameter("EVENT", "TIMES", Type::real, times,
                                          {2, static_cast<int>(file.events.size())}));
    add_strings(parameters, "EVENT", "LABELS", labels);
    add_strings(parameters, "EVENT", "CONTEXTS", contexts);
    add_strings(parameters, "EVENT", "DESCRIPTIONS", descriptions);
  }

  // Groups: the file's, plus any a computed parameter needs.
  std::vector<C3dGroup> groups = file.groups;
  auto group_id = [&](const std::string& name) {
    for (const C3dGroup& g : groups) {
      if (g.name == name) return g.id;
    }
    int id = 1;
    for (const C3dGroup& g : groups) id = std::max(id, g.id + 1);
    if (id > 127) throw Error(Errc::invalid_argument, "more than 127 parameter groups");
    groups.push_back({id, name, "", false});
    return id;
  };
  std::vector<int> parameter_groups;
  for (const C3dParameter& p : parameters) parameter_groups.push_back(group_id(p.group));

  // Serialise twice: the first pass finds where the data starts.
  Bytes section(options.processor);
  std::size_t data_block = 0;
  for (int pass = 0; pass < 2; ++pass) {
    section.data.clear();
    section.u8(1);
    section.u8(kMagic);
    section.u8(0);  // block count, set below
    section.u8(static_cast<std::uint8_t>(options.processor));
    for (const C3dGroup& g : groups) serialise_group(section, g, false);
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      if (parameters[i].group == "POINT" && parameters[i].name == "DATA_START")
        parameters[i].numbers = {static_cast<double>(data_block)};
      serialise_parameter(section, parameters[i], parameter_groups[i], i + 1 == parameters.size());
    }
    std::size_t blocks = (section.data.size() + kBlock - 1) / kBlock;
    if (blocks > 255)
      throw Error(Errc::invalid_argument, "the parameters need " + std::to_string(blocks) +
                                              " blocks; C3D counts at most 255");
    section.data[2] = static_cast<std::uint8_t>(blocks);
    section.data.resize(blocks * kBlock, 0);
    data_block = 2 + blocks;
    if (data_block > 65535)
      throw Error(Errc::invalid_argument, "the data would start past block 65535");
  }

  Bytes out(options.processor);
  out.data.reserve(kBlock + section.data.size() +
                   frames * ((points * 4 + channels * samples) * (real ? 4 : 2)));
  // Header (block 1); words as the C3D guide numbers them.
  out.u8(2);
  out.u8(kMagic);
  out.u16(static_cast<std::uint16_t>(points));
  out.u16(static_cast<std::uint16_t>(channels * samples));
  out.u16(static_cast<std::uint16_t>(std::clamp<std::int64_t>(first, 1, 65535)));
  out.u16(static_cast<std::uint16_t>(std::clamp<std::int64_t>(last, 0, 65535)));
  out.u16(static_cast<std::uint16_t>(std::clamp(file.max_interpolation_gap, 0, 65535)));
  out.f32(static_cast<float>(scale));
  out.u16(static_cast<std::uint16_t>(data_block));
  out.u16(static_cast<std::uint16_t>(samples));
  out.f32(static_cast<float>(file.point_rate));
  out.data.resize(kBlock, 0);
  bool header_events = !file.events.empty() && file.events.size() <= 18;
  if (header_events) {
    out.patch_u16(2 * 149, static_cast<std::uint16_t>(kEventKey));
    out.patch_u16(2 * 150, static_cast<std::uint16_t>(file.events.size()));
    for (std::size_t i = 0; i < file.events.size(); ++i) {
      store_float(static_cast<float>(file.events[i].time_s), out.data.data() + 304 + 4 * i,
                  options.processor);
      out.data[376 + i] = file.events[i].displayed ? 1 : 0;
      for (std::size_t c = 0; c < 4; ++c) {
        out.data[396 + 4 * i + c] = static_cast<std::uint8_t>(
            c < file.events[i].label.size() ? file.events[i].label[c] : ' ');
      }
    }
  }
  out.data.insert(out.data.end(), section.data.begin(), section.data.end());

  const double unit = std::fabs(scale);
  // Residuals are bytes in units of the file's scale; a new scale rescales them.
  const double residual_factor =
      std::fabs(file.point_scale) > 0 ? std::fabs(file.point_scale) / unit : 1.0;
  std::vector<double> gains(channels);
  for (std::size_t c = 0; c < channels; ++c) gains[c] = scales[c] * file.analog_general_scale;
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t m = 0; m < points; ++m) {
      std::size_t i = f * points + m;
      bool invalid = file.residuals[i] < 0;
      int residual = invalid
                         ? 0
                         : static_cast<int>(std::clamp(
                               std::nearbyint(file.residuals[i] * residual_factor), 0.0, 255.0));
      int word =
          invalid ? -1
                  : (file.camera_masks.empty() ? 0 : file.camera_masks[i] & 0x7f) << 8 | residual;
      for (int axis = 0; axis < 3; ++axis) {
        float v = invalid ? 0.0f : file.positions[3 * i + static_cast<std::size_t>(axis)];
        if (real) {
          out.f32(v);
        } else {
          out.u16(static_cast<std::uint16_t>(
              static_cast<std::int16_t>(std::clamp(std::nearbyint(v / unit), -32768.0, 32767.0))));
        }
      }
      if (real) {
        out.f32(static_cast<float>(word));
      } else {
        out.u16(static_cast<std::uint16_t>(static_cast<std::int16_t>(word)));
      }
    }
    for (std::size_t s = 0; s < samples * channels; ++s) {
      std::size_t c = s % channels;
      double value = file.analog[f * samples * channels + s];
      double raw = gains[c] != 0 ? value / gains[c] + offsets[c] : offsets[c];
      if (real) {
        out.f32(static_cast<float>(raw));
      } else {
        double lowest = file.analog_unsigned ? 0 : -32768,
               highest = file.analog_unsigned ? 65535 : 32767;
        out.u16(static_cast<std::uint16_t>(
            static_cast<std::int32_t>(std::clamp(std::nearbyint(raw), lowest, highest)) & 0xffff));
      }
    }
  }
  out.data.resize((out.data.size() + kBlock - 1) / kBlock * kBlock, 0);
  return std::move(out.data);
}

void write_c3d_file(const C3dFile& file, const std::string& path, const C3dWriteOptions& options) {
  std::vector<std::uint8_t> bytes = write_c3d(file, options);
  write_file(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace swh::formats
