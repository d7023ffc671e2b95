// pocketsphinx forced alignment: word pass, phone pass, free phone loop.
#include "align/aligner.hpp"

#include <pocketsphinx.h>
#include <soxr.h>
#include <sphinxbase/ckd_alloc.h>
#include <sphinxbase/err.h>
#include <sphinxbase/fsg_model.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include "align/pronouncer.hpp"
#include "core/text.hpp"
#include "swh/error.hpp"

namespace swh::align {
namespace {

constexpr int kRate = 16000;
constexpr std::size_t kSamplesPerFrame = 160;  // pocketsphinx's -frate 100
constexpr double kFrame_s = static_cast<double>(kSamplesPerFrame) / kRate;

// The context-independent phones of the en-us model, each added as a one-phone "word" for the
// phone pass.
const char* const kPhones[] = {"AA", "AE", "AH", "AO", "AW", "AY", "B",  "CH", "D",  "DH",
                               "EH", "ER", "EY", "F",  "G",  "HH", "IH", "IY", "JH", "K",
                               "L",  "M",  "N",  "NG", "OW", "OY", "P",  "R",  "S",  "SH",
                               "T",  "TH", "UH", "UW", "V",  "W",  "Y",  "Z",  "ZH"};

const std::pair<const char*, const char*> kReducedForms[] = {
    {"your(3)", "Y ER"},
    {"you(2)", "Y AH"},
    {"and(3)", "AH N"},
    {"them(3)", "AH M"},
    // The dictionary's "hmm" has no vowel; speakers often give it one.
    {"hmm(2)", "HH AH M"}};

std::string phone_word(const std::string& phone) {
  return "ph_" + ascii_lowercase(phone);
}

struct Segment {
  std::string word;
  int first = 0, last = 0;  // frames, inclusive
  int ascr = 0;
};

}  // namespace

std::vector<std::int16_t> dithered_pcm16(std::span<const float> x) {
  std::vector<std::int16_t> out(x.size());
  std::uint32_t state = 0x9e3779b9u;
  auto uniform = [&] {
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return static_cast<double>(state) / 4294967296.0;
  };
  for (std::size_t i = 0; i < x.size(); ++i) {
    double v = std::clamp(static_cast<double>(x[i]), -1.0, 1.0) * 32766.0 + (uniform() - uniform());
    out[i] = static_cast<std::int16_t>(std::lround(std::clamp(v, -32768.0, 32767.0)));
  }
  return out;
}

namespace {

std::vector<std::string> split_phones(const std::string& text) {
  std::vector<std::string> phones;
  std::string piece;
  for (char c : text) {
    if (c == ' ') {
      if (!piece.empty()) phones.push_back(piece);
      piece.clear();
    } else {
      piece += c;
    }
  }
  if (!piece.empty()) phones.push_back(piece);
  return phones;
}

}  // namespace

void refine_pause_edges(std::span<const std::int16_t> audio, Alignment& out,
                        const std::vector<bool>& after_pause,
                        const std::vector<bool>& before_pause) {
  constexpr int kWindow = 80, kHop = 16;  // 5 ms windows every 1 ms
  auto level_at = [&](double t) {
    const std::ptrdiff_t centre = static_cast<std::ptrdiff_t>(t * kRate);
    double sum = 1;
    for (std::ptrdiff_t i = centre - kWindow / 2; i < centre + kWindow / 2; ++i) {
      if (i < 0 || i >= static_cast<std::ptrdiff_t>(audio.size())) continue;
      sum += static_cast<double>(audio[static_cast<std::size_t>(i)]) *
             audio[static_cast<std::size_t>(i)];
    }
    return 10 * std::log10(sum / kWindow);
  };
  auto crossing = [&](double around, bool rising) {
    std::vector<double> times, levels;
    for (double t = around - 0.03; t <= around + 0.03 + 1e-9;
         t += static_cast<double>(kHop) / kRate) {
      times.push_back(t);
      levels.push_back(level_at(t));
    }
    const auto [lo, hi] = std::minmax_element(levels.begin(), levels.end());
    if (*hi - *lo < 10) return around;  // no clear edge here
    const double half = 0.5 * (*lo + *hi);
    if (rising) {
      for (std::size_t i = 0; i < levels.size(); ++i)
        if (levels[i] >= half) return times[i];
    } else {
      for (std::size_t i = levels.size(); i-- > 0;)
        if (levels[i] >= half) return times[i];
    }
    return around;
  };
  for (std::size_t i = 0; i < out.words.size(); ++i) {
    AlignedWord& w = out.words[i];
    if (after_pause[i]) w.start_s = std::min(crossing(w.start_s, true), w.end_s);
    if (before_pause[i]) w.end_s = std::max(crossing(w.end_s, false), w.start_s);
  }
}

const char* misread_kind_name(Misread::Kind kind) {
  switch (kind) {
    case Misread::Kind::substituted:
      return "substituted";
    case Misread::Kind::inserted:
      return "inserted";
    case Misread::Kind::deleted:
      return "deleted";
  }
  return "?";
}

// One search over one utterance: whether it reached the grammar's end, and its segments.
struct Aligner::Decode {
  bool matched = false;
  int score = 0;
  int frames = 0;
  std::vector<Segment> segments;
  long long acoustic() const {
    long long sum = 0;
    for (const Segment& s : segments) sum += s.ascr;
    return sum;
  }
};

std::vector<float> resample_to_16k(std::span<const float> samples, int sample_rate) {
  if (sample_rate == kRate) return std::vector<float>(samples.begin(), samples.end());
  if (sample_rate <= 0) throw Error(Errc::invalid_argument, "the audio has no sample rate");
  std::vector<float> out(static_cast<std::size_t>(
                             std::ceil(static_cast<double>(samples.size()) * kRate / sample_rate)) +
                         16);
  std::size_t done = 0;
  soxr_io_spec_t io = soxr_io_spec(SOXR_FLOAT32_I, SOXR_FLOAT32_I);
  soxr_quality_spec_t quality = soxr_quality_spec(SOXR_HQ, 0);
  soxr_error_t error = soxr_oneshot(sample_rate, kRate, 1, samples.data(), samples.size(), nullptr,
                                    out.data(), out.size(), &done, &io, &quality, nullptr);
  if (error)
    throw Error(Errc::invalid_argument, std::string("resampling to 16 kHz failed: ") + error);
  out.resize(done);
  return out;
}

struct Aligner::Decoder {
  cmd_ln_t* config = nullptr;
  ps_decoder_t* ps = nullptr;
  std::vector<std::string> generated;  // by espeak-ng in this call
  // A decoder with -senlogdir writes every utterance's senone scores to DIR/NNNNNNNNN.sen,
  // numbered from 0 by utterance; the file is closed when the next utterance starts. Only the
  // scores handed out by last_scores() are kept (their reader removes them): the others are
  // removed once closed, so that a long-lived aligner holds at most two such files.
  std::filesystem::path score_dir;
  unsigned utterances = 0;
  std::optional<unsigned> handed_out;

