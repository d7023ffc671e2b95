// A night's report as JSON, and the comparison of two nights.
#include "nightly/night_report.hpp"

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "swh/error.hpp"

namespace swh::nightly {
namespace {

std::string figure(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// What is in `a` and not in `b` (both sorted).
std::vector<std::string> missing_from(const std::vector<std::string>& a,
                                      const std::vector<std::string>& b) {
  std::vector<std::string> out;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

std::string listed(const std::vector<std::string>& items, std::size_t at_most = 5) {
  std::string out;
  for (std::size_t i = 0; i < items.size() && i < at_most; ++i) out += (i ? ", " : "") + items[i];
  if (items.size() > at_most) out += " and " + std::to_string(items.size() - at_most) + " more";
  return out;
}

}  // namespace

void to_json(nlohmann::json& json, const NightReport& r) {
  nlohmann::json utterances = nlohmann::json::array(), strategies = nlohmann::json::array();
  for (const UtteranceFigures& u : r.utterances)
    utterances.push_back({{"session", u.session},
                          {"take", u.take},
                          {"joint_error_m", u.joint_error_m},
                          {"spectral_distance_db", u.spectral_distance_db},
                          {"stroke_offset_s", u.stroke_offset_s},
                          {"worst_phrase", u.worst_phrase},
                          {"note", u.note}});
  for (const StrategyFigures& s : r.strategies)
    strategies.push_back({{"strategy", s.strategy},
                          {"plans", s.plans},
                          {"failed", s.failed},
                          {"median_total", s.median_total},
                          {"worst_total", s.worst_total}});
  json = {{"night", r.night},
          {"verdict", r.verdict},
          {"database", r.database},
          {"file", r.file},
          {"compared_with", r.compared_with},
          {"failures", r.failures},
          {"sound_units", r.sound_units},
          {"motion_units", r.motion_units},
          {"edges", r.edges},
          {"units", r.units},
          {"units_added", r.units_added},
          {"units_lost", r.units_lost},
          {"edges_without_sound", r.edges_without_sound},
          {"edges_without_motion", r.edges_without_motion},
          {"edges_newly_uncovered", r.edges_newly_uncovered},
          {"utterances", utterances},
          {"strategies", strategies},
          {"build_s", r.build_s},
          {"validate_s", r.validate_s},
          {"synthesis_s", r.synthesis_s}};
}

void from_json(const nlohmann::json& json, NightReport& r) {
  try {
    r.night = json.at("night").get<std::string>();
    r.verdict = json.at("verdict").get<std::string>();
    r.database = json.at("database").get<std::string>();
    r.file = json.at("file").get<std::string>();
    r.compared_with = json.at("compared_with").get<std::string>();
    r.failures = json.at("failures").get<std::vector<std::string>>();
    r.sound_units = json.at("sound_units").get<std::size_t>();
    r.motion_units = json.at("motion_units").get<std::size_t>();
    r.edges = json.at("edges").get<std::size_t>();
    r.units = json.at("units").get<std::vector<std::string>>();
    r.units_added = json.at("units_added").get<std::vector<std::string>>();
    r.units_lost = json.at("units_lost").get<std::vector<std::string>>();
    r.edges_without_sound = json.at("edges_without_sound").get<std::vector<std::string>>();
    r.edges_without_motion = json.at("edges_without_motion").get<std::vector<std::string>>();
    r.edges_newly_uncovered = json.at("edges_newly_uncovered").get<std::vector<std::string>>();
    r.utterances.clear();
    for (const nlohmann::json& u : json.at("utterances"))
      r.utterances.push_back(
          {u.at("session").get<std::string>(), u.at("take").get<std::string>(),
           u.at("joint_error_m").get<double>(), u.at("spectral_distance_db").get<double>(),
           u.at("stroke_offset_s").get<double>(), u.at("worst_phrase").get<std::string>(),
           u.at("note").get<std::string>()});
    r.strategies.clear();
    for (const nlohmann::json& s : json.at("strategies"))
      r.strategies.push_back({s.at("strategy").get<std::string>(), s.at("plans").get<std::size_t>(),
                              s.at("failed").get<std::size_t>(), s.at("median_total").get<double>(),
                              s.at("worst_total").get<double>()});
    r.build_s = json.at("build_s").get<double>();
    r.validate_s = json.at("validate_s").get<double>();
    r.synthesis_s = json.at("synthesis_s").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(Errc::format_error, std::string("not a night's report: ") + e.what(), {},
                "the reports folder holds what `swh nightly` wrote; move other files out");
  }
}

std::vector<std::string> compare_nights(NightReport& tonight, const NightReport& last,
                                        const NightlyThresholds& t) {
  std::vector<std::string> failures;
  tonight.units_added = missing_from(tonight.units, last.units);
  tonight.units_lost = missing_from(last.units, tonight.units);
  if (tonight.units_lost.size() > t.units_lost)
    failures.push_back(std::to_string(tonight.units_lost.size()) + " units lost since " +
                       last.night + " (at most " + std::to_string(t.units_lost) +
                       "): " + listed(tonight.units_lost));
  tonight.edges_newly_uncovered.clear();
  for (const std::string& e : missing_from(tonight.edges_without_sound, last.edges_without_sound))
    tonight.edges_newly_uncovered.push_back(e + " without sound");
  for (const std::string& e : missing_from(tonight.edges_without_motion, last.edges_without_motion))
    tonight.edges_newly_uncovered.push_back(e + " without motion");
  if (tonight.edges_newly_uncovered.size() > t.edges_newly_uncovered)
    failures.push_back(std::to_string(tonight.edges_newly_uncovered.size()) +
                       " edges newly without units (at most " +
                       std::to_string(t.edges_newly_uncovered) +
                       "): " + listed(tonight.edges_newly_uncovered));

  std::map<std::pair<std::string, std::string>, const UtteranceFigures*> before;
  for (const UtteranceFigures& u : last.utterances) before[{u.session, u.take}] = &u;
  for (const UtteranceFigures& now : tonight.utterances) {
    const auto found = before.find({now.session, now.take});
    if (found == before.end() || !found->second->note.empty()) continue;  // new, or not checked
    const UtteranceFigures& was = *found->second;
    const std::string who = now.session + "/" + now.take;
    if (!now.note.empty()) {
      failures.push_back(who + " is no longer resynthesised: " + now.note);
      continue;
    }
    const double joint_mm = 1000 * (now.joint_error_m - was.joint_error_m);
    if (joint_mm > t.joint_error_increase_mm)
      failures.push_back(who + ": joint error " + figure("%.1f", 1000 * now.joint_error_m) +
                         " mm, last night " + figure("%.1f", 1000 * was.joint_error_m) + " mm (+" +
                         figure("%.1f", joint_mm) + " mm, at most +" +
                         figure("%.1f", t.joint_error_increase_mm) + ")");
    const double spectral_db = now.spectral_distance_db - was.spectral_distance_db;
    if (spectral_db > t.spectral_distance_increase_db)
      failures.push_back(who + ": spectral distance " + figure("%.2f", now.spectral_distance_db) +
                         " dB, last night " + figure("%.2f", was.spectral_distance_db) + " dB (+" +
                         figure("%.2f", spectral_db) + " dB, at most +" +
                         figure("%.2f", t.spectral_distance_increase_db) + ")");
    const double stroke_ms = 1000 * (now.stroke_offset_s - was.stroke_offset_s);
    if (stroke_ms > t.stroke_offset_increase_ms)
      failures.push_back(
          who + " phrase \"" + now.worst_phrase + "\": stroke " +
          figure("%.0f", 1000 * now.stroke_offset_s) + " ms from its pitch peak, last night " +
          figure("%.0f", 1000 * was.stroke_offset_s) + " ms (+" + figure("%.0f", stroke_ms) +
          " ms, at most +" + figure("%.0f", t.stroke_offset_increase_ms) + ")");
  }
  for (const UtteranceFigures& was : last.utterances) {
    const bool still = std::any_of(
        tonight.utterances.begin(), tonight.utterances.end(),
        [&](const UtteranceFigures& u) { return u.session == was.session && u.take == was.take; });
    if (!still && was.note.empty())
      failures.push_back(was.session + "/" + was.take + " is no longer in the database");
  }

  for (const StrategyFigures& now : tonight.strategies) {
    for (const StrategyFigures& was : last.strategies) {
      if (was.strategy != now.strategy) continue;
      const auto worse = [&](const char* what, double a, double b, double limit) {
        if (b > 0 && (a - b) / b > limit)
          failures.push_back(now.strategy + ": " + what + " cost " + figure("%.3f", a) +
                             ", last night " + figure("%.3f", b) + " (+" +
                             figure("%.0f", 100 * (a - b) / b) + "%, at most +" +
                             figure("%.0f", 100 * limit) + "%)");
      };
      worse("median", now.median_total, was.median_total, t.cost_median_increase);
      worse("worst", now.worst_total, was.worst_total, t.cost_worst_increase);
      if (now.failed > was.failed)
        failures.push_back(now.strategy + ": " + std::to_string(now.failed) +
                           " contexts without an utterance, last night " +
                           std::to_string(was.failed));
    }
  }
  return failures;
}

}  // namespace swh::nightly
