// Writes FOLDER/index.html: the viewer (build/web/viewer.js, which the build bundles) with every
// utterance found under FOLDER — each folder holding an utterance.json, utterance.bvh and
// utterance.wav as `swh synth --out` writes them — carried in the page itself, so that it works
// from file:// (where a page may not fetch files) as well as from `swh serve FOLDER`.
//
//   node web/make-index.mjs out/ [--viewer build/web/viewer.js]
import { existsSync, readFileSync, readdirSync, statSync, writeFileSync } from "node:fs";
import { dirname, join, relative } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const viewerAt = args.indexOf("--viewer");
const viewer = viewerAt >= 0 ? args[viewerAt + 1] : join(here, "..", "build", "web", "viewer.js");
const folder = args.find((a, i) => !a.startsWith("--") && (viewerAt < 0 || i !== viewerAt + 1));
if (!folder || args.includes("--help")) {
  console.error("usage: node web/make-index.mjs FOLDER [--viewer build/web/viewer.js]\n" +
                "  e.g. node web/make-index.mjs out/   (exit 2: no folder; 1: no viewer)");
  process.exit(folder ? 0 : 2);
}
if (!existsSync(viewer)) {
  console.error(`make-index: ${viewer} is missing: build swh first (\`make\` bundles it)`);
  process.exit(1);
}

function utteranceFolders(root) {
  const found = [];
  const visit = (dir) => {
    if (existsSync(join(dir, "utterance.json"))) found.push(dir);
    for (const entry of readdirSync(dir).sort()) {
      const path = join(dir, entry);
      if (statSync(path).isDirectory()) visit(path);
    }
  };
  visit(root);
  return found;
}

const utterances = [];
for (const dir of utteranceFolders(folder)) {
  const missing = ["utterance.json", "utterance.bvh", "utterance.wav"].filter(
    (f) => !existsSync(join(dir, f)));
  if (missing.length > 0) {
    console.error(`make-index: ${dir} lacks ${missing.join(", ")}: left out`);
    continue;
  }
  let timeline;
  try {
    timeline = JSON.parse(readFileSync(join(dir, "utterance.json"), "utf8"));
  } catch (e) {
    console.error(`make-index: ${join(dir, "utterance.json")}: ${e.message}: left out`);
    continue;
  }
  const name = relative(folder, dir) || "utterance";
  utterances.push({
    name,
    audio: relative(folder, join(dir, "utterance.wav")),
    video: existsSync(join(dir, "utterance.mp4")) ? relative(folder, join(dir, "utterance.mp4")) : null,
    bvh: readFileSync(join(dir, "utterance.bvh"), "utf8"),
    timeline,
  });
}
// The data's JSON strings carry "<" as \u003c, and the bundle's "</script" (in its strings) too,
// so that nothing in a script element can end it early or open a comment in it.
const data = `window.SWH_UTTERANCES = ${JSON.stringify(utterances).replace(/</g, "\\u003c")};`;
const bundle = readFileSync(viewer, "utf8").replace(/<\/script/gi, "\\u003c/script");
const [head, middle, tail] = readFileSync(join(here, "src", "index.html"), "utf8")
  .split(/\/\*SWH_DATA\*\/|\/\*SWH_VIEWER\*\//);
const page = head + data + middle + bundle + tail;
writeFileSync(join(folder, "index.html"), page);
console.log(`${join(folder, "index.html")}: ${utterances.length} utterances`);