  std::filesystem::path score_file(unsigned utterance) const {
    char name[16];
    std::snprintf(name, sizeof name, "%09u.sen", utterance);
    return score_dir / name;
  }

  void start_utterance() {
    ps_start_utt(ps);
    if (!score_dir.empty() && utterances > 0 && handed_out != utterances - 1) {
      std::error_code ignored;
      std::filesystem::remove(score_file(utterances - 1), ignored);
    }
    ++utterances;
  }

  ~Decoder() {
    if (ps) ps_free(ps);
    if (config) cmd_ln_free_r(config);
  }

  std::string lookup(const std::string& word) {
    char* phones = ps_lookup_word(ps, word.c_str());
    if (!phones) return "";
    std::string out(phones);
    ckd_free(phones);
    return out;
  }

  // Every word in the dictionary, or pronounced by espeak-ng and added.
  void ensure(const std::string& word) {
    if (!lookup(word).empty()) return;
    Pronunciation p;
    // A hyphenated compound the dictionary lacks is its parts said in a row ("ill-disposed").
    std::string parts;
    bool all_known = word.find('-') != std::string::npos;
    for (std::size_t begin = 0; all_known && begin <= word.size();) {
      std::size_t end = std::min(word.find('-', begin), word.size());
      std::string part = word.substr(begin, end - begin);
      std::string phones = part.empty() ? "" : lookup(part);
      if (!part.empty() && phones.empty()) all_known = false;
      if (!phones.empty()) parts += (parts.empty() ? "" : " ") + phones;
      begin = end + 1;
    }
    if (all_known && !parts.empty()) {
      p.phones = parts;
    } else {
      p = espeak_pronunciation(word);
    }
    if (ps_add_word(ps, word.c_str(), p.phones.c_str(), TRUE) < 0) {
      ErrorPosition where;
      where.source = word;
      throw Error(Errc::unsupported,
                  "pocketsphinx refused the pronunciation \"" + p.phones + "\" of \"" + word + "\"",
                  where, "spell the word as it is said");
    }
    if (!all_known) generated.push_back(word + ": " + p.phones);
  }

