// Opens a cloud2cad HTML report from a file URL in headless Chromium (Debian's, driven by
// playwright-core) with the network off, and uses it as a person would: the face table has the
// right rows, the colouring switches, a click on a face shows its parameters, the WebGL canvas
// drew more than one colour. Saves a screenshot. Prints "C2C_RESULT {...}" and exits 0, or
// prints "C2C_FAIL why" and exits 1.
//   node report_browser.mjs PAGE.html EXPECTED_FACES SCREENSHOT.png
// Environment: C2C_WEB_DIR (web/ with its node_modules; default: beside tests/), C2C_CHROMIUM
// (default /usr/bin/chromium).
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const [pagePath, expectedFaces, screenshot] = process.argv.slice(2);
const web = process.env.C2C_WEB_DIR ?? path.join(path.dirname(fileURLToPath(import.meta.url)), '..', '..', 'web');
const require = createRequire(path.resolve(web, 'package.json'));
const { chromium } = require('playwright-core');

function fail(why) {
  console.log(`C2C_FAIL ${why}`);
  process.exitCode = 1;
}

const browser = await chromium.launch({
  executablePath: process.env.C2C_CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
         '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update',
         '--disable-sync'],
});
try {
  const context = await browser.newContext({ offline: true, viewport: { width: 1400, height: 860 } });
  const requested = [];
  await context.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith('file:') || url.startsWith('data:')) return route.continue();
    requested.push(url);
    return route.abort();
  });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });

  const started = Date.now();
  await page.goto(pathToFileURL(path.resolve(pagePath)).href);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
  const openMs = Date.now() - started;

  // Distinct colours the WebGL canvas shows (quantised to 5 bits a channel), once the frames
  // asked for so far are drawn.
  const colours = () => page.evaluate(async () => {
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    const gl = document.querySelector('#view canvas');
    const c = document.createElement('canvas');
    c.width = gl.width; c.height = gl.height;
    const g = c.getContext('2d');
    g.drawImage(gl, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const seen = new Set();
    for (let i = 0; i < d.length; i += 4 * 7) seen.add(((d[i] >> 3) << 10) | ((d[i + 1] >> 3) << 5) | (d[i + 2] >> 3));
    return seen.size;
  });

  const result = { openMs };
  result.rows = await page.locator('#face-table tbody tr').count();
  if (result.rows !== Number(expectedFaces)) fail(`face table has ${result.rows} rows, expected ${expectedFaces}`);
  // Each face's parameters as the table shows them, for the caller to check against report.json.
  result.params = await page.locator('#face-table tbody tr td.params').allInnerTexts();
  for (const [f, text] of result.params.entries()) {
    if (text.includes('[object')) fail(`face ${f}'s parameters show an object as text: ${text}`);
  }
  result.faceColours = await colours();
  if (result.faceColours < 8) fail(`the canvas shows ${result.faceColours} colours`);

  await page.selectOption('#colour-mode', 'residual');
  result.colourBar = await page.locator('#colour-bar').isVisible();
  if (!result.colourBar) fail('no colour bar in the residual view');
  result.residualColours = await colours();
  if (result.residualColours < 8) fail(`the residual view shows ${result.residualColours} colours`);
  await page.selectOption('#colour-mode', 'kind');

  // Click the first face that is visible on screen, as a person would.
  for (let f = 0; f < result.rows && result.clicked === undefined; f++) {
    const at = await page.evaluate((face) => window.c2cReport.faceScreenPosition(face), f);
    if (!at) continue;
    await page.mouse.click(at.x, at.y);
    const text = await page.locator('#face-info').innerText();
    if (!text.includes(`Face ${f}:`)) {
      fail(`clicked face ${f} at ${at.x},${at.y}; the panel says: ${text}`);
      break;
    }
    if (!/(normal|radius|axis_dir|half_angle|poles)/.test(text)) fail(`face ${f}'s panel shows no parameters: ${text}`);
    result.clicked = f;
    result.panel = text.split('\n')[0];
    const selectedRows = await page.locator('#face-table tbody tr.selected').count();
    if (selectedRows !== 1) fail(`${selectedRows} table rows selected after the click`);
  }
  if (result.clicked === undefined) fail('no face of the model was visible to click');

  await page.uncheck('#layer-points');
  await page.uncheck('#layer-model');
  result.edgesOnlyColours = await colours();
  await page.check('#layer-points');
  await page.check('#layer-model');
  await page.screenshot({ path: screenshot });

  if (requested.length) fail(`the page asked the network for ${requested.join(', ')}`);
  if (errors.length) fail(`the page reported errors: ${errors.join(' | ')}`);
  console.log(`C2C_RESULT ${JSON.stringify(result)}`);
} catch (e) {
  fail(String(e).split('\n')[0]);
} finally {
  await browser.close();
}
