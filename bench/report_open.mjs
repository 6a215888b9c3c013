// How long a cloud2cad HTML report takes to open and draw in headless Chromium (Debian's, via
// playwright-core), from the navigation to the first frame finished on the GPU; medians over
// fresh pages. BENCHMARKS.md has the command that makes the 1M-point page.
//   node bench/report_open.mjs PAGE.html [RUNS]
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, '..', 'web', 'package.json'));
const { chromium } = require('playwright-core');
const [page, runs = '5'] = process.argv.slice(2);
const median = (v) => [...v].sort((a, b) => a - b)[Math.floor((v.length - 1) / 2)];

const browser = await chromium.launch({
  executablePath: process.env.C2C_CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
         '--disable-background-networking', '--disable-component-update', '--no-first-run'],
});
const total = [], parse = [], frame = [];
let shown = 0;
for (let i = 0; i < Number(runs); i++) {
  const context = await browser.newContext({ offline: true, viewport: { width: 1400, height: 860 } });
  const p = await context.newPage();
  const t0 = Date.now();
  await p.goto(pathToFileURL(path.resolve(page)).href);
  await p.waitForSelector('body[data-ready="true"]', { timeout: 120000 });
  // Reading a pixel back waits until the GPU has finished the first frame.
  const inPage = await p.evaluate(() => {
    const gl = document.querySelector('#view canvas').getContext('webgl2');
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    return { drawn: performance.now(), ready: window.c2cReport.firstDrawMs, shown: window.c2cReport.shownPoints };
  });
  total.push(Date.now() - t0);
  parse.push(inPage.ready);
  frame.push(inPage.drawn - inPage.ready);
  shown = inPage.shown;
  await context.close();
}
await browser.close();
console.log(JSON.stringify({ page: path.basename(page), shown_points: shown, runs: total.length,
  median_open_to_drawn_ms: median(total), median_script_done_ms: Math.round(median(parse)),
  median_first_frame_ms: Math.round(median(frame)), all_ms: total }));
