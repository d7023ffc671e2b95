// The operator's page in headless Chromium (playwright-core) against a running `swh studio` and
// swh-ingestd: a take copied into the drop folder shows on the page within a second of
// swh-ingestd storing it in the catalog (the catalog polled every 20 ms, the page watched for
// the take). Then the second studio, bound to 127.0.0.2: every page, API and medium refused
// (401) without its token, a change refused without the token's header even with the cookie,
// and with the token nothing outside the session served.
//
//   node web/test/studio_operator.test.mjs OPEN_URL CATALOG TAKE_FOLDER DROP_FOLDER TOKENED_URL TOKEN
import { execFile } from "node:child_process";
import { cpSync, renameSync } from "node:fs";
import { promisify } from "node:util";
import { chromium } from "playwright-core";
import { checks, chromiumOptions } from "./headless.mjs";

const [openUrl, catalog, takeFolder, dropFolder, tokenedUrl, token] = process.argv.slice(2);
if (!token) {
  console.error("usage: node web/test/studio_operator.test.mjs OPEN_URL CATALOG TAKE_FOLDER DROP_FOLDER TOKENED_URL TOKEN");
  process.exit(2);
}
const { failures, check } = checks();
const sleep = (ms) => new Promise((done) => setTimeout(done, ms));
const run = promisify(execFile);
const sql = async (query) => (await run("sqlite3", [catalog, query])).stdout.trim();
const screenshots = process.env.SWH_SCREENSHOTS || "";
const measured = {};

const browser = await chromium.launch(chromiumOptions);
try {
  const context = await browser.newContext({ viewport: { width: 1300, height: 700 } });
  const page = await context.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto(openUrl);
  await page.waitForFunction(() => document.body.dataset.ready === "yes");
  check(await page.locator("tr.needs").count() > 0, "the page lists the lines that need a take");
  check(await page.locator(".take").count() === 0, "no take yet");

  // Copied outside the drop folder and moved in, as a recorder's files arrive whole.
  cpSync(takeFolder, `${takeFolder}.staged`, { recursive: true });
  renameSync(`${takeFolder}.staged`, dropFolder);
  const shown = page.waitForSelector('.take[data-take="L001_T01"]', { timeout: 120000 })
    .then(() => Date.now());
  let stored = 0;
  for (const until = Date.now() + 120000; Date.now() < until; await sleep(20)) {
    if (Number(await sql("SELECT count(*) FROM takes")) > 0) {
      stored = Date.now();
      break;
    }
  }
  check(stored > 0, "swh-ingestd stored the take");
  const onPage = await shown;
  measured.catalog_to_page_ms = onPage - stored;
  check(onPage - stored <= 1000, `the page showed the take ${onPage - stored} ms after the catalog had it`);
  const streams = await page.locator('.take[data-take="L001_T01"] .stream').count();
  check(streams >= 2, `the take's ${streams} streams are listed with their sync`);
  check(errors.length === 0, `no page errors${errors.length ? ": " + errors.join("; ") : ""}`);
  if (screenshots) await page.screenshot({ path: `${screenshots}/studio-operator.png`, fullPage: true });
  await context.close();

  // The studio on 127.0.0.2: nothing without the token.
  const sha = await sql("SELECT sha256 FROM streams LIMIT 1");
  const stranger = await browser.newContext();
  for (const path of ["/", "/take/L001_T01", "/studio/review.js", "/api/version", "/api/session",
                      "/api/take/L001_T01", "/api/take/L001_T01/items", `/media/${sha}`,
                      `/media/${sha}/browser.webm`, "/api/agreement?analysts=a,b"]) {
    const response = await stranger.request.get(tokenedUrl.replace(/\/$/, "") + path);
    check(response.status() === 401, `GET ${path} without the token: ${response.status()}`);
  }
  const forged = await stranger.request.post(`${tokenedUrl}api/take/L001_T01/decisions`, {
    data: { key: "p1", version: 0, action: "rejected", analyst: "mallory" },
  });
  check(forged.status() === 401, `POST without the token: ${forged.status()}`);
  await stranger.close();

  // With the link's token: the cookie opens the pages, a change still needs the header.
  const analyst = await browser.newContext();
  const tokened = await analyst.newPage();
  const opened = await tokened.goto(`${tokenedUrl}?token=${token}`);
  check(opened.status() === 200, `the link with the token opens the page: ${opened.status()}`);
  await tokened.waitForFunction(() => document.body.dataset.ready === "yes");
  const byCookie = await analyst.request.get(`${tokenedUrl}api/session`);
  check(byCookie.status() === 200, `the cookie opens the API: ${byCookie.status()}`);
  const cookieOnly = await analyst.request.post(`${tokenedUrl}api/take/L001_T01/decisions`, {
    data: { key: "p1", version: 0, action: "rejected", analyst: "mallory" },
  });
  check(cookieOnly.status() === 401, `a change with the cookie alone is refused: ${cookieOnly.status()}`);
  for (const path of [`/media/${"0".repeat(64)}`, "/media/../catalog.sqlite", "/catalog.sqlite",
                      "/take/NO_SUCH_TAKE", "/studio/../../etc/passwd", `/media/${sha}.wav`]) {
    const response = await analyst.request.get(tokenedUrl.replace(/\/$/, "") + path);
    check(response.status() === 404, `GET ${path} (outside the session) with the token: ${response.status()}`);
  }
  const changes = Number(await sql("SELECT count(*) FROM annotation_changes"));
  check(changes === 0, `nothing was stored by the refused requests (${changes} changes)`);
  await analyst.close();
} finally {
  await browser.close();
}
console.log(JSON.stringify({ measured, failures }));
process.exit(failures.length ? 1 : 0);
