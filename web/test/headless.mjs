// What the studio's browser tests share: Debian's Chromium headless with nothing of its own
// going on (no network of its own, no updates, no first-run), and a list of failed checks.
export const chromiumOptions = {
  executablePath: "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"],
};

// check(ok, what) prints the result and keeps what failed.
export function checks() {
  const failures = [];
  const check = (ok, what) => {
    console.log(`${ok ? "ok" : "FAILED"}: ${what}`);
    if (!ok) failures.push(what);
  };
  return { failures, check };
}
