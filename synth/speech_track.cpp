// Splicing the chosen sound units into the utterance's speech.
#include "synth/speech_track.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "swh/error.hpp"
#include "synth/costs.hpp"
#include "synth/psola.hpp"

namespace swh::synth {
namespace {

// The sample at the middle of the quietest `window` within [from, to) of `x`.
std::size_t quietest(const std::vector<float>& x, std::size_t from, std::size_t to,
                     std::size_t window) {
  to = std::min(to, x.size());
  if (to <= from + window) return std::min((from + to) / 2, x.size());
  double energy = 0;
  for (std::size_t i = from; i < from + window; ++i) energy += double(x[i]) * x[i];
  double least = energy;
  std::size_t at = from;
  for (std::size_t i = from + 1; i + window <= to; ++i) {
    energy += double(x[i + window - 1]) * x[i + window - 1] - double(x[i - 1]) * x[i - 1];
    if (energy < least) {
      least = energy;
      at = i;
    }
  }
  return at + window / 2;
}

}  // namespace

std::vector<double> pitch_factors(const UnitLibrary& library, const UtterancePlan& plan,
                                  double max_shift_semitones) {
  std::vector<double> log_factor(plan.phrases.size(), 0.0);
  for (std::size_t p = 1; p < plan.phrases.size(); ++p) {
    log_factor[p] =
        log_factor[p - 1] -
        std::log(join_pitch_ratio(library, plan.phrases[p - 1].sound, plan.phrases[p].sound));
  }
  double mean = 0, largest = 0;
  for (const double a : log_factor) mean += a / static_cast<double>(log_factor.size());
  for (double& a : log_factor) {
    a -= mean;
    largest = std::max(largest, std::abs(a));
  }
  const double limit = std::max(0.0, max_shift_semitones) * std::log(2.0) / 12;
  const double scale = largest > limit ? limit / largest : 1.0;
  std::vector<double> factors;
  for (const double a : log_factor) factors.push_back(std::exp(a * scale));
  return factors;
}

void add_silence(SpeechTrack& speech, double before_s, double after_s) {
  const auto before =
      static_cast<std::size_t>(std::ceil(std::max(0.0, before_s) * speech.sample_rate));
  const auto after =
      static_cast<std::size_t>(std::ceil(std::max(0.0, after_s) * speech.sample_rate));
  speech.samples.insert(speech.samples.begin(), before, 0.0f);
  speech.samples.insert(speech.samples.end(), after, 0.0f);
  const double shift = static_cast<double>(before) / speech.sample_rate;
  for (SpokenPhrase& p : speech.phrases) {
    for (double* t :
         {&p.start_s, &p.end_s, &p.first_peak_s, &p.last_peak_s, &p.join_before_s, &p.join_after_s})
      *t += shift;
    for (double& t : p.peaks_s) t += shift;
    for (unitdb::UnitWord& w : p.words) {
      w.start_s += shift;
      w.end_s += shift;
    }
  }
}

SpeechTrack splice_speech(unitdb::UnitDatabase& file, const UnitLibrary& library,
                          const UtterancePlan& plan, const SpliceOptions& options) {
  std::vector<unitdb::SoundUnit> units;
  double mean_loudness = 0;
  for (const PlannedPhrase& p : plan.phrases) {
    units.push_back(file.sound_unit(library.sounds()[p.sound].id));
    mean_loudness += units.back().loudness_db / static_cast<double>(plan.phrases.size());
  }
  SpeechTrack out;
  for (const unitdb::SoundUnit& u : units) {
    if (out.sample_rate == 0) out.sample_rate = u.sample_rate;
    if (u.sample_rate != out.sample_rate) {
      throw Error(Errc::unsupported,
                  "the chosen sounds were recorded at " + std::to_string(out.sample_rate) +
                      " and " + std::to_string(u.sample_rate) + " Hz",
                  ErrorPosition::of(file.path()), "record a character's sessions at one rate");
    }
  }
  const double rate = out.sample_rate;
  const auto samples_of = [&](double s) {
    return static_cast<std::size_t>(std::max(0.0, s * rate));
  };
  const std::size_t fade = samples_of(options.crossfade_s);
  const std::size_t window = std::max<std::size_t>(1, samples_of(options.quiet_window_s));
  const std::vector<double> factors =
      options.adjust_pitch ? pitch_factors(library, plan, options.max_pitch_shift_semitones)
                           : std::vector<double>(units.size(), 1.0);
  for (std::size_t p = 0; p < units.size(); ++p) {
    const unitdb::SoundUnit& u = units[p];
    SpokenPhrase& spoken = out.phrases.emplace_back();
    spoken.gain_db =
        std::clamp(mean_loudness - u.loudness_db, -options.max_gain_db, options.max_gain_db);
    std::vector<float> x = file.sound_samples(u.id);
    // A shift the ear cannot hear (under a cent) is not worth PSOLA's grain.
    if (std::abs(std::log(factors[p])) > std::log(2.0) / 1200) {
      x = shift_pitch(x, file.sound_epochs(u.id), u.max_period_s * rate, factors[p]);
      spoken.pitch_factor = factors[p];
    }
    const float gain = static_cast<float>(std::pow(10.0, spoken.gain_db / 20));
    for (float& v : x) v *= gain;
    const std::size_t begin = p == 0 ? 0 : quietest(x, 0, samples_of(u.phrase_start_s), window);
    const std::size_t end = p + 1 == units.size()
                                ? x.size()
                                : quietest(x, samples_of(u.phrase_end_s), x.size(), window);
    // Overlap the new phrase's first samples with the end of what is there.
    const std::size_t overlap = std::min({fade, out.samples.size(), end - begin});
    const std::size_t at = out.samples.size() - overlap;
    for (std::size_t i = 0; i < overlap; ++i) {
      const float w = static_cast<float>(i + 1) / static_cast<float>(overlap + 1);
      out.samples[at + i] = out.samples[at + i] * (1 - w) + x[begin + i] * w;
    }
    out.samples.insert(out.samples.end(), x.begin() + static_cast<std::ptrdiff_t>(begin + overlap),
                       x.begin() + static_cast<std::ptrdiff_t>(end));
    // Clip time t lands at offset + t on the utterance's clock.
    const double offset = static_cast<double>(at) / rate - static_cast<double>(begin) / rate;
    spoken.join_before_s = static_cast<double>(at) / rate;
    spoken.join_after_s = static_cast<double>(out.samples.size()) / rate;
    spoken.start_s = offset + u.phrase_start_s;
    spoken.end_s = offset + u.phrase_end_s;
    for (const unitdb::UnitMark& m : u.peaks) spoken.peaks_s.push_back(offset + m.time_s);
    // The playback window as unit selection costed it.
    const SoundFeatures& features = library.sounds()[plan.phrases[p].sound];
    spoken.first_peak_s = offset + features.first_peak_s;
    spoken.last_peak_s = offset + features.last_peak_s;
    for (const unitdb::UnitWord& w : u.words)
      spoken.words.push_back({w.text, offset + w.start_s, offset + w.end_s});
  }
  return out;
}

}  // namespace swh::synth
