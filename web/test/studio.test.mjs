// The analysts' review page in headless Chromium (Debian's, driven by playwright-core), against
// a running `swh studio`: an analyst reviews a take with the keyboard alone — names themself,
// confirms or moves every accent (every other one moved 10 ms later with the arrows), rejects
// the first stroke and confirms the rest, sets two phrases' gesture classes, undoes the last
// decision — and the page has stored every decision when it says so. It prints, as JSON on its
// last line, the decisions it made in order ({key, action, time_s}) and what it measured: the
// first paint of the take, the page's bytes, the time from a key to the stored change. Before
// the review it checks the media beside the tiers: the spectrogram drawn, the camcorder's video
// at the cursor's time (by its placement), the skeleton drawn and moving with the cursor. With
// SWH_SCREENSHOTS=FOLDER it leaves studio-review.png there.
//
// With CATALOG (the store's catalog.sqlite), it then reads the catalog's changes (sqlite3) and
// checks that they are exactly those decisions, in that order, under the analyst's name.
//
//   node web/test/studio.test.mjs http://127.0.0.1:PORT/take/L001_T01 ANALYST [CATALOG]
import { execFileSync } from "node:child_process";
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { chromium } from "playwright-core";
import { checks, chromiumOptions } from "./headless.mjs";

const [url, analyst, catalog] = process.argv.slice(2);
if (!url || !analyst) {
  console.error("usage: node web/test/studio.test.mjs TAKE_URL ANALYST");
  process.exit(2);
}
const { failures, check } = checks();

