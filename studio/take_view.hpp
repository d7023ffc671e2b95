// What the analysts' review page shows of a take, as JSON (`GET /api/take/T`): the sound as a
// waveform envelope, f0 and intensity, the words, phones and phrases, each hand's effort on
// the take's clock, the media to play in sync with their placements, and every item with its
// state and version — the version a decision on it must name.
#pragma once

#include <nlohmann/json.hpp>

#include "review/take_analysis.hpp"
#include "store/store.hpp"

namespace swh::studio {

// Envelope buckets a second of the waveform is drawn from.
inline constexpr int kWaveformBucketsPerSecond = 200;

// {take, line, text, duration_s, sample_rate, waveform{buckets_per_s, min[], max[]},
//  pitch{step_s, start_s, f0_hz[]}, intensity{step_s, start_s, db[]}, words[], phones[],
//  phrases[], effort{rate_hz, hands[{side, start_s, energy[]}]}, media{audio{sha256, file,
//  speech}, video, skeleton},
//  items[{key, kind, phrase, side, state, version, time_s, end_s, label, analyst, conflict,
//  score, rank}], notes[]}. Media are named by their object's SHA-256 (GET /media/SHA); the
//  video's `browser` is its copy a browser plays. A medium's time is (take time − offset_s) ×
//  (1 + drift).
nlohmann::json take_view(store::Store& store, const review::TakeAnalysis& analysis);

// The take's speech as the page plays it and draws its spectrogram from: the recorder's speech
// channel alone (no LTC in the analyst's ear), mono 16-bit PCM WAV at its own rate — a third of
// a 24-bit stereo recorder file.
std::string speech_wav(const review::TakeSound& sound);

// How the page names an item: "p12" (proposal 12, whether or not an analyst changed it yet),
// "i7" (item 7, added by an analyst).
std::string item_key(const store::AnnotationState& state);

// An item as the page lists it: {key, kind, phrase, side, state, version, time_s, end_s, label,
// analyst, conflict, score, rank}.
nlohmann::json item_json(const store::AnnotationState& state);

// The items alone ({take, items[...]}), for a page to refresh after a decision or another
// analyst's.
nlohmann::json items_view(store::Catalog& catalog, const store::TakeRecord& take);

// An item's history, for a conflict to be shown with both changes: {key, changes[{version,
// base_version, conflict, analyst, action, time_s, end_s, label, at}]} (none yet: a proposal
// no one changed). Throws swh::Error (not_found) for a key that is not an item of the take.
nlohmann::json item_changes(store::Catalog& catalog, const store::TakeRecord& take,
                            const std::string& key);

}  // namespace swh::studio
