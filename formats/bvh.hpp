// Biovision BVH skeleton motion: reader and writer (hierarchy, end sites, any channel order and
// count per joint, frame time). Forward kinematics is in motion/forward_kinematics.hpp.
//
// Conventions: a joint's local transform is its translation, OFFSET plus any position
// channels, then its rotation channels composed in the order listed (for "Zrotation Xrotation
// Yrotation", R = Rz · Rx · Ry acting on column vectors), angles in degrees. A joint's world
// transform is its parent's world transform times its local one.
//
//   BvhMotion motion = read_bvh("01_01.bvh");
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

namespace swh::formats {

enum class BvhChannel { x_position, y_position, z_position, x_rotation, y_rotation, z_rotation };

const char* bvh_channel_name(BvhChannel channel);                 // "Xposition", ...
std::optional<BvhChannel> bvh_channel_of(std::string_view name);  // none for another word

struct BvhJoint {
  std::string name;  // "Site" for end sites
  int parent = -1;   // -1 for a root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<BvhChannel> channels;
  std::size_t first_channel = 0;  // where its values start within a frame
  bool end_site = false;
};

struct BvhMotion {
  std::string source;
  std::vector<BvhJoint> joints;  // parents before children, in file order
  double frame_time_s = 0;
  std::size_t frame_count = 0;        // the whole frames the file holds
  std::size_t missing_frames = 0;     // declared by 'Frames:' past the end of a short file
  std::size_t channel_count = 0;      // values per frame
  std::vector<double> values;         // frame_count × channel_count
  std::vector<std::string> warnings;  // what looked wrong but could be read

  double frame_rate() const { return frame_time_s > 0 ? 1.0 / frame_time_s : 0; }
  std::span<const double> frame(std::size_t f) const {
    return std::span<const double>(values).subspan(f * channel_count, channel_count);
  }
  int joint_index(std::string_view name) const;  // -1 if absent
};

// Throws swh::Error (parse_error with line and column; not_found, io_error for files).
BvhMotion read_bvh(const std::string& path);
BvhMotion parse_bvh(std::string_view text, std::string source);
// Writes every value in its shortest exact decimal form, so that reading gives the same doubles.
std::string write_bvh(const BvhMotion& motion);
void write_bvh_file(const BvhMotion& motion, const std::string& path);

}  // namespace swh::formats
