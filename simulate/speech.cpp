// espeak-ng synthesis with word and phoneme events, resampled to 48 kHz with libsoxr.
#include "simulate/speech.hpp"

#include <espeak-ng/speak_lib.h>
#include <soxr.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <random>
#include <set>

#include <sys/wait.h>
#include <unistd.h>

#include "core/text.hpp"
#include "prosody/pitch.hpp"
#include "swh/error.hpp"

namespace swh::simulate {
namespace {

// The sample rate of the engine started in a child process that speaks a line; its callback
// converts event times with it.
int g_engine_rate = 0;

struct Capture {
  int rate = 0;  // of the samples, as the engine reported it
  std::vector<short> samples;
  struct Event {
    bool word;
    int text_position;  // 1-based character offset in the SSML of the word (of the phone's word)
    std::string phone;
    int sample;  // at the engine's rate
  };
  std::vector<Event> events;
  // espeak-ng's phonemes of each accented word alone, '_' between phonemes, stress marks on
  // the vowels ("p_@_t_'eI_t#_oU"): which syllable its emphasis raises.
  std::vector<std::string> accented_phonemes;
};

int on_synth(short* wav, int count, espeak_EVENT* events) {
  Capture* capture = static_cast<Capture*>(events->user_data);
  if (wav != nullptr && count > 0)
    capture->samples.insert(capture->samples.end(), wav, wav + count);
  for (espeak_EVENT* e = events; e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    // Words and phones are both placed by audio_position (ms), one time base for both.
    int sample = static_cast<int>(static_cast<double>(e->audio_position) * g_engine_rate / 1000.0);
    if (e->type == espeakEVENT_WORD) {
      capture->events.push_back({true, e->text_position, {}, sample});
    } else if (e->type == espeakEVENT_PHONEME) {
      char name[9] = {};
      std::memcpy(name, e->id.string, 8);
      capture->events.push_back({false, e->text_position, name, sample});
    }
  }
  return 0;
}

// Runs in the child that speaks one line: every child starts its own engine.
void start_engine() {
  int rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                               espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
  if (rate <= 0)
    throw Error(Errc::unsupported, "espeak-ng cannot start", {},
                "install espeak-ng and espeak-ng-data (scripts/bootstrap does)");
  if (espeak_SetVoiceByName("en-us") != EE_OK && espeak_SetVoiceByName("en") != EE_OK) {
    throw Error(Errc::unsupported, "espeak-ng has no English voice", {}, "install espeak-ng-data");
  }
  espeak_SetSynthCallback(on_synth);
  g_engine_rate = rate;
}

std::string ssml_escape(const std::string& word) {
  return escape_markup(word);
}

void write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    ssize_t n = ::write(fd, p, size);
    if (n <= 0) _exit(3);
    p += n;
    size -= static_cast<std::size_t>(n);
  }
}

