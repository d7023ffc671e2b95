// A take drawn for its analysts with OpenCV: panels stacked on one time axis.
#include "review/take_plot.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/file.hpp"
#include "prosody/gestures.hpp"
#include "swh/error.hpp"

namespace swh::review {
namespace {

// Colours (BGR), chosen to stay apart for the colour-blind (Okabe & Ito).
const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225), kPhraseShade(250, 240, 228);
const cv::Scalar kWave(120, 90, 60), kPitch(0, 94, 213), kIntensity(180, 180, 180);
const cv::Scalar kLeft(178, 114, 0), kRight(0, 159, 230), kTransition(115, 158, 0);
const cv::Scalar kPhaseColours[] = {{66, 228, 240}, {0, 94, 213}, {200, 200, 200}, {115, 158, 0}};

constexpr int kMargin = 70;  // left, for the panels' names and scales
constexpr double kFont = 0.45;

struct Panel {
  int top = 0, height = 0;
  int bottom() const { return top + height; }
};

class Canvas {
 public:
  Canvas(int width, int height, double from_s, double to_s)
      : image_(height, width, CV_8UC3, cv::Scalar(255, 255, 255)), from_s_(from_s), to_s_(to_s) {}

  int x(double t) const {
    const double share = (t - from_s_) / (to_s_ - from_s_);
    return kMargin + static_cast<int>(std::lround(share * (image_.cols - kMargin - 20)));
  }
  bool shown(double t) const { return t >= from_s_ && t <= to_s_; }
  cv::Mat& image() { return image_; }
  double from_s() const { return from_s_; }
  double to_s() const { return to_s_; }

