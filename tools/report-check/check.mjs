// The browser check of humdyn's report (run by crates/humdyn-cli/tests/report.rs):
//
//   node check.mjs REPORT.html SCREENSHOT.png [ANIMATION.gltf]
//
// Opens REPORT.html from disk in headless Chromium (CHROMIUM, or
// /usr/bin/chromium, driven by playwright-core; software GL), and fails on
// any console error, page error or request that leaves the file; waits for
// the viewer (window.humdynViewer.ready); reads the 3D canvas back and
// checks that most of it is drawn (not the background colour), that the
// body is there (coloured pixels: the sky and the ground are grey) and
// that it is not one colour; plays
// for 500 ms and checks that the frame advanced and the picture changed;
// saves a screenshot of the viewer (SCREENSHOT.png) and of the whole page
// (SCREENSHOT-page.png). With ANIMATION.gltf, the Khronos glTF validator
// must find no error in it. Prints one line `REPORT-CHECK {json}` with
// the measurements; exits non-zero with the reasons on failure.
import { chromium } from 'playwright-core';
import { pathToFileURL } from 'node:url';
import fs from 'node:fs';
import path from 'node:path';

const [htmlPath, shotPath, gltfPath] = process.argv.slice(2);
if (!htmlPath || !shotPath) {
  console.error('usage: node check.mjs REPORT.html SCREENSHOT.png [ANIMATION.gltf]');
  process.exit(2);
}
const executablePath = process.env.CHROMIUM || '/usr/bin/chromium';
const failures = [];
const result = {};

if (gltfPath) {
  const { validateBytes } = await import('gltf-validator');
  const report = await validateBytes(new Uint8Array(fs.readFileSync(gltfPath)), {
    uri: path.basename(gltfPath),
    maxIssues: 50,
  });
  const issues = report.issues;
  result.gltf = {
    errors: issues.numErrors,
    warnings: issues.numWarnings,
    infos: issues.numInfos,
    nodes: report.info && report.info.nodeCount,
    animations: report.info && report.info.animationCount,
  };
  for (const m of issues.messages.filter((m) => m.severity === 0)) {
    failures.push('glTF validator: ' + m.code + ' at ' + m.pointer + ': ' + m.message);
  }
  for (const m of issues.messages.filter((m) => m.severity > 0)) {
    console.log('glTF validator ' + ['', 'warning', 'info', 'hint'][m.severity] + ': ' + m.code + ' at ' + m.pointer + ': ' + m.message);
  }
}

const browser = await chromium.launch({
  executablePath,
  headless: true,
  args: [
    '--no-sandbox',
    '--use-angle=swiftshader',
    '--enable-unsafe-swiftshader',
    '--ignore-gpu-blocklist',
    '--disable-background-networking',
    '--disable-component-update',
    '--disable-sync',
    '--disable-quic',
    '--no-first-run',
  ],
});
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 }, deviceScaleFactor: 1 });
  page.on('console', (m) => {
    if (m.type() === 'error') failures.push('console error: ' + m.text());
    else if (m.type() === 'warning') console.log('console warning: ' + m.text());
  });
  page.on('pageerror', (e) => failures.push('page error: ' + e.message));
  page.on('request', (r) => {
    const u = r.url();
    if (!u.startsWith('file:') && !u.startsWith('data:')) failures.push('request off the page: ' + u);
  });
  const t0 = Date.now();
  await page.goto(pathToFileURL(path.resolve(htmlPath)).href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.humdynViewer && window.humdynViewer.ready, null, { timeout: 30000 });
  result.ready_ms = Date.now() - t0;

  // the canvas, read back (the context keeps its drawing buffer)
  const pixels = () =>
    page.evaluate(() => {
      const v = window.humdynViewer;
      v.render();
      const c = document.getElementById('hd-canvas');
      const t = document.createElement('canvas');
      t.width = c.width;
      t.height = c.height;
      const g = t.getContext('2d');
      g.drawImage(c, 0, 0);
      const d = g.getImageData(0, 0, t.width, t.height).data;
      const sky = [223, 230, 238];
      let drawn = 0, saturated = 0, hash = 0;
      const colours = new Set();
      const n = d.length / 4;
      for (let i = 0; i < d.length; i += 4) {
        const r = d[i], gg = d[i + 1], b = d[i + 2];
        if (Math.abs(r - sky[0]) + Math.abs(gg - sky[1]) + Math.abs(b - sky[2]) > 6) drawn++;
        if (Math.max(r, gg, b) - Math.min(r, gg, b) > 24) saturated++;
        colours.add(((r >> 3) << 10) | ((gg >> 3) << 5) | (b >> 3));
        hash = (Math.imul(hash, 31) + r * 65536 + gg * 256 + b) | 0;
      }
      return {
        width: t.width,
        height: t.height,
        drawn: drawn / n,
        saturated: saturated / n,
        colours: colours.size,
        hash,
        frame: v.frame(),
      };
    });

  await page.evaluate(() => {
    window.humdynViewer.pause();
    window.humdynViewer.seek(0);
  });
  const before = await pixels();
  result.canvas = { width: before.width, height: before.height };
  result.drawn_fraction = before.drawn;
  result.body_fraction = before.saturated;
  result.colours = before.colours;
  if (before.width < 300 || before.height < 150) failures.push(`the canvas is ${before.width}×${before.height}`);
  if (before.drawn < 0.25) failures.push(`only ${(100 * before.drawn).toFixed(1)} % of the canvas is drawn`);
  if (before.saturated < 0.004) failures.push(`the body covers only ${(100 * before.saturated).toFixed(2)} % of the canvas`);
  if (before.colours < 64) failures.push(`the canvas has only ${before.colours} colours`);

  // play for 500 ms
  const frames = await page.evaluate(() => window.humdynViewer.frames());
  await page.evaluate(() => window.humdynViewer.play());
  await page.waitForTimeout(500);
  const played = await page.evaluate(() => {
    const v = window.humdynViewer;
    const f = v.frame(), t = v.time(), p = v.playing();
    v.pause();
    return { frame: f, time: t, playing: p };
  });
  const after = await pixels();
  result.frames = frames;
  result.frame_after_500ms = played.frame;
  result.time_after_500ms = played.time;
  result.picture_changed = after.hash !== before.hash;
  if (!(played.frame > 0)) failures.push(`play did not advance the frame (frame ${played.frame} of ${frames})`);
  if (!result.picture_changed) failures.push('the picture did not change while playing');

  // what a person sees: the viewer, and the whole page
  fs.mkdirSync(path.dirname(path.resolve(shotPath)), { recursive: true });
  await page.evaluate(() => window.humdynViewer.seek(Math.round(window.humdynViewer.frames() * 0.4)));
  await page.locator('.viewer-section').screenshot({ path: shotPath });
  const pageShot = shotPath.replace(/\.png$/i, '') + '-page.png';
  await page.screenshot({ path: pageShot, fullPage: true });
  result.screenshot = shotPath;
  result.page_screenshot = pageShot;
} finally {
  await browser.close();
}

console.log('REPORT-CHECK ' + JSON.stringify(result));
if (failures.length) {
  for (const f of failures) console.error('FAIL: ' + f);
  process.exit(1);
}
