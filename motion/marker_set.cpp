#include "motion/marker_set.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>

#include "core/file.hpp"
#include "swh/error.hpp"

namespace swh::motion {
namespace {

// In the CMU skeleton's units (01_01's), scaled to millimetres by kCmuMillimetresPerUnit.

struct BuiltIn {
  const char* label;
  const char* segment;
  double x, y, z;  // CMU units
};

constexpr BuiltIn kPlugInGait[] = {
    {"LFHD", "Head", 1.5, 2.5, 2.5},
    {"RFHD", "Head", -1.5, 2.5, 2.5},
    {"LBHD", "Head", 1.5, 2.0, -2.5},
    {"RBHD", "Head", -1.5, 2.0, -2.5},
    {"C7", "Neck", 0.0, 0.0, -1.5},
    {"T10", "Spine", 0.0, 0.0, -2.0},
    {"CLAV", "Neck", 0.0, -0.5, 1.5},
    {"STRN", "Spine1", 0.0, 0.0, 2.5},
    {"RBAK", "Spine1", -2.0, 1.0, -2.0},
    {"LSHO", "LeftArm", 0.0, 0.8, 0.0},
    {"LELB", "LeftForeArm", 0.0, 0.0, -0.8},
    {"LWRA", "LeftHand", 0.0, 0.0, 0.6},
    {"LWRB", "LeftHand", 0.0, 0.0, -0.6},
    {"LFIN", "LeftFingerBase", 0.0, 0.5, 0.0},
    {"RSHO", "RightArm", 0.0, 0.8, 0.0},
    {"RELB", "RightForeArm", 0.0, 0.0, -0.8},
    {"RWRA", "RightHand", 0.0, 0.0, 0.6},
    {"RWRB", "RightHand", 0.0, 0.0, -0.6},
    {"RFIN", "RightFingerBase", 0.0, 0.5, 0.0},
    {"LASI", "LHipJoint", 0.5, 0.5, 1.5},
    {"RASI", "RHipJoint", -0.5, 0.5, 1.5},
    {"LPSI", "LHipJoint", 0.3, 0.5, -1.5},
    {"RPSI", "RHipJoint", -0.3, 0.5, -1.5},
    {"LTHI", "LeftUpLeg", 1.0, -3.0, 0.0},
    {"LKNE", "LeftLeg", 1.0, 0.0, 0.0},
    {"LTIB", "LeftLeg", 1.0, -3.0, 0.0},
    {"LANK", "LeftFoot", 1.0, 0.0, 0.0},
    {"LHEE", "LeftFoot", 0.0, -0.5, -1.5},
    {"LTOE", "LeftToeBase", 0.0, 0.0, 0.5},
    {"RTHI", "RightUpLeg", -1.0, -3.0, 0.0},
    {"RKNE", "RightLeg", -1.0, 0.0, 0.0},
    {"RTIB", "RightLeg", -1.0, -3.0, 0.0},
    {"RANK", "RightFoot", -1.0, 0.0, 0.0},
    {"RHEE", "RightFoot", 0.0, -0.5, -1.5},
    {"RTOE", "RightToeBase", 0.0, 0.0, 0.5},
};

// Joints of the CMU skeleton that Plug-in Gait's markers do not turn on their own: the
// pelvis's halves (zero-length bones), the spine between its few markers, the clavicles (the
// set has no marker on them; Plug-in Gait's own model has no clavicle).
constexpr const char* kPlugInGaitStiff[] = {"LHipJoint", "RHipJoint",    "LowerBack",
                                            "Spine",     "Spine1",       "Neck",
                                            "Neck1",     "LeftShoulder", "RightShoulder"};
constexpr double kStiff = 1e4;

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

// "Nick01:LFHD" -> "LFHD".
std::string_view without_subject(std::string_view label) {
  const std::size_t colon = label.rfind(':');
  return colon == std::string_view::npos ? label : label.substr(colon + 1);
}

std::vector<std::string_view> words_of(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

std::optional<double> number_of(std::string_view word) {
  double value = 0;
  auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (ec != std::errc() || end != word.data() + word.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}

}  // namespace

const MarkerPlacement* MarkerSet::find(std::string_view label) const {
  for (const MarkerPlacement& m : markers)
    if (m.label == label) return &m;
  return nullptr;
}

const MarkerSet& plug_in_gait_full_body() {
  static const MarkerSet set = [] {
    MarkerSet s;
    s.name = "Plug-in Gait full body";
    for (const BuiltIn& b : kPlugInGait) {
      s.markers.push_back(
          {b.label, b.segment, 1.0, Eigen::Vector3d(b.x, b.y, b.z) * kCmuMillimetresPerUnit});
    }
    for (const char* joint : kPlugInGaitStiff) s.stiff_joints.push_back({joint, kStiff});
    return s;
  }();
  return set;
}

MarkerSet parse_marker_set(std::string_view text, std::string source) {
  MarkerSet set;
  set.name = source;
  std::set<std::string> labels;
  int line_number = 0;
  for (std::size_t at = 0; at <= text.size();) {
    std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(at, end - at);
    at = end + 1;
    ++line_number;
    if (std::size_t hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    const std::vector<std::string_view> words = words_of(line);
    if (words.empty()) continue;
    ErrorPosition where = ErrorPosition::of(source);
    where.line = line_number;
    if (words[0] == "stiffen") {
      const std::optional<double> stiffness =
          words.size() == 3 ? number_of(words[2]) : std::nullopt;
      if (!stiffness || !(*stiffness > 0))
        throw Error(Errc::parse_error,
                    "a stiffened joint is 'stiffen JOINT WEIGHT', the weight a positive number "
                    "of mm² per rad²",
                    where, "write e.g. 'stiffen LeftShoulder 10000'");
      set.stiff_joints.push_back({std::string(words[1]), *stiffness});
      continue;
    }
    if (words.size() != 2 && words.size() != 3 && words.size() != 6) {
      throw Error(Errc::parse_error,
                  "a placement is a marker, its segment, and optionally a weight and a nominal "
                  "position x y z in mm; this line has " +
                      std::to_string(words.size()) + " words",
                  where, "write e.g. 'LFHD Head 1 15 25 25' or 'C7 Neck'");
    }
    MarkerPlacement m;
    m.label = upper(words[0]);
    m.segment = std::string(words[1]);
    if (words.size() >= 3) {
      const std::optional<double> weight = number_of(words[2]);
      if (!weight || !(*weight > 0))
        throw Error(Errc::parse_error,
                    "the weight of " + m.label + " is '" + std::string(words[2]) +
                        "': it must be a positive number",
                    where);
      m.weight = *weight;
    }
    if (words.size() == 6) {
      Eigen::Vector3d p;
      for (int axis = 0; axis < 3; ++axis) {
        const std::optional<double> v = number_of(words[3 + static_cast<std::size_t>(axis)]);
        if (!v)
          throw Error(Errc::parse_error,
                      "the nominal position of " + m.label + " has '" +
                          std::string(words[3 + static_cast<std::size_t>(axis)]) +
                          "', which is not a number of millimetres",
                      where);
        p[axis] = *v;
      }
      m.nominal_mm = p;
    }
    if (!labels.insert(m.label).second)
      throw Error(Errc::parse_error, "marker " + m.label + " is placed twice", where,
                  "a marker rides on one segment: remove one of its lines");
    set.markers.push_back(std::move(m));
  }
  if (set.markers.empty())
    throw Error(Errc::parse_error, "the marker set places no marker", ErrorPosition::of(source),
                "write one line per marker: 'LABEL SEGMENT [weight] [x y z]'");
  return set;
}

MarkerSet read_marker_set(const std::string& path) {
  return parse_marker_set(read_file(path), path);
}

MarkerBinding bind_markers(const MarkerSet& set, const PointTracks& tracks,
                           const std::string& subject) {
  MarkerBinding b;
  std::vector<bool> used(tracks.labels.size(), false);
  std::set<std::string> subjects;
  for (const MarkerPlacement& m : set.markers) {
    int found = -1;
    std::set<std::string> matched_subjects;
    for (std::size_t p = 0; p < tracks.labels.size(); ++p) {
      const std::string_view label = tracks.labels[p];
      const std::size_t colon = label.rfind(':');
      const std::string_view prefix =
          colon == std::string_view::npos ? std::string_view() : label.substr(0, colon);
      if (!subject.empty() && prefix != subject) continue;
      if (upper(without_subject(label)) != m.label) continue;
      matched_subjects.insert(std::string(prefix));
      if (found < 0) found = static_cast<int>(p);
    }
    if (matched_subjects.size() > 1)
      subjects.insert(matched_subjects.begin(), matched_subjects.end());
    b.point_of_marker.push_back(found);
    if (found < 0)
      b.missing.push_back(m.label);
    else
      used[static_cast<std::size_t>(found)] = true;
  }
  b.subjects.assign(subjects.begin(), subjects.end());
  for (std::size_t p = 0; p < tracks.labels.size(); ++p)
    if (!used[p]) b.unused.push_back(tracks.labels[p]);
  return b;
}

void check_segments(const MarkerSet& set, const formats::BvhMotion& skeleton) {
  const auto check = [&](const std::string& joint, const std::string& what) {
    const int j = skeleton.joint_index(joint);
    if (j >= 0 && !skeleton.joints[static_cast<std::size_t>(j)].end_site) return;
    std::string joints;
    for (const formats::BvhJoint& b : skeleton.joints)
      if (!b.end_site) joints += (joints.empty() ? "" : ", ") + b.name;
    throw Error(Errc::invalid_argument,
                what + " '" + joint + "', which is not a joint of the skeleton " + skeleton.source,
                ErrorPosition::of(set.name), "its joints are: " + joints);
  };
  for (const MarkerPlacement& m : set.markers) check(m.segment, "marker " + m.label + " rides on");
  for (const StiffJoint& s : set.stiff_joints) check(s.joint, "the set stiffens");
}

}  // namespace swh::motion
