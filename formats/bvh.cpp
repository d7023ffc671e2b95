// BVH tokenising parser and writer.
#include "formats/bvh.hpp"

#include <charconv>
#include <numbers>
#include <optional>

#include "core/file.hpp"
#include "core/text_encoding.hpp"
#include "swh/error.hpp"

namespace swh::formats {
namespace {

constexpr const char* kChannelNames[] = {"Xposition", "Yposition", "Zposition",
                                         "Xrotation", "Yrotation", "Zrotation"};

class BvhParser {
 public:
  BvhParser(std::string_view text, std::string source) : text_(text) {
    motion_.source = std::move(source);
  }

  BvhMotion run() {
    expect("HIERARCHY");
    while (peek() == "ROOT") {
      next();
      read_joint(-1, false);
    }
    if (motion_.joints.empty()) {
      peek();
      fail(pos_, "expected ROOT after HIERARCHY", "a BVH hierarchy starts 'ROOT Hips {'");
    }
    expect("MOTION");
    expect("Frames:");
    std::size_t frames = read_count("the frame count");
    expect_pair("Frame", "Time:");
    motion_.frame_time_s = read_number("the frame time");
    if (!(motion_.frame_time_s > 0))
      fail(token_start_,
           "the frame time " + std::to_string(motion_.frame_time_s) + " s is not positive",
           "write e.g. 'Frame Time: 0.008333' for 120 fps");
    read_values(frames);
    if (std::optional<std::string> w = names_.warning()) motion_.warnings.push_back(*w);
    return std::move(motion_);
  }

 private:
  [[noreturn]] void fail(std::size_t at, const std::string& message,
                         const std::string& hint = {}) const {
    ErrorPosition where;
    where.source = motion_.source;
    std::size_t line_start = text_.rfind('\n', at == 0 ? 0 : at - 1);
    line_start = line_start == std::string_view::npos ? 0 : line_start + 1;
    if (at == 0) line_start = 0;
    where.line = 1 + static_cast<int>(std::count(
                         text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    where.column = static_cast<int>(at - line_start) + 1;
    throw Error(Errc::parse_error, message, where, hint);
  }

  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' ||
                                   text_[pos_] == '\n' || text_[pos_] == '\r'))
      ++pos_;
  }

  std::string_view peek() {
    skip_space();
    std::size_t end = pos_;
    while (end < text_.size() && text_[end] != ' ' && text_[end] != '\t' && text_[end] != '\n' &&
           text_[end] != '\r')
      ++end;
    return text_.substr(pos_, end - pos_);
  }

  std::string_view next() {
    std::string_view token = peek();
    token_start_ = pos_;
    pos_ += token.size();
    return token;
  }

  void expect(std::string_view keyword) {
    std::string_view token = next();
    if (token != keyword) {
      fail(token_start_, "expected '" + std::string(keyword) + "' but found '" +
                             std::string(token.empty() ? "the end of the file" : token) + "'");
    }
  }

  // "Frame Time:" may be written with any spacing.
  void expect_pair(std::string_view first, std::string_view second) {
    expect(first);
    expect(second);
  }

  double read_number(const char* what) {
    std::string_view token = next();
    double value = 0;
    auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size() || token.empty()) {
      fail(token_start_, std::string("expected a number for ") + what + ", found '" +
                             std::string(token.empty() ? "the end of the file" : token) + "'");
    }
    return value;
  }

