// End-to-end test of the utterance viewer in headless Chromium (Debian's, driven by
// playwright-core) with a fresh profile: the page made for FOLDER opens from file:// — and, with
// --url, from `swh serve` — plays its first utterance, and the pixels say that the skeleton
// moves and the timeline's cursor advances. With --screenshot PATH it saves the page as it
// plays (the README's picture).
//
//   node web/test/viewer.test.mjs FOLDER [--utterances N] [--url http://127.0.0.1:PORT/]
//                                       [--screenshot PATH]
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";
import { chromium } from "playwright-core";

const args = process.argv.slice(2);
const option = (name) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : undefined;
};
const folder = args[0];
if (!folder) {
  console.error("usage: node web/test/viewer.test.mjs FOLDER [--url URL] [--screenshot PATH]");
  process.exit(2);
}
const url = option("--url") || pathToFileURL(resolve(folder, "index.html")).href;
const failures = [];
const check = (ok, what) => {
  console.log(`${ok ? "ok" : "FAILED"}: ${what}`);
  if (!ok) failures.push(what);
};

const profile = mkdtempSync(join(tmpdir(), "swh-viewer-profile-"));
const browser = await chromium.launchPersistentContext(profile, {
  executablePath: "/usr/bin/chromium",
  headless: true,
  viewport: { width: 1200, height: 720 },
  args: [
    "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
    "--autoplay-policy=no-user-gesture-required",
  ],
});
try {
  const page = browser.pages()[0] || (await browser.newPage());
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  page.on("console", (m) => m.type() === "error" && errors.push(m.text()));
  await page.goto(url);
  await page.waitForFunction(() => document.querySelectorAll("#utterances li").length > 0);
  const count = await page.locator("#utterances li").count();
  const expected = option("--utterances");
  check(!expected || count === Number(expected), `${count} utterances listed`);
  const videos = await page.locator("#utterances a.video").count();
  check(videos === count, `each links its preview video (${videos})`);
  const webgl = await page.locator("#skeleton-error").textContent();
  check(webgl === "", `the skeleton is drawn with WebGL${webgl ? ": " + webgl : ""}`);
  await page.waitForFunction(() => document.getElementById("audio").readyState >= 2);
  const duration = await page.evaluate(() => document.getElementById("audio").duration);
  check(duration > 0.5, `the utterance's audio loads (${duration.toFixed(2)} s)`);

  // Pixels of the skeleton's canvas and of the timeline, from a screenshot decoded and kept in
  // the page (window.viewerTestShots): only the counts come back, as the pixels themselves took
  // seconds to pass to node.
  let shots = 0;
  const grab = async (selector) => {
    const box = await page.locator(selector).boundingBox();
    const png = await page.screenshot({ clip: box });
    const name = `shot${++shots}`;
    await page.evaluate(async ([name, data]) => {
      const img = new Image();
      img.src = `data:image/png;base64,${data}`;
      await img.decode();
      const c = document.createElement("canvas");
      c.width = img.width;
      c.height = img.height;
      const g = c.getContext("2d");
      g.drawImage(img, 0, 0);
      window.viewerTestShots = window.viewerTestShots || {};
      window.viewerTestShots[name] = g.getImageData(0, 0, c.width, c.height);
    }, [name, png.toString("base64")]);
    return name;
  };
  // The cursor's column: where the timeline's bottom row (below the tracks, under the seconds)
  // has the cursor's red.
  const cursorColumn = (shot) => page.evaluate((shot) => {
    const { width, height, data } = window.viewerTestShots[shot];
    const row = (height - 3) * width * 4;
    for (let x = 0; x < width; ++x) {
      const [r, g, b] = data.slice(row + x * 4, row + x * 4 + 3);
      if (r > 200 && g < 60 && b > 50 && b < 110) return x;
    }
    return -1;
  }, shot);
  // Pixels that differ between two shots, or (without a second) from the canvas's background.
  const changed = (a, b) => page.evaluate(([a, b]) => {
    const first = window.viewerTestShots[a].data;
    const background = [0xf4, 0xf4, 0xf0];
    const second = b ? window.viewerTestShots[b].data : first.map((v, i) => (i % 4 === 3 ? v : background[i % 4]));
    let n = 0;
    for (let i = 0; i < first.length; i += 4)
      if (Math.abs(first[i] - second[i]) + Math.abs(first[i + 1] - second[i + 1]) +
          Math.abs(first[i + 2] - second[i + 2]) > 60) ++n;
    return n;
  }, [a, b]);

  const skeletonBefore = await grab("#skeleton");
  const timelineBefore = await grab("#timeline");
  const drawn = await changed(skeletonBefore);
  check(drawn > 200, `the skeleton stands in its canvas (${drawn} pixels not background)`);
  await page.click("#play");
  await page.waitForFunction(() => document.getElementById("audio").currentTime > 0.8, null, { timeout: 15000 });
  if (option("--screenshot")) await page.screenshot({ path: option("--screenshot") });
  await page.click("#play");  // pause, so that both pictures are of one moment
  const skeletonAfter = await grab("#skeleton");
  const timelineAfter = await grab("#timeline");
  const moved = await changed(skeletonBefore, skeletonAfter);
  check(moved > 100, `the skeleton moved while the utterance played (${moved} pixels changed)`);
  const from = await cursorColumn(timelineBefore), to = await cursorColumn(timelineAfter);
  check(from >= 0 && to > from + 20, `the cursor advanced (column ${from} -> ${to})`);
  const played = await page.evaluate(() => document.getElementById("audio").currentTime);
  const clock = await page.locator("#clock").textContent();
  check(Math.abs(parseFloat(clock) - played) < 0.1, `the clock shows the audio's time (${clock})`);
  // Sought to its end and back to the middle, the skeleton takes the middle's pose again (not
  // its first, as a clip that had run out would).
  await page.evaluate(async (d) => {
    const audio = document.getElementById("audio");
    for (const t of [d, d / 2]) {
      audio.currentTime = t;
      await new Promise((done) => audio.addEventListener("seeked", done, { once: true }));
      await new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done)));
    }
  }, duration);
  const middle = await grab("#skeleton");
  const away = await changed(skeletonBefore, middle);
  check(away > 100, `after the end, the middle's pose comes back (${away} pixels from the first)`);
  check(errors.length === 0, `no errors in the page${errors.length ? ": " + errors.join("; ") : ""}`);
} finally {
  await browser.close();
  rmSync(profile, { recursive: true, force: true });
}
process.exit(failures.length === 0 ? 0 : 1);
