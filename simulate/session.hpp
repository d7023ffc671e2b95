// A simulated capture session: the grammar's performer's script performed take by take, as a
// capture day leaves it — one folder per take named by scene, line and take, a session
// manifest, and the ground truth of every take for later stages to be scored against.
//
// Built so far: the audio recorder's Broadcast WAV of each take (speech on channel 1, SMPTE
// LTC on channel 2, bext TimeReference and iXML), placed on one session timecode clock, and the
// performer's skeleton motion (BVH, 120 fps) with a gesture per phrase, and the optical
// markers (C3D, 120 Hz) on that skeleton, and the camcorder's MOV (stick figure, burned-in
// timecode, scratch audio, tmcd) with its own offset and drift.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/frame_rate.hpp"
#include "core/timecode.hpp"

namespace swh::simulate {

struct SimulateOptions {
  std::string grammar;  // .grammar file
  std::string out;      // session folder (created)
  int renditions = 1;   // takes of each script line
  std::uint64_t seed = 1;
  FrameRate rate = rates::fps25;      // the session's timecode rate
  std::string start = "10:00:00:00";  // timecode of the first take
  std::string performer = "simulated performer";
  // The body and standing pose of the performer: a CMU capture from Debian's assimp-testmodels.
  std::string skeleton = "/usr/share/assimp/models/BVH/01_01.bvh";
  std::string date = "2026-12-14";
  // Repeat the script until the session holds this many hours of takes (0: the script once).
  double hours = 0;
  // Deliver each take into its folder at capture pace, its files growing while they are
  // written, as a recorder's drop folder fills; `speed` 10 delivers ten times faster.
  bool realtime = false;
  double speed = 1;
};

struct SimulatedTake {
  int line = 0, take = 0;
  std::string folder;   // relative to the session folder
  std::string audio;    // relative to the session folder
  std::string motion;   // relative to the session folder
  std::string markers;  // relative to the session folder
  std::string video;    // relative to the session folder
  Timecode start;
  double duration_s = 0;
};

struct SimulatedSession {
  std::string manifest;  // path of session.json
  std::vector<SimulatedTake> takes;
};

// Throws swh::Error for a bad grammar, an unwritable folder or missing speech synthesis.
// `progress` is told after each take (done, total; total is 0 when `hours` decides).
SimulatedSession simulate_session(const SimulateOptions& options,
                                  const std::function<void(int, int)>& progress = {});

}  // namespace swh::simulate
