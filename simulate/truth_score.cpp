// Proposals against the simulator's truth.
#include "simulate/truth_score.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "simulate/truth.hpp"
#include "swh/error.hpp"

namespace swh::simulate {
namespace {

constexpr double kPointTolerance_s = 0.05;
constexpr double kPhaseTolerance_s = 0.1;

std::string seconds(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f s", t);
  return text;
}

// The stroke proposal of `arm` nearest `t`.
const store::ProposalRecord* nearest_stroke(const std::vector<store::ProposalRecord>& all,
                                            const std::string& arm, double t) {
  const store::ProposalRecord* best = nullptr;
  for (const store::ProposalRecord& p : all) {
    if (p.kind != store::AnnotationKind::stroke || p.side != arm) continue;
    if (!best || std::abs(p.time_s - t) < std::abs(best->time_s - t)) best = &p;
  }
  return best;
}

}  // namespace

std::string truth_file_for(const std::string& simulated_folder, const std::string& take) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(simulated_folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && name.size() > take.size() &&
        name.compare(name.size() - take.size(), take.size(), take) == 0 &&
        name[name.size() - take.size() - 1] == '_' &&
        std::filesystem::exists(entry.path() / "truth.json"))
      return (entry.path() / "truth.json").string();
  }
  throw Error(Errc::not_found, "no truth.json for take " + take + " in the simulated session",
              ErrorPosition::of(simulated_folder),
              "give the folder `swh simulate` wrote for this session");
}

std::map<int, GestureClass> truth_gesture_classes(const std::string& truth_file) {
  std::map<int, GestureClass> classes;
  for (const GestureTruth& g : read_truth(truth_file).gestures) classes[g.phrase] = g.gesture_class;
  return classes;
}

ProposalScore& ProposalScore::operator+=(const ProposalScore& o) {
  phrases += o.phrases;
  accents_met += o.accents_met;
  gestures += o.gestures;
  strokes_met += o.strokes_met;
  phase_boundaries += o.phase_boundaries;
  phase_boundaries_met += o.phase_boundaries_met;
  accent_errors_s.insert(accent_errors_s.end(), o.accent_errors_s.begin(), o.accent_errors_s.end());
  stroke_errors_s.insert(stroke_errors_s.end(), o.stroke_errors_s.begin(), o.stroke_errors_s.end());
  misses.insert(misses.end(), o.misses.begin(), o.misses.end());
  return *this;
}

ProposalScore score_against_truth(const std::vector<store::ProposalRecord>& proposals,
                                  const std::string& truth_file, const std::string& take) {
  const TakeTruth truth = read_truth(truth_file);
  ProposalScore score;
  for (std::size_t p = 0; p < truth.phrases.size(); ++p) {
    const double accent = truth.phrases[p].accent_time_s;
    ++score.phrases;
    const store::ProposalRecord* best = nullptr;
    for (const store::ProposalRecord& r : proposals) {
      if (r.kind == store::AnnotationKind::pitch_accent && r.phrase == static_cast<int>(p) &&
          r.rank == 1)
        best = &r;
    }
    const std::string where =
        take + " phrase " + std::to_string(p) + ": accent at " + seconds(accent);
    if (!best) {
      score.misses.push_back(where + ", none proposed");
      continue;
    }
    const double error = std::abs(best->time_s - accent);
    score.accent_errors_s.push_back(error);
    if (error <= kPointTolerance_s) {
      ++score.accents_met;
    } else {
      score.misses.push_back(where + ", proposed " + seconds(best->time_s) + " (" + best->label +
                             ")");
    }
  }
  for (const GestureTruth& g : truth.gestures) {
    ++score.gestures;
    const double peak = g.stroke_peak_s;
    const store::ProposalRecord* stroke = nearest_stroke(proposals, g.arm, peak);
    const std::string where =
        take + " gesture of phrase " + std::to_string(g.phrase) + ": stroke at " + seconds(peak);
    if (!stroke) {
      score.misses.push_back(where + ", none proposed");
      continue;
    }
    const double error = std::abs(stroke->time_s - peak);
    score.stroke_errors_s.push_back(error);
    if (error <= kPointTolerance_s) {
      ++score.strokes_met;
    } else {
      score.misses.push_back(where + ", proposed " + seconds(stroke->time_s));
    }
    for (const auto& [phase, start, end] : g.phases()) {
      if (end <= start) continue;  // the gesture has no such phase
      score.phase_boundaries += 2;
      for (const store::ProposalRecord& r : proposals) {
        if (r.kind != store::AnnotationKind::phase || r.gesture != stroke->gesture ||
            r.label != phase)
          continue;
        score.phase_boundaries_met += (std::abs(r.time_s - start) <= kPhaseTolerance_s) +
                                      (std::abs(r.end_s - end) <= kPhaseTolerance_s);
      }
    }
  }
  return score;
}

}  // namespace swh::simulate
