// Pitch (issue 8): speed as multiples of real time on one core (targets ≥ 1000 × at 16 kHz,
// ≥ 500 × at 48 kHz; Praat's To Pitch (ac) on this kind of machine: 326 × and 149 ×), on ten
// minutes of real read speech, repeated: at 16 kHz the pocketsphinx test utterances (or the
// TIMIT sentence of ../shared/fixtures), at 48 kHz the PTDB-TUG sentence of ../shared/fixtures.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "formats/audio.hpp"
#include "prosody/pitch.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<float> ten_minutes_of(std::vector<float> one, int rate) {
  std::vector<float> out;
  const std::size_t want = 600u * static_cast<std::size_t>(rate);
  while (!one.empty() && out.size() < want) out.insert(out.end(), one.begin(), one.end());
  out.resize(std::min(out.size(), want));
  return out;
}

void run(benchmark::State& state, const std::vector<float>& speech, int rate) {
  if (speech.empty()) {
    state.SkipWithError("no recordings (pocketsphinx-testdata, ../shared)");
    return;
  }
  std::size_t voiced = 0;
  for (auto _ : state) {
    swh::prosody::PitchTrack track = swh::prosody::track_pitch(speech, rate);
    voiced = 0;
    for (const swh::prosody::PitchFrame& f : track.frames) voiced += f.f0_hz > 0;
    benchmark::DoNotOptimize(voiced);
  }
  const double audio_s = static_cast<double>(speech.size()) / rate;
  state.counters["audio_s"] = audio_s;
  state.counters["voiced_frames"] = static_cast<double>(voiced);
  // Seconds of audio per second of work.
  state.counters["x_real_time"] =
      benchmark::Counter(audio_s, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Pitch16k(benchmark::State& state) {
  static const std::vector<float> speech = [] {
    std::vector<float> one;
    const std::string librivox = "/usr/share/pocketsphinx/test/data/librivox";
    const std::string timit = SWH_SOURCE_ROOT "/../shared/fixtures/speech/timit-fvmh0/sa1.wav";
    if (fs::exists(librivox)) {
      for (const auto& entry : fs::directory_iterator(librivox)) {
        if (entry.path().extension() != ".wav") continue;
        std::vector<float> s = swh::formats::read_audio_channel(entry.path().string(), 0);
        one.insert(one.end(), s.begin(), s.end());
      }
    } else if (fs::exists(timit)) {
      one = swh::formats::read_audio_channel(timit, 0);
    }
    return ten_minutes_of(one, 16000);
  }();
  run(state, speech, 16000);
}
BENCHMARK(BM_Pitch16k)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Pitch48k(benchmark::State& state) {
  static const std::vector<float> speech = [] {
    const std::string mic = SWH_SOURCE_ROOT "/../shared/fixtures/pitch/mic_F01_sa1.wav";
    return ten_minutes_of(
        fs::exists(mic) ? swh::formats::read_audio_channel(mic, 0) : std::vector<float>{}, 48000);
  }();
  run(state, speech, 48000);
}
BENCHMARK(BM_Pitch48k)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