  // A chain of words with an optional pause (<sil>) before the first and after the words
  // listed (`pause_after[i]`; empty: after every word), as a self-loop on the state between.
  void set_chain(const char* name, const std::vector<std::string>& words, double pause_probability,
                 std::vector<bool> pause_after = {}) {
    const float lw = cmd_ln_float32_r(ps_get_config(ps), "-lw");
    const int n = static_cast<int>(words.size());
    if (pause_after.empty()) pause_after.assign(words.size(), true);
    fsg_model_t* fsg = fsg_model_init(name, ps_get_logmath(ps), lw, n + 1);
    fsg->start_state = 0;
    fsg->final_state = n;
    for (int i = 0; i < n; ++i)
      fsg_model_trans_add(fsg, i, i + 1, 0,
                          fsg_model_word_add(fsg, words[static_cast<std::size_t>(i)].c_str()));
    const float p = static_cast<float>(pause_probability);
    fsg_model_add_silence(fsg, "<sil>", 0, p);
    for (int i = 0; i < n; ++i)
      if (pause_after[static_cast<std::size_t>(i)]) fsg_model_add_silence(fsg, "<sil>", i + 1, p);
    int rc = ps_set_fsg(ps, name, fsg);
    fsg_model_free(fsg);
    if (rc < 0)
      throw Error(Errc::unsupported,
                  std::string("pocketsphinx could not build the ") + name + " grammar");
  }

  Decode run(std::span<const std::int16_t> audio, const char* search) {
    ps_set_search(ps, search);
    // The whole utterance at once, so that cepstral mean normalisation sees all of it.
    start_utterance();
    ps_process_raw(ps, audio.data(), audio.size(), FALSE, TRUE);
    ps_end_utt(ps);
    return result();
  }

  // The senone scores of the last utterance `run` decoded, complete on disk: an empty
  // utterance closes its file.
  std::filesystem::path last_scores() {
    handed_out = utterances - 1;
    start_utterance();
    ps_end_utt(ps);
    return score_file(*handed_out);
  }

  // A search over senone scores another decoder of the same model wrote: no Gaussian is
  // evaluated again.
  Decode replay(const std::filesystem::path& scores, const char* search) {
    ps_set_search(ps, search);
    FILE* file = std::fopen(scores.c_str(), "rb");
    if (!file) {
      throw Error(Errc::io_error, "the aligner's senone scores could not be read back",
                  ErrorPosition::of(scores.string()),
                  "check that the temporary folder (TMPDIR) is writable and has room");
    }
    ps_decode_senscr(ps, file);
    std::fclose(file);
    return result();
  }