const profile = mkdtempSync(join(tmpdir(), "swh-studio-profile-"));
const browser = await chromium.launchPersistentContext(profile, {
  ...chromiumOptions,
  viewport: { width: 1400, height: 800 },
});
const made = [];
let measured = {};
try {
  const page = browser.pages()[0] || (await browser.newPage());
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  page.on("console", (m) => m.type() === "error" && errors.push(m.text()));
  const started = Date.now();
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready === "yes");
  const firstPaint = Date.now() - started;

  // The spectrogram, from the sound the page decoded: its row neither blank nor black.
  await page.waitForFunction(() => window.swhReview.samples !== null, null, { timeout: 60000 });
  const dark = await page.evaluate(() => {
    const review = window.swhReview;
    const canvas = document.getElementById("timeline");
    const data = canvas.getContext("2d")
      .getImageData(72, review.rowTop("spectrum") + 2, canvas.width - 72, 86).data;
    let count = 0;
    for (let i = 0; i < data.length; i += 4) if (data[i] < 160) ++count;
    return count / (data.length / 4);
  });
  check(dark > 0.02 && dark < 0.9, `the spectrogram is drawn (${(100 * dark).toFixed(0)}% of it dark)`);

  // The video at the cursor's time on the take's clock, showing a picture.
  const placement = await page.evaluate(() => window.swhReview.take.media.video || null);
  check(placement !== null, "the take's video is placed");
  if (placement) {
    await page.waitForFunction(() => document.getElementById("video").readyState >= 2, null,
                               { timeout: 120000 });
    for (const share of [0.3, 0.7]) {
      const shown = await page.evaluate(async (share) => {
        const review = window.swhReview;
        review.cursor = review.take.duration_s * share;
        review.draw();
        const video = document.getElementById("video");
        await new Promise((done) => setTimeout(done, 400));
        const p = review.take.media.video;
        const canvas = document.createElement("canvas");
        canvas.width = 64;
        canvas.height = 48;
        const g = canvas.getContext("2d");
        g.drawImage(video, 0, 0, 64, 48);
        const pixels = g.getImageData(0, 0, 64, 48).data;
        let low = 255, high = 0;
        for (let i = 0; i < pixels.length; i += 4) {
          low = Math.min(low, pixels[i + 1]);
          high = Math.max(high, pixels[i + 1]);
        }
        return { at: video.currentTime, expected: (review.cursor - p.offset_s) * (1 + p.drift),
                 contrast: high - low };
      }, share);
      check(Math.abs(shown.at - shown.expected) < 0.03,
            `the video at ${shown.at.toFixed(3)} s for the cursor's ${shown.expected.toFixed(3)} s`);
      check(shown.contrast > 40, `the video shows a picture (contrast ${shown.contrast})`);
    }
  }

  // The skeleton, drawn, in another pose at another time.
  const poses = await page.evaluate(async () => {
    const review = window.swhReview;
    for (let i = 0; i < 200 && !review.media?.loaded; ++i) await new Promise((d) => setTimeout(d, 50));
    if (!review.media?.loaded) return null;
    const drawn = [];
    for (const share of [0.2, 0.6]) {
      review.cursor = review.take.duration_s * share;
      await new Promise((done) => setTimeout(done, 200));
      drawn.push(document.getElementById("skeleton").toDataURL());
    }
    // The skeleton's WebGL canvas keeps its drawing (preserveDrawingBuffer): read through a 2D one.
    const view = document.getElementById("skeleton");
    const canvas = document.createElement("canvas");
    canvas.width = view.width;
    canvas.height = view.height;
    const g = canvas.getContext("2d");
    g.drawImage(view, 0, 0);
    const pixels = g.getImageData(0, 0, canvas.width, canvas.height).data;
    let limb = 0;
    for (let i = 0; i < pixels.length; i += 4)
      if (pixels[i + 2] > pixels[i] + 40) ++limb;  // the body's blue against the grey floor
    return { moved: drawn[0] !== drawn[1], limb: limb / (pixels.length / 4) };
  });
  check(poses !== null, "the skeleton is loaded");
  if (poses) {
    check(poses.limb > 0.002, `the skeleton is drawn (${(100 * poses.limb).toFixed(1)}% of its view)`);
    check(poses.moved, "the skeleton moves with the cursor");
  }

  await page.fill("#analyst", analyst);
  await page.press("#analyst", "Enter");
  await page.locator("#timeline").click({ position: { x: 5, y: 5 } });

  const reviewable = await page.evaluate(() =>
    window.swhReview.reviewable().map((i) => ({ key: i.key, kind: i.kind, time_s: i.time_s })));
  check(reviewable.length >= 3, `${reviewable.length} proposals to review`);
  const latencies = [];
  let accents = 0, strokes = 0;
  for (const item of reviewable) {
    const selected = await page.evaluate(() => window.swhReview.current().key);
    check(selected === item.key, `${item.key} is selected in turn`);
    let action = "confirmed", time = item.time_s;
    if (item.kind === "pitch_accent" && accents++ % 2 === 1) {
      await page.keyboard.press("ArrowRight");
      await page.keyboard.press("ArrowRight");
      action = "moved";
      time = item.time_s + 0.010;
    }
    const key = item.kind === "stroke" && strokes++ === 0 ? "x" : "Enter";
    if (key === "x") action = "rejected";
    const pressed = Date.now();
    await page.keyboard.press(key);
    await page.waitForFunction(() => window.swhReview.queue.pending.length === 0);
    latencies.push(Date.now() - pressed);
    made.push({ key: item.key, action, time_s: time });
  }
  // Classes: the first proposal's phrase descriptive, the last's expressive.
  await page.evaluate(() => window.swhReview.select(0));
  await page.keyboard.press("d");
  await page.waitForFunction(() => window.swhReview.queue.pending.length === 0);
  await page.evaluate(() => window.swhReview.select(window.swhReview.reviewable().length - 1));
  await page.keyboard.press("e");
  await page.waitForFunction(() => window.swhReview.queue.pending.length === 0);
  const phrases = await page.evaluate(() => {
    const all = window.swhReview.reviewable();
    return [all[0].phrase, all[all.length - 1].phrase];
  });
  made.push({ kind: "gesture_class", phrase: phrases[0], action: "classified", label: "descriptive" });
  made.push({ kind: "gesture_class", phrase: phrases[1], action: "classified", label: "expressive" });
  // Undo: the last class taken back.
  await page.keyboard.press("u");
  await page.waitForFunction(() => window.swhReview.queue.pending.length === 0);
  // Undone, a class given to a phrase that had none is removed (rejected); one given over
  // another is back to that one.
  made.push(phrases[0] === phrases[1]
    ? { kind: "gesture_class", phrase: phrases[1], action: "classified", label: "descriptive" }
    : { kind: "gesture_class", phrase: phrases[1], action: "rejected" });
  const status = await page.locator("#status").textContent();
  check(!status.startsWith("refused"), `no decision was refused (${status})`);
  check(errors.length === 0, `no page errors${errors.length ? ": " + errors.join("; ") : ""}`);

  const bytes = await page.evaluate(() =>
    performance.getEntriesByType("navigation").concat(performance.getEntriesByType("resource"))
      .reduce((sum, e) => sum + (e.transferSize || e.encodedBodySize || 0), 0));
  latencies.sort((a, b) => a - b);
  measured = {
    first_paint_ms: firstPaint,
    page_bytes: bytes,
    key_to_stored_ms_median: latencies[Math.floor(latencies.length / 2)],
    key_to_stored_ms_max: latencies[latencies.length - 1],
  };
  if (process.env.SWH_SCREENSHOTS) {
    await page.evaluate(() => window.swhReview.select(1));
    await page.screenshot({ path: join(process.env.SWH_SCREENSHOTS, "studio-review.png") });
  }
} finally {
  await browser.close();
  rmSync(profile, { recursive: true, force: true });
}
if (catalog) {
  const rows = JSON.parse(execFileSync("sqlite3", ["-json", catalog,
    "SELECT i.proposal_id AS proposal, i.kind, i.phrase, c.action, c.time_s, c.label, c.analyst " +
    "FROM annotation_changes c JOIN annotation_items i ON i.id = c.item_id ORDER BY c.id"]).toString() || "[]");
  check(rows.length === made.length, `the catalog holds ${rows.length} changes for the ${made.length} decisions`);
  made.forEach((m, i) => {
    const row = rows[i] || {};
    const same = row.analyst === analyst && row.action === m.action &&
      (m.key ? `p${row.proposal}` === m.key && Math.abs(row.time_s - m.time_s) < 1e-6
             : row.kind === m.kind && row.phrase === m.phrase && (m.label === undefined || row.label === m.label));
    check(same, `change ${i + 1} is ${JSON.stringify(m)}: ${JSON.stringify(row)}`);
  });
}
console.log(JSON.stringify({ made, measured, failures }));
process.exit(failures.length ? 1 : 0);
