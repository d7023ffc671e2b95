// The utterance viewer: each synthesized utterance's skeleton in 3D (three.js and its
// BVHLoader), its audio in sync, and beneath them its timeline — phrases, words, the chosen
// units, pitch peaks and gesture strokes — with a cursor that follows the audio.
//
// The page (made by make-index.mjs) carries every utterance as data, so that it works opened
// from file:// as well as served by `swh serve`: window.SWH_UTTERANCES = [{name, audio, video,
// bvh, timeline}], where `audio` is the WAV's path relative to the page, `video` its preview MP4's
// (or null) and `bvh` the motion's text.
import { SkeletonView } from "./skeleton_view.js";

const TRACKS = ["phrases", "words", "units", "peaks"];
const TRACK_HEIGHT = 26;
const COLOURS = {
  phrase: "#3b6ea5",
  word: "#8aa9c9",
  sound: "#5b8c5a",
  motion: "#a0522d",
  peak: "#d62728",
  stroke: "#1f1f1f",
  cursor: "#e6194b",
};

function contextSummary(timeline) {
  const context = timeline.context || {};
  return Object.entries(context)
    .map(([k, v]) => (v === true ? k : `${k}=${v}`))
    .join(", ");
}

class TimelineView {
  constructor(canvas) {
    this.canvas = canvas;
    this.timeline = null;
  }

  show(timeline) {
    this.timeline = timeline;
  }

  x(t) {
    return 90 + (t / this.timeline.duration_s) * (this.canvas.width - 100);
  }

  time(x) {
    return Math.min(Math.max(0, ((x - 90) / (this.canvas.width - 100)) * this.timeline.duration_s),
                    this.timeline.duration_s);
  }

  render(time) {
    const c = this.canvas;
    const w = c.clientWidth;
    const h = TRACK_HEIGHT * TRACKS.length + 30;
    if (c.width !== w || c.height !== h) {
      c.width = w;
      c.height = h;
    }
    const g = c.getContext("2d");
    g.fillStyle = "#ffffff";
    g.fillRect(0, 0, c.width, c.height);
    if (!this.timeline) return;
    g.font = "12px sans-serif";
    g.textBaseline = "middle";
    TRACKS.forEach((name, i) => {
      g.fillStyle = "#555555";
      g.fillText(name, 8, 14 + i * TRACK_HEIGHT);
    });
    const bar = (track, from, to, colour, label) => {
      const y = 3 + track * TRACK_HEIGHT;
      g.fillStyle = colour;
      g.fillRect(this.x(from), y, Math.max(1, this.x(to) - this.x(from)), TRACK_HEIGHT - 6);
      g.save();
      g.beginPath();
      g.rect(this.x(from), y, this.x(to) - this.x(from), TRACK_HEIGHT - 6);
      g.clip();
      g.fillStyle = "#ffffff";
      g.fillText(label, this.x(from) + 3, y + (TRACK_HEIGHT - 6) / 2);
      g.restore();
    };
    const tick = (track, t, colour, tall) => {
      g.fillStyle = colour;
      g.fillRect(this.x(t) - 1, 2 + track * TRACK_HEIGHT, 3, tall ? TRACK_HEIGHT - 4 : 10);
    };
    for (const p of this.timeline.phrases) {
      bar(0, p.start_s, p.end_s, COLOURS.phrase, p.text);
      for (const word of p.words) bar(1, word.start_s, word.end_s, COLOURS.word, word.text);
      const mid = (p.start_s + p.end_s) / 2;
      bar(2, p.start_s, mid, COLOURS.sound, `sound ${p.sound.take}/${p.sound.phrase}`);
      bar(2, mid, p.end_s, COLOURS.motion, `motion ${p.motion.take}/${p.motion.phrase}`);
      for (const peak of p.pitch_peaks_s) tick(3, peak, COLOURS.peak, true);
      if (p.gesture && p.gesture.stroke !== undefined) tick(3, p.gesture.stroke, COLOURS.stroke, false);
    }
    // Seconds along the bottom.
    g.fillStyle = "#777777";
    for (let s = 0; s <= this.timeline.duration_s; s += 0.5) {
      g.fillRect(this.x(s), TRACK_HEIGHT * TRACKS.length + 2, 1, 5);
      if (Number.isInteger(s)) g.fillText(`${s} s`, this.x(s) + 2, TRACK_HEIGHT * TRACKS.length + 18);
    }
    g.fillStyle = COLOURS.cursor;
    g.fillRect(this.x(time) - 1, 0, 3, c.height);
  }
}

function start() {
  const utterances = window.SWH_UTTERANCES || [];
  const list = document.getElementById("utterances");
  const audio = document.getElementById("audio");
  const play = document.getElementById("play");
  const title = document.getElementById("title");
  const clock = document.getElementById("clock");
  let skeleton;
  try {
    skeleton = new SkeletonView(document.getElementById("skeleton"));
  } catch (e) {
    document.getElementById("skeleton-error").textContent =
      `this browser cannot draw the skeleton (WebGL): ${e.message}`;
  }
  const timeline = new TimelineView(document.getElementById("timeline"));
  let current = null;

  const select = (index) => {
    current = utterances[index];
    [...list.children].forEach((li, i) => li.classList.toggle("chosen", i === index));
    audio.src = current.audio;
    if (skeleton) skeleton.show(current.bvh);
    timeline.show(current.timeline);
    const t = current.timeline;
    title.textContent = `${current.name}: ${t.phrases.map((p) => p.text).join(" / ")}`;
  };

  utterances.forEach((u, i) => {
    const li = document.createElement("li");
    const t = u.timeline;
    li.innerHTML = `<b></b><br><span class="context"></span><br>
      <span class="cost"></span>`;
    if (u.video) {
      const a = document.createElement("a");
      a.className = "video";
      a.href = u.video;
      a.textContent = "preview video";
      a.addEventListener("click", (e) => e.stopPropagation());
      li.append(document.createElement("br"), a);
    }
    li.querySelector("b").textContent = u.name;
    li.querySelector(".context").textContent = contextSummary(t);
    li.querySelector(".cost").textContent =
      `${t.strategy ?? "?"}, total cost ${(t.total_cost ?? 0).toFixed(3)}, ${(t.duration_s ?? 0).toFixed(2)} s`;
    li.addEventListener("click", () => select(i));
    list.appendChild(li);
  });

  play.addEventListener("click", () => {
    if (audio.paused) audio.play();
    else audio.pause();
  });
  audio.addEventListener("play", () => (play.textContent = "pause"));
  audio.addEventListener("pause", () => (play.textContent = "play"));
  document.getElementById("timeline").addEventListener("click", (e) => {
    if (!current) return;
    const rect = e.target.getBoundingClientRect();
    audio.currentTime = timeline.time(e.clientX - rect.left);
  });

  const frame = () => {
    requestAnimationFrame(frame);  // first, so that one bad frame does not stop the page
    const t = audio.currentTime || 0;
    clock.textContent = `${t.toFixed(2)} s`;
    if (skeleton && current) skeleton.render(t);
    timeline.render(t);
  };
  if (utterances.length > 0) select(0);
  else title.textContent = "no utterances in this folder: run `make demo` or `swh synth --out`";
  requestAnimationFrame(frame);
}

window.addEventListener("DOMContentLoaded", start);
