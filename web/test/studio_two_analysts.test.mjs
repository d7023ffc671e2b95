// Two analysts on one take at once, each in a browser context of their own (headless Chromium,
// playwright-core), against a running `swh studio`. Ben's connection drops; meanwhile Ana moves
// the first proposal and Ben, offline, rejects it — his page keeps the decision. His connection
// back, it is sent on the version he saw: a conflict, which both pages show with both changes.
// Ana settles it from her page and both pages clear it. With --restart-file FILE the test then
// asks (by writing FILE) for the studio to be stopped, decides while it is away, waits for it
// to come back (FILE removed) and checks that the decision was stored. The session's overview
// (the operator's page) shows the two analysts' agreement. With SWH_SCREENSHOTS=FOLDER it leaves
// studio-conflict.png and studio-overview.png there.
//
//   node web/test/studio_two_analysts.test.mjs TAKE_URL [--restart-file FILE]
import { existsSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { chromium } from "playwright-core";
import { checks, chromiumOptions } from "./headless.mjs";

const args = process.argv.slice(2);
const url = args[0];
const restartFile = args.includes("--restart-file") ? args[args.indexOf("--restart-file") + 1] : "";
const { failures, check } = checks();
const screenshots = process.env.SWH_SCREENSHOTS || "";
const sleep = (ms) => new Promise((done) => setTimeout(done, ms));

const browser = await chromium.launch(chromiumOptions);
try {
  async function analyst(name) {
    const context = await browser.newContext({ viewport: { width: 1300, height: 700 } });
    const page = await context.newPage();
    page.on("pageerror", (e) => failures.push(`${name}: ${e.message}`));
    await page.goto(url);
    await page.waitForFunction(() => document.body.dataset.ready === "yes");
    await page.fill("#analyst", name);
    await page.press("#analyst", "Enter");
    await page.locator("#timeline").click({ position: { x: 5, y: 5 } });
    return { context, page };
  }
  const ana = await analyst("ana");
  const ben = await analyst("ben");
  const first = await ana.page.evaluate(() => window.swhReview.current().key);

  await ben.context.setOffline(true);
  await ana.page.keyboard.press("ArrowRight");
  await ana.page.keyboard.press("Enter");
  await ana.page.waitForFunction(() => window.swhReview.queue.pending.length === 0);
  await ben.page.keyboard.press("x");
  const kept = await ben.page.evaluate(() => window.swhReview.queue.pending.length);
  check(kept === 1, `Ben's decision is kept while he is offline (${kept} pending)`);
  await sleep(1000);
  check(await ben.page.evaluate(() => window.swhReview.queue.pending.length) === 1,
        "and still kept a second later");
  await ben.context.setOffline(false);
  await ben.page.waitForFunction(() => window.swhReview.queue.pending.length === 0, null, { timeout: 15000 });

  // Both pages show the conflict on the first proposal, with both changes.
  for (const { page } of [ana, ben]) {
    await page.evaluate((key) => window.swhReview.select(
      window.swhReview.reviewable().findIndex((i) => i.key === key)), first);
    await page.waitForFunction(() => document.getElementById("conflict").textContent.includes("CONFLICT"),
                               null, { timeout: 5000 });
  }
  const told = await ana.page.locator("#conflict").textContent();
  check(told.includes("ana moved") && told.includes("ben rejected"), `Ana's page shows both: ${told}`);
  check((await ben.page.locator("#conflict").textContent()).includes("CONFLICT"), "so does Ben's");

  if (screenshots) await ana.page.screenshot({ path: join(screenshots, "studio-conflict.png") });

  // Ana settles it on the latest version: both pages clear it within a second or two.
  await ana.page.keyboard.press("Enter");
  await ana.page.waitForFunction(() => window.swhReview.queue.pending.length === 0);
  for (const { page } of [ana, ben]) {
    await page.evaluate((key) => window.swhReview.select(
      window.swhReview.reviewable().findIndex((i) => i.key === key)), first);
    await page.waitForFunction(() => document.getElementById("conflict").textContent === "",
                               null, { timeout: 5000 });
  }
  check(true, "the conflict, settled, is gone from both pages");

  // The session's overview: how far the two agree, and the phrase they differ on listed.
  const overview = await ben.context.newPage();
  await overview.goto(new URL("/", url).href);
  await overview.waitForFunction(() => document.getElementById("agreement").textContent.includes("ana and ben"),
                                 null, { timeout: 10000 });
  const agreement = await overview.locator("#agreement").textContent();
  check(/accents \d+\/\d+ phrases/.test(agreement) && agreement.includes("kappa"),
        `the overview shows the two analysts' agreement: ${agreement.split("\n")[0]}`);
  const listed = await overview.locator("#agreement .disagreement").count();
  check(listed >= 1, `and lists the ${listed} phrases they differ on`);
  if (screenshots) {
    await overview.screenshot({ path: join(screenshots, "studio-overview.png"), fullPage: true });
  }
  await overview.close();

  if (restartFile) {
    writeFileSync(restartFile, "stop");
    await ana.page.waitForFunction(() => document.getElementById("offline").textContent !== "",
                                   null, { timeout: 10000 });
    await ana.page.evaluate(() => window.swhReview.select(1));
    await ana.page.keyboard.press("x");
    const waiting = await ana.page.evaluate(() => window.swhReview.queue.pending.length);
    check(waiting === 1, `a decision made while the studio is down is kept (${waiting})`);
    while (existsSync(restartFile)) await sleep(100);
    await ana.page.waitForFunction(() => window.swhReview.queue.pending.length === 0, null, { timeout: 20000 });
    const stored = await ana.page.evaluate(async () => {
      const key = window.swhReview.reviewable()[1].key;
      const items = await (await fetch(`/api/take/${document.querySelector('meta[name="swh-take"]').content}/items`)).json();
      return items.items.find((i) => i.key === key).state;
    });
    check(stored === "rejected", `and stored once the studio is back (${stored})`);
  }
} finally {
  await browser.close();
}
process.exit(failures.length ? 1 : 0);
