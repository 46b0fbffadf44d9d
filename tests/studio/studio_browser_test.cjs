// The studio page in a real browser: Debian's headless Chromium driven by Playwright (npm playwright-core, which
// setup.sh installs into models/cache/npm-playwright; NODE_PATH points there). It starts `gesture studio` on a
// free port of 127.0.0.1 with a copy of the shipped mapping, then:
//   1. types a sentence, renders, and waits until the video has loaded;
//   2. reads the offsets table (the forced joy_high gesture on "tiny" lands in the tight band);
//   3. opens the clip panel; an edit beyond a joint limit is flagged by the live lint check; moves joy_high's
//      stroke keys 50 ms later, waits for the check to pass, saves;
//   4. waits for the page to show the re-render the save caused, and checks that its timing changed as the
//      sync points say it must: the clip starts about 50 ms earlier, the stroke stays in the tight band.
// Usage: node studio_browser_test.cjs GESTURE_BINARY SOURCE_ROOT   (env STUDIO_SCREENSHOT=FILE keeps a screenshot)
'use strict';
const { spawn } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');

let chromium;
try {
  ({ chromium } = require('playwright-core'));
} catch (e) {
  console.error('playwright-core is not installed: run ./setup.sh (it installs it into models/cache/npm-playwright)');
  process.exit(1);
}

const [gesture, root] = process.argv.slice(2);
// Every wait below in ms, times GESTURE_TEST_TIME_SCALE (>= 1; set by sanitizer builds, tests/support/time_scale.h).
const timeScale = Math.max(1, Number(process.env.GESTURE_TEST_TIME_SCALE) || 1);
const ms = (bound) => bound * timeScale;
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'gesture_studio_browser_'));
fs.cpSync(path.join(root, 'animations'), path.join(work, 'animations'), { recursive: true });
const text = 'The huge wave crashed on the <mark name="gesture:force clip=joy_high"/>tiny boat.';

function fail(message) {
  throw new Error(message);
}

function startStudio() {
  const child = spawn(gesture, ['studio', '--port', '0', '-o', path.join(work, 'renders'), '--model', 'baseline',
    '--mapping', path.join(work, 'animations', 'library.json')], { stdio: ['ignore', 'ignore', 'pipe'] });
  let log = '';
  const url = new Promise((resolve, reject) => {
    child.stderr.on('data', (chunk) => {
      log += chunk;
      const m = log.match(/serving (http:\/\/127\.0\.0\.1:\d+\/)/);
      if (m) resolve(m[1]);
    });
    child.on('exit', (code) => reject(new Error(`gesture studio exited with ${code}:\n${log}`)));
    setTimeout(() => reject(new Error(`gesture studio did not start in ${ms(20000) / 1000} s:\n` + log)), ms(20000));
  });
  return { child, url, log: () => log };
}

async function offsets(page) {
  return page.$$eval('#offsets tbody tr', (rows) => rows.map((r) => {
    const cells = [...r.cells].map((c) => c.textContent);
    return { word: cells[0], clip: cells[1], start: Number(cells[3]), delta: Number(cells[7]), band: cells[8] };
  }));
}

async function waitRendered(page, afterId) {
  await page.waitForFunction((after) => {
    const s = document.getElementById('status');
    return Number(s.dataset.id) > after && (s.dataset.status === 'done' || s.dataset.status === 'failed') &&
      Number(document.getElementById('offsets').dataset.renderId) === Number(s.dataset.id);
  }, afterId, { timeout: ms(60000) });
  const status = await page.$eval('#status', (s) => ({ id: Number(s.dataset.id), status: s.dataset.status, text: s.textContent }));
  if (status.status !== 'done') fail('render failed: ' + (await page.textContent('#render-error')));
  return status;
}