  void text(const std::string& s, cv::Point at, const cv::Scalar& colour = kInk,
            double scale = kFont) {
    cv::putText(image_, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
  }
  int text_width(const std::string& s, double scale = kFont) const {
    int baseline = 0;
    return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
  }
  void frame(const Panel& p, const std::string& name) {
    cv::rectangle(image_, {kMargin, p.top}, {image_.cols - 20, p.bottom()}, kGrid, 1);
    text(name, {6, p.top + 14});
  }
  // A time span shaded across a panel.
  void shade(const Panel& p, double from, double to, const cv::Scalar& colour) {
    const int a = std::max(x(from), kMargin), b = std::min(x(to), image_.cols - 20);
    if (b > a) cv::rectangle(image_, {a, p.top + 1}, {b, p.bottom() - 1}, colour, cv::FILLED);
  }
  // A point proposal's mark, its state shown: hollow proposed, filled confirmed or moved,
  // crossed rejected.
  void mark(cv::Point at, int radius, const cv::Scalar& colour,
            std::optional<store::AnnotationAction> state) {
    const bool decided =
        state == store::AnnotationAction::confirmed || state == store::AnnotationAction::moved;
    cv::circle(image_, at, radius, colour, decided ? cv::FILLED : (radius > 6 ? 2 : 1),
               cv::LINE_AA);
    if (state == store::AnnotationAction::rejected) {
      cv::line(image_, at - cv::Point(radius, radius), at + cv::Point(radius, radius), kInk, 2);
      cv::line(image_, at - cv::Point(radius, -radius), at + cv::Point(radius, -radius), kInk, 2);
    }
  }

 private:
  cv::Mat image_;
  double from_s_, to_s_;
};

void draw_time_axis(Canvas& c, int y) {
  const double span = c.to_s() - c.from_s();
  const double step = span > 20 ? 5 : span > 8 ? 1 : span > 3 ? 0.5 : 0.1;
  for (double t = std::ceil(c.from_s() / step) * step; t <= c.to_s() + 1e-9; t += step) {
    cv::line(c.image(), {c.x(t), y}, {c.x(t), y + 5}, kInk, 1);
    char label[16];
    std::snprintf(label, sizeof label, step < 1 ? "%.1f" : "%.0f", t);
    c.text(label, {c.x(t) - c.text_width(label) / 2, y + 20});
  }
  c.text("s", {c.image().cols - 18, y + 20});
}

void draw_waveform(Canvas& c, const Panel& p, const TakeAnalysis& a) {
  for (const store::AlignedPhraseRecord& ph : a.phrases)
    c.shade(p, ph.start_s, ph.end_s, kPhraseShade);
  c.frame(p, "sound");
  const int mid = p.top + p.height / 2;
  float peak = 1e-6f;
  for (float s : a.speech) peak = std::max(peak, std::abs(s));
  // Each column shows the lowest and highest sample under it.
  for (int px = kMargin; px < c.image().cols - 20; ++px) {
    const double t0 =
        c.from_s() + (px - kMargin) * (c.to_s() - c.from_s()) / (c.image().cols - kMargin - 20);
    const double t1 = t0 + (c.to_s() - c.from_s()) / (c.image().cols - kMargin - 20);
    const auto i0 = static_cast<std::size_t>(std::max(0.0, t0 * a.sample_rate));
    const auto i1 =
        std::min(a.speech.size(), static_cast<std::size_t>(std::max(0.0, t1 * a.sample_rate)) + 1);
    if (i0 >= i1) continue;
    const auto [lo, hi] = std::minmax_element(a.speech.begin() + static_cast<std::ptrdiff_t>(i0),
                                              a.speech.begin() + static_cast<std::ptrdiff_t>(i1));
    const float half = static_cast<float>(p.height / 2 - 4);
    cv::line(c.image(), {px, mid - static_cast<int>(*hi / peak * half)},
             {px, mid - static_cast<int>(*lo / peak * half)}, kWave, 1);
  }
}

void draw_pitch(Canvas& c, const Panel& p, const TakeAnalysis& a,
                const std::vector<store::ProposalRecord>& proposals) {
  for (const store::AlignedPhraseRecord& ph : a.phrases)
    c.shade(p, ph.start_s, ph.end_s, kPhraseShade);
  c.frame(p, "f0, dB");
  // f0 on a log scale over the voiced range of the take; intensity over its own range.
  double low = 1e9, high = 0;
  for (const prosody::PitchFrame& f : a.pitch.frames) {
    if (f.f0_hz <= 0) continue;
    low = std::min(low, f.f0_hz);
    high = std::max(high, f.f0_hz);
  }
  if (high <= 0) {
    c.text("no voiced frame", {kMargin + 10, p.top + p.height / 2});
    return;
  }
  low *= 0.9;
  high *= 1.1;
  auto y_of_hz = [&](double hz) {
    return p.bottom() - static_cast<int>(std::log(hz / low) / std::log(high / low) * p.height);
  };
  double quiet = 1e9, loud = -1e9;
  for (const prosody::IntensityFrame& f : a.intensity.frames) {
    if (f.db < -100) continue;
    quiet = std::min(quiet, f.db);
    loud = std::max(loud, f.db);
  }
  auto y_of_db = [&](double db) {
    return p.bottom() - 4 -
           static_cast<int>((db - quiet) / std::max(1.0, loud - quiet) * (p.height - 8));
  };
  // Digital silence (no level at all) breaks the curve rather than being drawn at its floor.
  std::vector<cv::Point> curve;
  auto flush = [&] {
    if (curve.size() > 1) cv::polylines(c.image(), curve, false, kIntensity, 1, cv::LINE_AA);
    curve.clear();
  };
  for (const prosody::IntensityFrame& f : a.intensity.frames) {
    if (!c.shown(f.time_s)) continue;
    if (f.db < quiet) {
      flush();
    } else {
      curve.push_back({c.x(f.time_s), y_of_db(f.db)});
    }
  }
  flush();
  for (const prosody::PitchFrame& f : a.pitch.frames) {
    if (f.f0_hz > 0 && c.shown(f.time_s))
      cv::circle(c.image(), {c.x(f.time_s), y_of_hz(f.f0_hz)}, 2, kPitch, cv::FILLED);
  }
  char scale[32];
  std::snprintf(scale, sizeof scale, "%.0f Hz", high);
  c.text(scale, {6, p.top + 32}, kPitch);
  std::snprintf(scale, sizeof scale, "%.0f Hz", low);
  c.text(scale, {6, p.bottom() - 4}, kPitch);
  for (const store::ProposalRecord& r : proposals) {
    if (r.kind != store::AnnotationKind::pitch_accent || !c.shown(r.time_s)) continue;
    const nlohmann::json details = nlohmann::json::parse(r.details);
    const double hz = details.value("f0_hz", low);
    const cv::Point at(c.x(r.time_s), y_of_hz(std::clamp(hz, low, high)));
    c.mark(at, r.rank == 1 ? 8 : 5, kInk, r.state);
    if (details.value("first", false) || details.value("last", false)) {
      // A landmark: a tick under the mark, as the playback window's bound.
      cv::line(c.image(), at + cv::Point(0, 10), at + cv::Point(0, 22), kInk, 2);
    }
    if (r.rank == 1) {
      char label[16];
      std::snprintf(label, sizeof label, "%.2f", r.score);
      c.text(label, at + cv::Point(10, -6), kInk, 0.4);
    }
  }
}

// One row of labelled intervals (words or phrases).
template <typename Record>
void draw_tier(Canvas& c, const Panel& p, const std::string& name, const std::vector<Record>& items,
               const auto& label_of) {
  c.frame(p, name);
  for (const Record& r : items) {
    if (r.end_s < c.from_s() || r.start_s > c.to_s()) continue;
    const int a = c.x(std::max(r.start_s, c.from_s())), b = c.x(std::min(r.end_s, c.to_s()));
    cv::rectangle(c.image(), {a, p.top + 3}, {b, p.bottom() - 3}, kInk, 1);
    std::string label = label_of(r);
    // Long labels are cut to their box.
    while (!label.empty() && c.text_width(label) > b - a - 4) label.pop_back();
    c.text(label, {a + 3, p.top + p.height / 2 + 5});
  }
}

void draw_effort(Canvas& c, const Panel& p, const TakeAnalysis& a,
                 const std::vector<store::ProposalRecord>& proposals) {
  c.frame(p, "effort");
  if (!a.effort) {
    c.text(a.notes.empty() ? "no motion" : a.notes.back(), {kMargin + 10, p.top + p.height / 2});
    return;
  }
  // Each hand in its own half: phases as bands behind, energy as a curve, strokes and
  // transitions as marks.
  for (std::size_t h = 0; h < a.effort->hands.size(); ++h) {
    const prosody::HandEffort& hand = a.effort->hands[h];
    const bool left = hand.side == prosody::Side::left;
    const std::string side(prosody::kSideNames[hand.side]);
    const Panel half{p.top + (left ? 0 : p.height / 2), p.height / 2};
    for (const store::ProposalRecord& r : proposals) {
      if (r.kind != store::AnnotationKind::phase || r.side != side) continue;
      for (std::size_t k = 0; k < 4; ++k) {
        if (r.label == prosody::kGesturePhaseNames[k])
          c.shade(half, r.time_s, r.end_s,
                  kPhaseColours[k] * 0.35 + cv::Scalar(255, 255, 255) * 0.65);
      }
    }
    // Scaled to the span shown: a take's big movement elsewhere must not flatten this one.
    double most = 1e-9;
    for (std::size_t f = 0; f < hand.energy.size(); ++f) {
      if (c.shown(a.frame_time(f))) most = std::max(most, hand.energy[f]);
    }
    std::vector<cv::Point> curve;
    for (std::size_t f = 0; f < hand.energy.size(); ++f) {
      const double t = a.frame_time(f);
      if (!c.shown(t)) continue;
      curve.push_back({c.x(t), half.bottom() - 3 -
                                   static_cast<int>(hand.energy[f] / most * (half.height - 6))});
    }
    const cv::Scalar colour = left ? kLeft : kRight;
    if (curve.size() > 1) cv::polylines(c.image(), curve, false, colour, 2, cv::LINE_AA);
    c.text(side, {6, half.top + 30}, colour);
    for (const store::ProposalRecord& r : proposals) {
      if (r.side != side || !c.shown(r.time_s)) continue;
      if (r.kind == store::AnnotationKind::stroke) {
        cv::line(c.image(), {c.x(r.time_s), half.top + 2}, {c.x(r.time_s), half.bottom() - 2},
                 colour, 1);
        c.mark({c.x(r.time_s), half.top + 10}, 6, colour, r.state);
      } else if (r.kind == store::AnnotationKind::transition) {
        const cv::Point at(c.x(r.time_s), half.bottom() - 8);
        const std::vector<cv::Point> diamond = {at + cv::Point(0, -6), at + cv::Point(6, 0),
                                                at + cv::Point(0, 6), at + cv::Point(-6, 0)};
        cv::polylines(c.image(), diamond, true, kTransition, 2, cv::LINE_AA);
      }
    }
  }
}

void draw_legend(Canvas& c, int y) {
  int x = kMargin;
  auto item = [&](const std::string& label, const cv::Scalar& colour, bool band) {
    if (band) {
      cv::rectangle(c.image(), {x, y - 10}, {x + 18, y + 2},
                    colour * 0.35 + cv::Scalar(255, 255, 255) * 0.65, cv::FILLED);
    } else {
      cv::circle(c.image(), {x + 8, y - 4}, 5, colour, 2, cv::LINE_AA);
    }
    c.text(label, {x + 24, y});
    x += 34 + c.text_width(label);
  };
  item("accent candidate (large: best of its phrase; tick: landmark)", kInk, false);
  item("stroke", kLeft, false);
  item("transition", kTransition, false);
  for (std::size_t k = 0; k < 4; ++k)
    item(std::string(prosody::kGesturePhaseNames[k]), kPhaseColours[k], true);
  c.text("hollow: proposed, filled: confirmed, crossed: rejected", {x, y});
}

}  // namespace

std::vector<std::uint8_t> take_plot_png(const TakeAnalysis& a,
                                        const std::vector<store::ProposalRecord>& proposals,
                                        const PlotOptions& options) {
  const double duration = static_cast<double>(a.speech.size()) / std::max(1, a.sample_rate);
  const double to = options.to_s > 0 ? options.to_s : duration;
  if (options.width < 400) {
    throw Error(Errc::invalid_argument, "a plot needs at least 400 pixels across", {},
                "give --width 400 or more");
  }
  if (options.from_s < 0 || to <= options.from_s || options.from_s >= duration) {
    char span[96];
    std::snprintf(span, sizeof span, "the span %.3f–%.3f s is not within the take (0–%.3f s)",
                  options.from_s, to, duration);
    throw Error(Errc::invalid_argument, span, ErrorPosition::of(a.take.name),
                "give --from and --to within the take");
  }
  const Panel title{0, 40}, wave{title.bottom(), 120}, pitch{wave.bottom() + 6, 220},
      words{pitch.bottom() + 6, 34}, phrases{words.bottom() + 2, 34},
      effort{phrases.bottom() + 6, 200};
  const int axis = effort.bottom() + 4;
  Canvas c(options.width, axis + 60, options.from_s, to);
  std::string heading = options.title;
  if (heading.empty()) {
    heading = a.take.name + (a.alignment ? "   \"" + a.alignment->text + "\"" : "");
  }
  c.text(heading, {kMargin, 26}, kInk, 0.6);
  draw_waveform(c, wave, a);
  draw_pitch(c, pitch, a, proposals);
  draw_tier(c, words, "words", a.words,
            [](const store::AlignedWordRecord& w) { return w.display; });
  draw_tier(c, phrases, "phrases", a.phrases,
            [](const store::AlignedPhraseRecord& p) { return p.text; });
  draw_effort(c, effort, a, proposals);
  draw_time_axis(c, axis);
  draw_legend(c, axis + 48);
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", c.image(), png)) {
    throw Error(Errc::unsupported, "OpenCV could not encode the plot as PNG", {},
                "install OpenCV with PNG support (scripts/bootstrap does)");
  }
  return png;
}

void write_take_plot(const TakeAnalysis& analysis,
                     const std::vector<store::ProposalRecord>& proposals, const std::string& path,
                     const PlotOptions& options) {
  const std::vector<std::uint8_t> png = take_plot_png(analysis, proposals, options);
  write_file(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace swh::review