  std::size_t read_count(const char* what) {
    std::string_view token = next();
    std::size_t value = 0;
    auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size() || token.empty()) {
      fail(token_start_, std::string("expected a whole number for ") + what + ", found '" +
                             std::string(token) + "'");
    }
    return value;
  }

  void read_offset(BvhJoint& joint) {
    expect("OFFSET");
    for (int axis = 0; axis < 3; ++axis) joint.offset[axis] = read_number("an OFFSET");
  }

  void read_joint(int parent, bool end_site) {
    BvhJoint joint;
    joint.parent = parent;
    joint.end_site = end_site;
    if (end_site) {
      expect("Site");
      joint.name = "Site";
    } else {
      std::string_view name = next();
      if (name.empty() || name == "{")
        fail(token_start_, "the joint has no name", "write e.g. 'JOINT LeftArm'");
      joint.name = names_.decode(
          name, "the name of joint " + std::to_string(motion_.joints.size() + 1), token_start_);
    }
    expect("{");
    read_offset(joint);
    if (!end_site && peek() == "CHANNELS") {
      next();
      std::size_t count = read_count("the channel count");
      if (count > 6)
        fail(token_start_,
             std::to_string(count) + " channels; a joint has at most 6 (3 positions, 3 rotations)");
      for (std::size_t i = 0; i < count; ++i) {
        std::string_view name = next();
        const std::optional<BvhChannel> channel = bvh_channel_of(name);
        if (!channel)
          fail(token_start_, "'" + std::string(name) + "' is not a channel",
               "channels are Xposition Yposition Zposition Xrotation Yrotation Zrotation");
        joint.channels.push_back(*channel);
      }
    }
    joint.first_channel = motion_.channel_count;
    motion_.channel_count += joint.channels.size();
    int index = static_cast<int>(motion_.joints.size());
    motion_.joints.push_back(std::move(joint));
    while (true) {
      std::string_view token = peek();
      if (token == "}") {
        next();
        return;
      }
      if (token == "JOINT" && !end_site) {
        next();
        read_joint(index, false);
      } else if (token == "End" && !end_site) {
        next();
        read_joint(index, true);
      } else {
        next();
        fail(token_start_,
             "expected JOINT, End Site or '}' in joint '" +
                 motion_.joints[static_cast<std::size_t>(index)].name + "', found '" +
                 std::string(token.empty() ? "the end of the file" : token) + "'",
             "check that every '{' has its '}'");
      }
    }
  }

  void read_values(std::size_t declared) {
    std::size_t channels = motion_.channel_count;
    // Reserved from what the text can hold, never from the declared count alone.
    motion_.values.reserve(
        std::min(declared * std::max<std::size_t>(channels, 1), (text_.size() - pos_) / 2 + 1));
    std::size_t frame_start_at = pos_;  // where the frame being read began
    while (true) {
      skip_space();
      if (pos_ >= text_.size()) break;
      std::size_t at = pos_;
      if (channels > 0 && motion_.values.size() % channels == 0) frame_start_at = at;
      double value = 0;
      auto [end, ec] = std::from_chars(text_.data() + pos_, text_.data() + text_.size(), value);
      if (ec != std::errc()) {
        fail(at,
             "expected a number in frame " +
                 std::to_string(motion_.values.size() / std::max<std::size_t>(channels, 1) + 1) +
                 ", found '" + std::string(peek()) + "'");
      }
      if (channels == 0) fail(at, "values after MOTION, but no joint has channels");
      pos_ = static_cast<std::size_t>(end - text_.data());
      motion_.values.push_back(value);
    }
    std::size_t frames = channels == 0 ? declared : motion_.values.size() / channels;
    const std::size_t partial = channels == 0 ? 0 : motion_.values.size() % channels;
    if (partial != 0 && frames >= declared) {
      fail(frame_start_at,
           "frame " + std::to_string(frames + 1) + " has " + std::to_string(partial) + " of its " +
               std::to_string(channels) + " values",
           "a line of the motion lost values");
    }
    if (frames < declared) {
      // A short file, cut in a frame or between frames: its whole frames are read.
      if (frames == 0)
        fail(pos_, "'Frames: " + std::to_string(declared) + "' but the file holds none",
             "the file is truncated: copy it again");
      motion_.values.resize(frames * channels);
      motion_.missing_frames = declared - frames;
      motion_.warnings.push_back("'Frames: " + std::to_string(declared) + "' but the file holds " +
                                 std::to_string(frames) + " whole frame(s): it is short by " +
                                 std::to_string(motion_.missing_frames) + "; the " +
                                 std::to_string(frames) + " are read");
    }
    if (frames > declared) {
      // Some exporters count one frame short; the frames are there, so they are kept.
      motion_.warnings.push_back("'Frames: " + std::to_string(declared) + "' but the file holds " +
                                 std::to_string(frames) + " whole frames; all are read");
    }
    motion_.frame_count = frames;
  }

  std::string_view text_;
  FileTextDecoder names_;
  std::size_t pos_ = 0;
  std::size_t token_start_ = 0;
  BvhMotion motion_;
};

void append_number(std::string& out, double value) {
  char buffer[32];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, end);
}

void write_joint(const BvhMotion& m, std::size_t index, int depth, std::string& out) {
  const BvhJoint& j = m.joints[index];
  std::string indent(static_cast<std::size_t>(depth), '\t');
  out += indent + (j.end_site ? "End Site" : (j.parent < 0 ? "ROOT " : "JOINT ") + j.name) + "\n" +
         indent + "{\n";
  out += indent + "\tOFFSET";
  for (int axis = 0; axis < 3; ++axis) {
    out += ' ';
    append_number(out, j.offset[axis]);
  }
  out += "\n";
  if (!j.end_site) {
    out += indent + "\tCHANNELS " + std::to_string(j.channels.size());
    for (BvhChannel c : j.channels) out += std::string(" ") + bvh_channel_name(c);
    out += "\n";
  }
  for (std::size_t child = index + 1; child < m.joints.size(); ++child) {
    if (m.joints[child].parent == static_cast<int>(index)) write_joint(m, child, depth + 1, out);
  }
  out += indent + "}\n";
}

}  // namespace

const char* bvh_channel_name(BvhChannel channel) {
  return kChannelNames[static_cast<int>(channel)];
}

std::optional<BvhChannel> bvh_channel_of(std::string_view name) {
  for (int c = 0; c < 6; ++c)
    if (name == kChannelNames[c]) return static_cast<BvhChannel>(c);
  return std::nullopt;
}

int BvhMotion::joint_index(std::string_view name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

BvhMotion parse_bvh(std::string_view text, std::string source) {
  return BvhParser(text, std::move(source)).run();
}

BvhMotion read_bvh(const std::string& path) {
  return parse_bvh(read_file(path), path);
}

std::string write_bvh(const BvhMotion& motion) {
  std::string out = "HIERARCHY\n";
  for (std::size_t i = 0; i < motion.joints.size(); ++i) {
    if (motion.joints[i].parent < 0) write_joint(motion, i, 0, out);
  }
  out += "MOTION\nFrames: " + std::to_string(motion.frame_count) + "\nFrame Time: ";
  append_number(out, motion.frame_time_s);
  out += "\n";
  for (std::size_t f = 0; f < motion.frame_count; ++f) {
    std::span<const double> values = motion.frame(f);
    for (std::size_t c = 0; c < values.size(); ++c) {
      if (c > 0) out += ' ';
      append_number(out, values[c]);
    }
    out += "\n";
  }
  return out;
}

void write_bvh_file(const BvhMotion& motion, const std::string& path) {
  write_file(path, write_bvh(motion));
}

}  // namespace swh::formats
