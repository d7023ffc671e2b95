// Pitch-accent candidates per phrase, scored from f0, intensity and the aligned vowels.
#include "prosody/prominence.hpp"

#include <algorithm>
#include <cmath>

namespace swh::prosody {
namespace {

double semitones(double hz) {
  return 12 * std::log2(hz / 100);
}
double unit(double x) {
  return std::clamp(x, 0.0, 1.0);
}

// The phrase's declination: its voiced f0 in semitones fitted by a line over time, so that a
// late accent is not outdone by an early unaccented syllable that is merely higher.
struct Line {
  double at_zero = 0, slope = 0;
  double operator()(double t) const { return at_zero + slope * t; }
};

Line declination(const std::vector<const PitchFrame*>& voiced) {
  const double n = static_cast<double>(voiced.size());
  double st = 0, tt = 0, ss = 0, ts = 0;
  for (const PitchFrame* f : voiced) {
    const double s = semitones(f->f0_hz);
    st += f->time_s;
    ss += s;
    tt += f->time_s * f->time_s;
    ts += f->time_s * s;
  }
  const double spread = n * tt - st * st;
  if (voiced.size() < 3 || spread <= 1e-9) return {ss / n, 0};
  const double slope = (n * ts - st * ss) / spread;
  return {(ss - slope * st) / n, slope};
}

double loudest_db(const IntensityTrack& intensity, double from_s, double to_s) {
  double loudest = -300;
  for (const IntensityFrame& f : intensity.frames) {
    if (f.time_s >= from_s && f.time_s <= to_s) loudest = std::max(loudest, f.db);
  }
  return loudest;
}

}  // namespace

std::vector<PhraseProminence> propose_prominence(const PitchTrack& pitch,
                                                 const IntensityTrack& intensity,
                                                 const std::vector<PhraseNuclei>& phrases,
                                                 const ProminenceOptions& options) {
  std::vector<PhraseProminence> out;
  for (const PhraseNuclei& phrase : phrases) {
    PhraseProminence& result = out.emplace_back();
    std::vector<const PitchFrame*> voiced;
    for (const PitchFrame& f : pitch.frames) {
      if (f.f0_hz > 0 && f.time_s >= phrase.start_s && f.time_s <= phrase.end_s) {
        voiced.push_back(&f);
      }
    }
    if (voiced.empty() || phrase.nuclei.empty()) continue;
    const Line line = declination(voiced);

    // A vowel's length is its voiced part: a devoiced or creaky vowel carries no accent.
    auto voiced_length = [&](const Nucleus& n) {
      return pitch.time_step_s * static_cast<double>(std::count_if(
                                     voiced.begin(), voiced.end(), [&](const PitchFrame* f) {
                                       return f->time_s >= n.start_s && f->time_s <= n.end_s;
                                     }));
    };
    double mean_length = 0, loudest = -300;
    for (const Nucleus& n : phrase.nuclei) {
      mean_length += voiced_length(n) / static_cast<double>(phrase.nuclei.size());
      loudest = std::max(loudest, loudest_db(intensity, n.start_s, n.end_s));
    }

    for (const Nucleus& n : phrase.nuclei) {
      // The syllable's highest voiced frame; one whose f0 is still climbing at its end is a
      // rise into what follows.
      const double syllable_end = std::max(n.end_s, n.syllable_end_s);
      auto inside = [&](const PitchFrame* f) {
        return f->time_s >= n.start_s && f->time_s <= syllable_end;
      };
      auto first = std::find_if(voiced.begin(), voiced.end(), inside);
      if (first == voiced.end()) continue;
      auto past = std::find_if_not(first, voiced.end(), inside);
      auto top = std::max_element(first, past, [](const PitchFrame* a, const PitchFrame* b) {
        return a->f0_hz < b->f0_hz;
      });
      const bool climbing = top + 1 == past && past != voiced.end() &&
                            (*past)->time_s - (*top)->time_s < 2.5 * pitch.time_step_s &&
                            (*past)->f0_hz > (*top)->f0_hz;
      // A rise runs on to its top while the voice goes on (a continuation rise can outlast
      // the aligned word by tens of milliseconds).
      if (climbing) {
        while (top + 1 != voiced.end() &&
               (*(top + 1))->time_s - (*top)->time_s < 2.5 * pitch.time_step_s &&
               (*(top + 1))->time_s <= syllable_end + options.rise_reach_s &&
               (*(top + 1))->f0_hz >= (*top)->f0_hz) {
          ++top;
        }
      }
      AccentCandidate c;
      c.time_s = (*top)->time_s;
      c.f0_hz = (*top)->f0_hz;
      c.word = n.word;
      c.stressed = n.stressed;
      c.shape = climbing ? AccentCandidate::Shape::rise : AccentCandidate::Shape::peak;

      double lowest = semitones(c.f0_hz);
      for (auto f = voiced.begin(); f != top; ++f) {
        if ((*f)->time_s >= c.time_s - options.search_s) {
          lowest = std::min(lowest, semitones((*f)->f0_hz));
        }
      }
      c.height = unit((semitones(c.f0_hz) - line(c.time_s) + 1) / 4);
      c.rise = unit((semitones(c.f0_hz) - lowest) / 3);
      c.loudness = unit(1 + (loudest_db(intensity, n.start_s, n.end_s) - loudest) / 12);
      const double length = voiced_length(n);
      c.length =
          mean_length > 0 && length > 0 ? unit(0.5 + 0.5 * std::log2(length / mean_length)) : 0;
      const double span = phrase.end_s - phrase.start_s;
      c.position = span > 0 ? unit((c.time_s - phrase.start_s) / span) : 1;
      c.score = (options.weights.height * c.height + options.weights.rise * c.rise +
                 options.weights.loudness * c.loudness + options.weights.length * c.length) *
                (n.stressed ? 1.0 : options.unstressed) *
                (1 - options.nuclear + options.nuclear * c.position);
      result.accents.push_back(c);
    }
    if (result.accents.empty()) continue;
    result.accents.front().first = true;
    result.accents.back().last = true;
    std::erase_if(result.accents, [&](const AccentCandidate& c) {
      return c.score < options.min_score && !c.first && !c.last;
    });
    std::stable_sort(
        result.accents.begin(), result.accents.end(),
        [](const AccentCandidate& a, const AccentCandidate& b) { return a.score > b.score; });
  }
  return out;
}

}  // namespace swh::prosody