let step = 'starting';
(async () => {
  const studio = startStudio();
  let browser;
  const started = Date.now();
  try {
    const url = await studio.url;
    browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
      args: ['--no-sandbox', '--autoplay-policy=no-user-gesture-required'] });
    const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
    page.on('pageerror', (e) => { console.error('page error: ' + e.message); process.exitCode = 1; });
    await page.goto(url);
    await page.waitForSelector('#connection.live', { timeout: ms(15000) });

    step = '1: render and wait for the video';
    await page.fill('#text', text);
    await page.selectOption('#emotion', 'joy');
    const clicked = Date.now();
    await page.click('#render');
    const first = await waitRendered(page, 0);
    const renderSeconds = (Date.now() - clicked) / 1000;
    await page.waitForFunction(() => document.getElementById('video').readyState >= 1, null, { timeout: ms(30000) });
    const duration = await page.$eval('#video', (v) => v.duration);
    if (!(duration > 1.5 && duration < 10)) fail(`video duration ${duration} s`);

    step = '2: the offsets table';
    const before = await offsets(page);
    const tinyBefore = before.find((r) => r.word === 'tiny');
    if (!tinyBefore || tinyBefore.clip !== 'joy_high' || tinyBefore.band !== 'tight')
      fail('offsets table without a tight joy_high gesture on "tiny": ' + JSON.stringify(before));

    step = '3: edit two keys and save';
    await page.click('nav button[data-tab="clip-tab"]');
    await page.waitForSelector('#clip-name option[value="joy_high"]', { state: 'attached', timeout: ms(15000) });
    await page.selectOption('#clip-name', 'joy_high');
    await page.waitForFunction(() => window.studio.clip && window.studio.clip.name === 'joy_high');
    await page.selectOption('#track', { label: 'neck_pitch' });
    // An edit beyond the joint's limit: the live check says lint would refuse it (nothing is written).
    const original = await page.inputValue('#keys input[data-key="2"][data-field="value"]');
    await page.fill('#keys input[data-key="2"][data-field="value"]', '3');
    await page.dispatchEvent('#keys input[data-key="2"][data-field="value"]', 'change');
    await page.waitForFunction(() => document.getElementById('clip-message').textContent.includes('lint would refuse'),
      null, { timeout: ms(15000) });
    await page.fill('#keys input[data-key="2"][data-field="value"]', original);
    await page.dispatchEvent('#keys input[data-key="2"][data-field="value"]', 'change');
    await page.fill('#keys input[data-key="2"][data-field="time_s"]', '0.45');
    await page.fill('#keys input[data-key="3"][data-field="time_s"]', '0.65');
    await page.dispatchEvent('#keys input[data-key="3"][data-field="time_s"]', 'change');
    await page.dispatchEvent('#keys input[data-key="2"][data-field="time_s"]', 'change');
    await page.waitForFunction(() => document.getElementById('clip-message').textContent.includes('lint: no problems'),
      null, { timeout: ms(15000) });
    const saveClicked = Date.now();
    await page.click('#save-clip');
    await page.waitForFunction(() => document.getElementById('clip-message').dataset.saved === 'joy_high', null,
      { timeout: ms(15000) });
    const saved = JSON.parse(fs.readFileSync(path.join(work, 'animations', 'joy_high.json'), 'utf8'));
    if (saved.sync.stroke !== 0.45) fail('saved stroke sync ' + saved.sync.stroke + ', expected 0.45');

    step = '4: follow the re-render';
    await page.click('nav button[data-tab="render-tab"]');
    const second = await waitRendered(page, first.id);
    const editSeconds = (Date.now() - saveClicked) / 1000;
    if (!second.text.includes('file change')) fail('the page shows a render not caused by the save: ' + second.text);
    const after = await offsets(page);
    const tinyAfter = after.find((r) => r.word === 'tiny');
    const moved = tinyBefore.start - tinyAfter.start;
    // 50 ms from the sync point, less the change of the clip's calibrated actuator lag (measured 11 ms).
    if (!(moved > 25 && moved < 75)) fail(`the clip starts ${moved.toFixed(1)} ms earlier, expected about 50`);
    if (tinyAfter.band !== 'tight') fail('the stroke left the tight band: ' + JSON.stringify(tinyAfter));
    await page.waitForFunction(() => document.getElementById('video').readyState >= 1, null, { timeout: ms(30000) });
    if (process.env.STUDIO_SCREENSHOT) await page.screenshot({ path: process.env.STUDIO_SCREENSHOT });
    console.log(`studio browser test passed in ${((Date.now() - started) / 1000).toFixed(1)} s: render ${first.id} ` +
      `then ${second.id} (${second.text}); "tiny" starts ${moved.toFixed(1)} ms earlier, delta ` +
      `${tinyBefore.delta} -> ${tinyAfter.delta} ms; Render click to offsets shown ${renderSeconds.toFixed(2)} s, ` +
      `Save click to the re-render shown ${editSeconds.toFixed(2)} s`);
  } catch (e) {
    e.message += '\nstudio log:\n' + studio.log().split('\n').slice(-25).join('\n');
    throw e;
  } finally {
    if (browser) await browser.close();
    studio.child.kill('SIGINT');
    fs.rmSync(work, { recursive: true, force: true });
  }
})().catch((e) => {
  console.error(`FAIL at step ${step}: ${e.message}`);
  process.exit(1);
});