bool read_all(int fd, void* data, std::size_t size) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    ssize_t n = ::read(fd, p, size);
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// espeak-ng carries state from one utterance to the next inside a process, so the same text
// comes out differently the second time; only the first utterance after it starts repeats
// exactly. Each line is therefore spoken by a fresh child process, which sends back the
// samples and events through a pipe: the simulator stays deterministic for a seed.
Capture synthesize_in_child(const std::string& ssml, const SpeechStyle& style,
                            const std::vector<std::string>& accented_words) {
  int fds[2];
  if (::pipe(fds) != 0) throw Error(Errc::io_error, "cannot create a pipe for espeak-ng");
  pid_t child = ::fork();
  if (child < 0) throw Error(Errc::io_error, "cannot start a process for espeak-ng");
  if (child == 0) {
    ::close(fds[0]);
    Capture capture;
    try {
      start_engine();
    } catch (...) {
      _exit(2);
    }
    espeak_SetParameter(espeakRATE, style.words_per_minute, 0);
    espeak_SetParameter(espeakPITCH, style.pitch, 0);
    espeak_SetParameter(espeakRANGE, style.range, 0);
    espeak_Synth(ssml.c_str(), ssml.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8 | espeakSSML,
                 nullptr, &capture);
    espeak_Synchronize();
    for (const std::string& word : accented_words) {
      std::string phonemes;
      const void* cursor = word.c_str();
      while (cursor) {
        const char* piece = espeak_TextToPhonemes(&cursor, espeakCHARS_UTF8, '_' << 8);
        if (!piece) break;
        phonemes += (phonemes.empty() ? "" : "_") + std::string(piece);
      }
      capture.accented_phonemes.push_back(phonemes);
    }
    std::uint64_t counts[3] = {static_cast<std::uint64_t>(g_engine_rate), capture.samples.size(),
                               capture.events.size()};
    write_all(fds[1], counts, sizeof counts);
    write_all(fds[1], capture.samples.data(), capture.samples.size() * sizeof(short));
    for (const Capture::Event& e : capture.events) {
      char phone[8] = {};
      std::memcpy(phone, e.phone.data(), std::min<std::size_t>(8, e.phone.size()));
      std::int32_t fields[3] = {e.word ? 1 : 0, e.text_position, e.sample};
      write_all(fds[1], fields, sizeof fields);
      write_all(fds[1], phone, sizeof phone);
    }
    for (const std::string& phonemes : capture.accented_phonemes) {
      std::uint32_t size = static_cast<std::uint32_t>(phonemes.size());
      write_all(fds[1], &size, sizeof size);
      write_all(fds[1], phonemes.data(), size);
    }
    ::close(fds[1]);
    _exit(0);
  }
  ::close(fds[1]);
  Capture capture;
  std::uint64_t counts[3] = {};
  bool ok = read_all(fds[0], counts, sizeof counts) && counts[0] > 0 && counts[0] < 1000000 &&
            counts[1] < (1u << 30) && counts[2] < (1u << 24);
  if (ok) {
    capture.rate = static_cast<int>(counts[0]);
    capture.samples.resize(counts[1]);
    ok = read_all(fds[0], capture.samples.data(), counts[1] * sizeof(short));
    for (std::uint64_t i = 0; ok && i < counts[2]; ++i) {
      std::int32_t fields[3];
      char phone[9] = {};
      ok = read_all(fds[0], fields, sizeof fields) && read_all(fds[0], phone, 8);
      capture.events.push_back({fields[0] != 0, fields[1], phone, fields[2]});
    }
    for (std::size_t w = 0; ok && w < accented_words.size(); ++w) {
      std::uint32_t size = 0;
      ok = read_all(fds[0], &size, sizeof size) && size < 4096;
      std::string phonemes(ok ? size : 0, '\0');
      ok = ok && read_all(fds[0], phonemes.data(), size);
      capture.accented_phonemes.push_back(phonemes);
    }
  }
  ::close(fds[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  if (!ok || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error(
        Errc::unsupported,
        "espeak-ng could not speak the line (exit status " +
            std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")",
        {}, "install espeak-ng and espeak-ng-data with an English voice (scripts/bootstrap does)");
  }
  return capture;
}

bool is_pause(const std::string& phone) {
  return !phone.empty() && phone[0] == '_';
}

// The phone of a word's phones that carries its primary stress, from espeak-ng's phonemes of
// the word alone (secondary stress when it marks no primary); the longest phone when the two
// cannot be matched; -1 when the word has no phone.
int stressed_phone(const std::vector<int>& word_phones, const std::vector<SpokenPhone>& phones,
                   const std::string& phonemes) {
  if (word_phones.empty()) return -1;
  std::vector<std::string> names;
  int primary = -1, secondary = -1;
  std::size_t from = 0;
  while (from <= phonemes.size()) {
    std::size_t to = std::min(phonemes.find('_', from), phonemes.size());
    std::string name = phonemes.substr(from, to - from);
    from = to + 1;
    bool stressed = !name.empty() && name[0] == '\'';
    bool weaker = !name.empty() && name[0] == ',';
    while (!name.empty() && std::strchr("',%=", name[0])) name.erase(0, 1);
    if (name.empty()) continue;
    if (stressed && primary < 0) primary = static_cast<int>(names.size());
    if (weaker && secondary < 0) secondary = static_cast<int>(names.size());
    names.push_back(name);
  }
  int chosen = primary >= 0 ? primary : secondary;
  if (chosen >= 0 && names.size() == word_phones.size())
    return word_phones[static_cast<std::size_t>(chosen)];
  for (int p : word_phones) {
    if (chosen >= 0 &&
        phones[static_cast<std::size_t>(p)].phone == names[static_cast<std::size_t>(chosen)])
      return p;
  }
  return *std::max_element(word_phones.begin(), word_phones.end(), [&](int a, int b) {
    const SpokenPhone& x = phones[static_cast<std::size_t>(a)];
    const SpokenPhone& y = phones[static_cast<std::size_t>(b)];
    return x.end_s - x.start_s < y.end_s - y.start_s;
  });
}

// Each phrase's accent is where an analyst would mark it: the f0 peak of the stressed vowel
// of its accented word (where espeak-ng's emphasis raises the pitch), measured on the
// synthesized speech; the vowel's middle when no frame of it is voiced.
void place_accents(SpeechRendition& out, const std::vector<std::string>& accented_phonemes) {
  const prosody::PitchTrack pitch = prosody::track_pitch(out.samples, out.sample_rate);
  for (std::size_t p = 0; p < out.phrases.size(); ++p) {
    SpokenPhrase& phrase = out.phrases[p];
    const SpokenWord& word = out.words[static_cast<std::size_t>(phrase.accent_word)];
    std::vector<int> word_phones;
    for (std::size_t i = 0; i < out.phones.size(); ++i) {
      if (out.phones[i].word == phrase.accent_word) word_phones.push_back(static_cast<int>(i));
    }
    phrase.accent_phone = stressed_phone(word_phones, out.phones,
                                         p < accented_phonemes.size() ? accented_phonemes[p] : "");
    if (phrase.accent_phone < 0) {
      phrase.accent_s = word.start_s;
      continue;
    }
    const SpokenPhone& vowel = out.phones[static_cast<std::size_t>(phrase.accent_phone)];
    phrase.accent_s = 0.5 * (vowel.start_s + vowel.end_s);
    double highest = 0;
    for (const prosody::PitchFrame& f : pitch.frames) {
      if (f.time_s >= vowel.start_s && f.time_s <= vowel.end_s && f.f0_hz > highest) {
        highest = f.f0_hz;
        phrase.accent_s = f.time_s;
      }
    }
  }
}

}  // namespace

SpeechStyle vary_style(std::uint64_t seed, int rendition) {
  std::mt19937_64 rng(seed * 1000003u + static_cast<std::uint64_t>(rendition));
  auto around = [&](int centre, int spread) {
    return centre - spread + static_cast<int>(rng() % static_cast<std::uint64_t>(2 * spread + 1));
  };
  SpeechStyle style;
  style.words_per_minute = around(160, 20);
  style.pitch = around(50, 10);
  style.range = around(55, 15);
  style.break_ms = around(350, 100);
  return style;
}

int accent_position(const std::vector<std::string>& phrase) {
  static const std::set<std::string> function_words = {
      "a",    "an",   "the",  "to",   "of",    "on",  "in",  "at",   "by",  "for",
      "with", "and",  "or",   "but",  "you",   "i",   "me",  "we",   "it",  "he",
      "she",  "they", "that", "this", "is",    "are", "was", "were", "be",  "been",
      "do",   "did",  "so",   "too",  "still", "off", "up",  "now",  "then"};
  for (int i = static_cast<int>(phrase.size()) - 1; i >= 0; --i) {
    if (!function_words.contains(spoken_form(phrase[static_cast<std::size_t>(i)]))) return i;
  }
  return phrase.empty() ? 0 : static_cast<int>(phrase.size()) - 1;
}

SpeechRendition speak_line(const std::vector<std::vector<std::string>>& phrases,
                           const SpeechStyle& style) {
  SpeechRendition out;
  out.style = style;
  // SSML: each word's character offset is noted so that espeak-ng's word events can be matched
  // to the script's words (its positions are 1-based, in characters of the text it is given).
  std::string ssml = "<speak>";
  std::vector<int> word_offsets;
  for (std::size_t p = 0; p < phrases.size(); ++p) {
    if (phrases[p].empty()) continue;
    int accent = accent_position(phrases[p]);
    SpokenPhrase phrase;
    phrase.first_word = static_cast<int>(out.words.size());
    phrase.word_count = static_cast<int>(phrases[p].size());
    phrase.accent_word = phrase.first_word + accent;
    out.phrases.push_back(phrase);
    for (std::size_t w = 0; w < phrases[p].size(); ++w) {
      bool accented = static_cast<int>(w) == accent;
      if (accented) ssml += "<emphasis level=\"strong\">";
      word_offsets.push_back(static_cast<int>(ssml.size()) + 1);
      ssml += ssml_escape(phrases[p][w]);
      if (accented) ssml += "</emphasis>";
      ssml += " ";
      out.words.push_back(
          {phrases[p][w], 0, 0, static_cast<int>(out.phrases.size()) - 1, accented});
    }
    if (p + 1 < phrases.size())
      ssml += "<break time=\"" + std::to_string(style.break_ms) + "ms\"/> ";
  }
  ssml += "</speak>";
  if (out.words.empty()) throw Error(Errc::invalid_argument, "a line with no words to speak");

  std::vector<std::string> accented_words;
  for (const SpokenPhrase& phrase : out.phrases) {
    accented_words.push_back(out.words[static_cast<std::size_t>(phrase.accent_word)].text);
  }
  Capture capture = synthesize_in_child(ssml, style, accented_words);
  if (capture.samples.empty())
    throw Error(Errc::unsupported, "espeak-ng produced no audio", {}, "check its installation");

  // 16-bit samples at the engine's rate → floats at 48 kHz.
  const double ratio = 48000.0 / capture.rate;
  std::vector<float> source(capture.samples.size());
  for (std::size_t i = 0; i < source.size(); ++i)
    source[i] = static_cast<float>(capture.samples[i]) / 32768.0f;
  out.samples.resize(
      static_cast<std::size_t>(std::ceil(static_cast<double>(source.size()) * ratio)) + 16);
  std::size_t produced = 0;
  soxr_quality_spec_t quality = soxr_quality_spec(SOXR_HQ, 0);
  // One thread: the same input must give the same samples, run after run.
  soxr_runtime_spec_t runtime = soxr_runtime_spec(1);
  soxr_error_t error =
      soxr_oneshot(capture.rate, 48000, 1, source.data(), source.size(), nullptr,
                   out.samples.data(), out.samples.size(), &produced, nullptr, &quality, &runtime);
  if (error) throw Error(Errc::unsupported, std::string("resampling failed: ") + error);
  out.samples.resize(produced);
  const double engine_rate = capture.rate;

  // Each phone belongs to the word at its own text position (espeak-ng's word events can
  // run a word ahead of the phones, so their times are not used); a word lasts from its first
  // phone to the end of its last, and the pause after it is not part of it.
  auto word_at = [&](int text_position) -> int {
    auto after = std::upper_bound(word_offsets.begin(), word_offsets.end(), text_position);
    return after == word_offsets.begin() ? -1 : static_cast<int>(after - word_offsets.begin()) - 1;
  };
  for (const Capture::Event& e : capture.events) {
    double t = e.sample / engine_rate;
    if (!out.phones.empty() && out.phones.back().end_s == 0)
      out.phones.back().end_s = t;  // any event ends the open phone
    if (e.word || is_pause(e.phone)) continue;
    int word = word_at(e.text_position);
    if (word < 0) continue;
    out.phones.push_back({e.phone, t, 0, word});
  }
  double end = out.duration_s();
  if (!out.phones.empty() && out.phones.back().end_s == 0) out.phones.back().end_s = end;
  std::vector<bool> heard(out.words.size(), false);
  for (const SpokenPhone& p : out.phones) {
    SpokenWord& w = out.words[static_cast<std::size_t>(p.word)];
    if (!heard[static_cast<std::size_t>(p.word)]) w.start_s = p.start_s;
    heard[static_cast<std::size_t>(p.word)] = true;
    w.end_s = p.end_s;
  }
  for (std::size_t w = 0; w < out.words.size(); ++w) {
    if (heard[w]) continue;
    // No phone of its own (espeak-ng merged it into a neighbour): an empty span where it is.
    double at = w > 0 ? out.words[w - 1].end_s : 0;
    out.words[w].start_s = out.words[w].end_s = at;
  }
  for (SpokenPhrase& p : out.phrases) {
    p.start_s = out.words[static_cast<std::size_t>(p.first_word)].start_s;
    p.end_s = out.words[static_cast<std::size_t>(p.first_word + p.word_count - 1)].end_s;
  }
  place_accents(out, capture.accented_phonemes);
  return out;
}

}  // namespace swh::simulate