  Decode result() {
    Decode d;
    int32 score = 0;
    const char* hyp = ps_get_hyp(ps, &score);
    d.matched = hyp != nullptr;
    d.score = score;
    d.frames = ps_get_n_frames(ps);
    for (ps_seg_t* s = ps_seg_iter(ps); s; s = ps_seg_next(s)) {
      Segment seg;
      seg.word = ps_seg_word(s);
      ps_seg_frames(s, &seg.first, &seg.last);
      int32 ascr = 0, lscr = 0, lback = 0;
      ps_seg_prob(s, &ascr, &lscr, &lback);
      seg.ascr = ascr;
      d.segments.push_back(std::move(seg));
    }
    return d;
  }
};

// -remove_silence no: its voice activity detection drops frames and shifts every time.
// -bestpath no: the Viterbi backtrace, not a lattice's best path. -fsgusefiller no: no [NOISE]
// loops; pauses are the grammar's own. -compallsen yes: every senone scored in every frame, so
// that the forced and the free-loop scores are comparable. -allphone_ci yes: the free loop over
// context-independent phones, ten times faster than over triphones. -topn 3 Gaussians per
// codebook (the model's default is 4): on the simulated takes 72.6% of boundaries within 25 ms
// with 2, 73.9% with 3, 74.4% with 4, at 0.036, 0.045 and 0.050 × real time; the careful
// decoder, used for the rare utterance the fast one cannot fit, keeps 4 and wider beams.
// -wbeam 1e-60: the default word-exit beam (7e-29) loses the path in takes of minutes.
// The cheap decoder (a long take's first pass, whose scores are not wanted) scores only the
// senones its search keeps active (-compallsen no), a fraction of the cost, with the careful
// decoder's wider beams: with the default ones the pass over 200 s of takes lost its path and
// fell back to the careful decoder (0.11 → 0.065 × real time for the long take).
std::unique_ptr<Aligner::Decoder> Aligner::make_decoder(DecoderKind kind) const {
  auto decoder = std::make_unique<Decoder>();
  std::vector<std::string> settings = {"-hmm",
                                       model_.acoustic_model,
                                       "-dict",
                                       model_.dictionary,
                                       "-samprate",
                                       "16000",
                                       "-remove_silence",
                                       "no",
                                       "-bestpath",
                                       "no",
                                       "-fsgusefiller",
                                       "no",
                                       "-allphone_ci",
                                       "yes",
                                       "-logfn",
                                       "/dev/null"};
  // The decoders that score every senone write the scores down (-senlogdir) for the replay
  // decoder, which searches them again (-pl_window 0: with a phone lookahead the replayed
  // frames come back misaligned).
  auto write_scores = [&](const char* name) {
    decoder->score_dir = scores_dir_ / name;
    std::error_code error;
    std::filesystem::create_directory(decoder->score_dir, error);
    if (error) {
      throw Error(Errc::io_error, "the aligner cannot make a folder: " + error.message(),
                  ErrorPosition::of(decoder->score_dir.string()),
                  "point TMPDIR at a writable folder with room");
    }
    settings.insert(settings.end(), {"-senlogdir", decoder->score_dir.string(), "-pl_window", "0"});
  };
  switch (kind) {
    case DecoderKind::fast:
      settings.insert(settings.end(), {"-compallsen", "yes", "-topn", "3", "-wbeam", "1e-60"});
      write_scores("fast");
      break;
    case DecoderKind::careful:
      settings.insert(settings.end(), {"-compallsen", "yes", "-beam", "1e-80", "-pbeam", "1e-80",
                                       "-wbeam", "1e-60"});
      write_scores("careful");
      break;
    case DecoderKind::phones:
      settings.insert(settings.end(), {"-compallsen", "no", "-topn", "2", "-beam", "1e-80",
                                       "-pbeam", "1e-80", "-wbeam", "1e-60"});
      break;
    case DecoderKind::replay:
      settings.insert(settings.end(), {"-wbeam", "1e-60", "-pl_window", "0"});
      break;
  }
  std::vector<char*> argv;
  for (std::string& s : settings) argv.push_back(s.data());
  decoder->config =
      cmd_ln_parse_r(nullptr, ps_args(), static_cast<int32>(argv.size()), argv.data(), TRUE);
  if (decoder->config) decoder->ps = ps_init(decoder->config);
  if (!decoder->ps) {
    throw Error(Errc::unsupported, "pocketsphinx could not load the model",
                ErrorPosition::of(model_.acoustic_model), "reinstall pocketsphinx-en-us");
  }
  // Reduced forms of function words that read speech uses and CMUdict lacks ("had your" said
  // as "hadjer"): alternates, so that the search picks whichever was said.
  for (const auto& [variant, phones] : kReducedForms) {
    if (decoder->lookup(variant).empty()) ps_add_word(decoder->ps, variant, phones, FALSE);
  }
  const std::size_t count = std::size(kPhones);
  for (std::size_t i = 0; i < count; ++i)
    ps_add_word(decoder->ps, phone_word(kPhones[i]).c_str(), kPhones[i],
                i + 1 == count ? TRUE : FALSE);
  if (ps_set_allphone(decoder->ps, "loop", nullptr) < 0) {
    throw Error(Errc::unsupported, "pocketsphinx could not build its phone loop");
  }
  return decoder;
}

namespace {

std::filesystem::path new_scores_dir() {
  static std::atomic<unsigned> aligners{0};
  const std::string name =
      "swh-align-" + std::to_string(::getpid()) + "-" + std::to_string(aligners++);
  // The scores are read back within milliseconds and removed: memory (/dev/shm) suits them
  // better than a disk, unless TMPDIR says where they go.
  std::error_code error;
  std::filesystem::path dir =
      (!std::getenv("TMPDIR") && std::filesystem::is_directory("/dev/shm", error)
           ? std::filesystem::path("/dev/shm")
           : std::filesystem::temp_directory_path(error)) /
      name;
  if (!error) std::filesystem::create_directories(dir, error);
  if (error) {
    ErrorPosition where;
    where.source = dir.string();
    throw Error(Errc::io_error,
                "the aligner cannot make its folder of senone scores: " + error.message(), where,
                "point TMPDIR at a writable folder with room (about 1 MB per second of audio)");
  }
  return dir;
}

// A file of senone scores, removed when done with.
struct ScoreFile {
  std::filesystem::path path;
  ~ScoreFile() {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
  }
};

}  // namespace

Aligner::Aligner(const AlignerModel& model) : model_(model), scores_dir_(new_scores_dir()) {
  for (const std::string& path : {model.acoustic_model, model.dictionary}) {
    if (!std::filesystem::exists(path)) {
      throw Error(Errc::not_found, "the speech model is missing", ErrorPosition::of(path),
                  "install pocketsphinx-en-us (scripts/bootstrap does)");
    }
  }
  err_set_logfp(nullptr);
  decoder(DecoderKind::fast);
}

Aligner::~Aligner() {
  for (std::unique_ptr<Decoder>& d : decoders_) d.reset();  // closes their score files
  std::error_code ignored;
  std::filesystem::remove_all(scores_dir_, ignored);
}

std::string Aligner::pronunciation(const std::string& word) {
  Decoder& d = decoder(DecoderKind::fast);
  d.generated.clear();
  d.ensure(word);
  return d.lookup(word);
}

std::vector<std::optional<double>> Aligner::fit(
    std::span<const float> samples, int sample_rate,
    const std::vector<std::vector<std::string>>& candidates) {
  if (samples.empty()) throw Error(Errc::invalid_argument, "nothing to fit: no audio");
  // One evaluation of the audio by the fast decoder, never the careful one (scores of
  // decoders with different Gaussians do not compare); each text is then searched over it.
  Decoder& fast = decoder(DecoderKind::fast);
  fast.run(dithered_pcm16(resample_to_16k(samples, sample_rate)), "loop");
  const ScoreFile scores{fast.last_scores()};
  Decoder& replay = decoder(DecoderKind::replay);
  std::vector<std::optional<double>> fits;
  for (const std::vector<std::string>& words : candidates) {
    if (words.empty()) throw Error(Errc::invalid_argument, "nothing to fit: a text has no words");
    for (const std::string& w : words) replay.ensure(w);
    replay.set_chain("words", words, AlignOptions{}.pause_probability);
    Decode d = replay.replay(scores.path, "words");
    if (d.matched && d.frames > 0)
      fits.push_back(static_cast<double>(d.acoustic()) / d.frames);
    else
      fits.push_back(std::nullopt);
  }
  return fits;
}

Aligner::Decoder& Aligner::decoder(DecoderKind kind) {
  std::unique_ptr<Decoder>& slot = decoders_[static_cast<std::size_t>(kind)];
  if (!slot) slot = make_decoder(kind);
  return *slot;
}

Aligner::Decoder& Aligner::word_pass(std::span<const std::int16_t> audio,
                                     const std::vector<std::string>& words,
                                     double pause_probability, Decode& pass, DecoderKind first) {
  auto run = [&](Decoder& d) {
    d.generated.clear();
    for (const std::string& w : words) d.ensure(w);
    d.set_chain("words", words, pause_probability);
    pass = d.run(audio, "words");
  };
  run(decoder(first));
  if (pass.matched) return decoder(first);
  run(decoder(DecoderKind::careful));
  return decoder(DecoderKind::careful);
}

namespace {

[[noreturn]] void throw_unfitted() {
  throw Error(Errc::format_error, "the speech could not be fitted to the words at all", {},
              "check that the take holds this line, or align it against the right text");
}

// Where a long take is cut: in the middle of pauses the whole-take pass found between words,
// each piece at least `piece_s` long and the last one too (a short tail stays with the piece
// before it). Each cut is a frame and the number of words before it.
std::vector<std::pair<int, std::size_t>> piece_cuts(const std::vector<Segment>& segments,
                                                    int frames, double piece_s) {
  constexpr int kMinPauseFrames = 15;  // 150 ms: a real pause, not a stop closure
  const int piece_frames = static_cast<int>(piece_s / kFrame_s);
  std::vector<std::pair<int, std::size_t>> cuts;
  int last_cut = 0;
  std::size_t words = 0;
  for (const Segment& s : segments) {
    if (s.word != "<sil>") {
      if (s.word != "(NULL)") ++words;
      continue;
    }
    const int middle = (s.first + s.last + 1) / 2;
    const bool between_words = words > 0;
    if (between_words && s.last - s.first + 1 >= kMinPauseFrames &&
        middle - last_cut >= piece_frames && frames - middle >= piece_frames) {
      cuts.push_back({middle, words});
      last_cut = middle;
    }
  }
  return cuts;
}

}  // namespace

Alignment Aligner::align(std::span<const float> samples, int sample_rate,
                         const std::vector<std::string>& words, const AlignOptions& options) {
  if (words.empty()) throw Error(Errc::invalid_argument, "there are no words to align");
  if (samples.empty()) throw Error(Errc::invalid_argument, "there is no audio to align");
  const std::vector<std::int16_t> audio = dithered_pcm16(resample_to_16k(samples, sample_rate));
  const double duration_s = static_cast<double>(audio.size()) / kRate;
  if (duration_s < 2 * options.piece_s) return align_piece(audio, words, options);

  // A long take: one pass over all of it finds pauses between words; each piece between two
  // of them is then aligned alone (its own cepstral mean, its own search), so that an error in
  // one part cannot pull the rest along.
  // Only its pauses are wanted, not its scores: the decoder that scores only what it searches.
  Decode whole;
  word_pass(audio, words, options.pause_probability, whole, DecoderKind::phones);
  if (!whole.matched) throw_unfitted();
  const auto cuts = piece_cuts(whole.segments, whole.frames, options.piece_s);
  if (cuts.empty()) return align_piece(audio, words, options);
  Alignment out;
  out.duration_s = duration_s;
  double score_sum = 0, loop_sum = 0;
  std::size_t first_word = 0, first_sample = 0;
  for (std::size_t k = 0; k <= cuts.size(); ++k) {
    const std::size_t end_word = k < cuts.size() ? cuts[k].second : words.size();
    const std::size_t end_sample =
        k < cuts.size() ? static_cast<std::size_t>(cuts[k].first) * kSamplesPerFrame : audio.size();
    const std::vector<std::string> piece_words(
        words.begin() + static_cast<std::ptrdiff_t>(first_word),
        words.begin() + static_cast<std::ptrdiff_t>(end_word));
    Alignment piece = align_piece(std::span(audio).subspan(first_sample, end_sample - first_sample),
                                  piece_words, options);
    const double offset_s = static_cast<double>(first_sample) / kRate;
    for (AlignedWord& w : piece.words) {
      w.start_s += offset_s;
      w.end_s += offset_s;
      for (AlignedPhone& p : w.phones) {
        p.start_s += offset_s;
        p.end_s += offset_s;
      }
    }
    for (std::size_t i : piece.suspect_words) out.suspect_words.push_back(first_word + i);
    out.suspect = out.suspect || piece.suspect;
    out.generated.insert(out.generated.end(), piece.generated.begin(), piece.generated.end());
    out.words.insert(out.words.end(), std::make_move_iterator(piece.words.begin()),
                     std::make_move_iterator(piece.words.end()));
    out.frames += piece.frames;
    score_sum += piece.score * piece.frames;
    loop_sum += piece.loop_score * piece.frames;
    if (k < cuts.size()) out.cuts_s.push_back(static_cast<double>(end_sample) / kRate);
    first_word = end_word;
    first_sample = end_sample;
  }
  out.score = score_sum / std::max(1, out.frames);
  out.loop_score = loop_sum / std::max(1, out.frames);
  out.mismatch = out.loop_score - out.score;
  if (out.mismatch > options.suspect_mismatch) out.suspect = true;
  return out;
}

Alignment Aligner::align_piece(std::span<const std::int16_t> audio,
                               const std::vector<std::string>& words, const AlignOptions& options) {
  Decode pass;
  Decoder& d = word_pass(audio, words, options.pause_probability, pass, DecoderKind::fast);
  if (!pass.matched) throw_unfitted();
  // The phone pass and the check search the word pass's senone scores again.
  const ScoreFile scores{d.last_scores()};
  Alignment out;
  out.frames = pass.frames;
  out.duration_s = static_cast<double>(audio.size()) / kRate;
  out.generated = d.generated;
  std::vector<int> word_ascr;
  std::vector<bool> after_pause, before_pause;
  bool pause = true;  // the utterance's start counts as one
  for (const Segment& s : pass.segments) {
    if (s.word == "<sil>" || s.word == "(NULL)") {
      pause = true;
      if (!before_pause.empty()) before_pause.back() = true;
      continue;
    }
    after_pause.push_back(pause);
    before_pause.push_back(false);
    pause = false;
    AlignedWord w;
    w.variant = s.word;
    w.token = s.word.substr(0, s.word.find('('));
    w.pronunciation = d.lookup(s.word);
    w.start_s = s.first * kFrame_s;
    w.end_s = (s.last + 1) * kFrame_s;
    word_ascr.push_back(s.ascr);
    out.words.push_back(std::move(w));
  }
  if (out.words.size() != words.size()) {
    throw Error(Errc::format_error,
                "the alignment found " + std::to_string(out.words.size()) + " of the " +
                    std::to_string(words.size()) + " words",
                {}, "check the text against the recording");
  }
  out.score = pass.frames > 0 ? static_cast<double>(pass.acoustic()) / pass.frames : 0;
  if (!before_pause.empty()) before_pause.back() = true;  // so does its end
  if (options.refine) refine_pause_edges(audio, out, after_pause, before_pause);

  if (options.phones) {
    // One phone per "word", pauses allowed only between the words of the first pass.
    std::vector<std::string> phones;
    std::vector<int> word_of_phone;
    std::vector<bool> ends_word;
    for (std::size_t i = 0; i < out.words.size(); ++i) {
      for (const std::string& p : split_phones(out.words[i].pronunciation)) {
        phones.push_back(phone_word(p));
        word_of_phone.push_back(static_cast<int>(i));
        ends_word.push_back(false);
      }
      if (!ends_word.empty()) ends_word.back() = true;
    }
    Decoder& replay = decoder(DecoderKind::replay);
    replay.set_chain("phones", phones, options.pause_probability, ends_word);
    Decode phone_pass = replay.replay(scores.path, "phones");
    if (!phone_pass.matched) {
      Decoder& careful = decoder(DecoderKind::careful);
      careful.set_chain("phones", phones, options.pause_probability, ends_word);
      phone_pass = careful.run(audio, "phones");
    }
    std::size_t k = 0;
    for (const Segment& s : phone_pass.segments) {
      if (!s.word.starts_with("ph_") || k >= phones.size()) continue;
      AlignedWord& w = out.words[static_cast<std::size_t>(word_of_phone[k])];
      const std::string phone = ascii_uppercase(s.word.substr(3));
      // Kept inside the word the first pass placed, and in order.
      double start = std::clamp(s.first * kFrame_s, w.start_s, w.end_s);
      double end = std::clamp((s.last + 1) * kFrame_s, start, w.end_s);
      if (!w.phones.empty()) start = std::max(start, w.phones.back().end_s);
      w.phones.push_back({phone, start, std::max(start, end)});
      ++k;
    }
    for (AlignedWord& w : out.words) {
      if (w.phones.empty()) continue;
      w.phones.front().start_s = w.start_s;
      w.phones.back().end_s = w.end_s;
    }
  }

  if (options.check) {
    Decode loop = decoder(DecoderKind::replay).replay(scores.path, "loop");
    if (loop.matched && loop.frames > 0) {
      out.loop_score = static_cast<double>(loop.score) / loop.frames;
      out.mismatch = out.loop_score - out.score;
      out.suspect = out.mismatch > options.suspect_mismatch;
      // Each word against the loop's phones over the same frames.
      std::vector<std::pair<double, std::size_t>> worst;
      for (std::size_t i = 0; i < out.words.size(); ++i) {
        const int first = static_cast<int>(std::lround(out.words[i].start_s / kFrame_s));
        const int last = static_cast<int>(std::lround(out.words[i].end_s / kFrame_s)) - 1;
        double loop_ascr = 0;
        for (const Segment& s : loop.segments) {
          int overlap = std::min(last, s.last) - std::max(first, s.first) + 1;
          if (overlap > 0)
            loop_ascr += static_cast<double>(s.ascr) * overlap / (s.last - s.first + 1);
        }
        const int frames = std::max(1, last - first + 1);
        out.words[i].mismatch = (loop_ascr - word_ascr[i]) / frames;
        worst.push_back({out.words[i].mismatch, i});
      }
      std::sort(worst.begin(), worst.end(), std::greater<>());
      // A misread word stands out against the take's own typical word, whatever the voice.
      std::vector<double> values;
      for (const AlignedWord& w : out.words) values.push_back(w.mismatch);
      std::nth_element(values.begin(),
                       values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2),
                       values.end());
      const double typical = values[values.size() / 2];
      for (const auto& [m, i] : worst) {
        // Below 120 ms a word's own score is too noisy to accuse it alone.
        const bool long_enough = out.words[i].end_s - out.words[i].start_s >= 0.12;
        if (long_enough && m - typical > options.suspect_word_excess &&
            out.suspect_words.size() < 3)
          out.suspect_words.push_back(i);
      }
      if (out.suspect && out.suspect_words.empty() && !worst.empty())
        out.suspect_words.push_back(worst.front().second);
      out.suspect = out.suspect || !out.suspect_words.empty();
    }
  }
  return out;
}

}  // namespace swh::align
