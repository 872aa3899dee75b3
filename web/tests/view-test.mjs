#!/usr/bin/env node
// Headless view test of the HapticTwin page.
//   node tests/view-test.mjs <url> <screenshot.png>
// Loads the page served at <url> (the C++ app's --serve, or
// dev/fake-server.mjs) in headless Chromium and checks that
//   1. it gets ready: glTF loaded, first state applied, > 10 frames rendered
//   2. the canvas is not blank, and the robot's meshes draw pixels
//   3. the joint panel has one row per joint of GET api/model
//   4. the panel follows the twin: some value changes within ~1.5 s
//   5. the panel shows exactly the state the page applied (lastState.q)
// Saves a screenshot, prints one summary line, exits 0 on success and 1 with
// the failed check named otherwise.
// Browser: $CHROMIUM, default /usr/bin/chromium (Debian's package).

import { pixelStats } from './pixel-stats.mjs';
import fs from 'node:fs';
import path from 'node:path';
import { chromium } from 'playwright-core';

const [url, shotPath, finalCsv] = process.argv.slice(2);
if (!url || !shotPath) {
  console.error('usage: node tests/view-test.mjs <url> <screenshot.png> [final.csv]');
  process.exit(2);
}

// The app's own record of the twin: the last row of its trajectory CSV, by joint name.
function lastCsvRow(file) {
  const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
  const header = lines[0].split(',');
  const row = lines[lines.length - 1].split(',').map(Number);
  return Object.fromEntries(header.map((h, i) => [h, row[i]]));
}

const READY_TIMEOUT_MS = 30000;
const FOLLOW_WAIT_MS = 1500;
const TOTAL_TIMEOUT_MS = 180000;

class CheckFailed extends Error {
  constructor(check, detail) {
    super(`${check}: ${detail}`);
    this.check = check;
  }
}
function check(cond, name, detail) {
  if (!cond) throw new CheckFailed(name, detail);
}

async function main() {
  const pageErrors = [];
  const consoleErrors = [];
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: [
      '--no-sandbox',
      '--use-angle=swiftshader',
      '--enable-unsafe-swiftshader',
      '--ignore-gpu-blocklist',
      '--enable-webgl',
    ],
  });
  let page = null;
  try {
    // software GL (SwiftShader) is slow per pixel: keep the viewport modest
    page = await browser.newPage({ viewport: { width: 960, height: 600 } });
    page.on('pageerror', (e) => pageErrors.push(String(e)));
    page.on('console', (m) => {
      if (m.type() === 'error') consoleErrors.push(m.text());
    });

    // the model as the server describes it
    const modelUrl = new URL('api/model', url).href;
    let resp;
    try {
      resp = await fetch(modelUrl);
    } catch (e) {
      throw new CheckFailed('server', `GET ${modelUrl} failed: ${e.cause?.message ?? e.message}`);
    }
    check(resp.ok, 'model', `GET ${modelUrl} answered HTTP ${resp.status}`);
    const model = await resp.json();
    check(Array.isArray(model.joints) && model.joints.length > 0, 'model', 'api/model has no joints');

    const t0 = Date.now();
    const nav = await page.goto(url, { waitUntil: 'load', timeout: READY_TIMEOUT_MS });
    check(nav && nav.ok(), 'page', `GET ${url} answered HTTP ${nav ? nav.status() : '?'}`);

    // 1. ready
    try {
      await page.waitForFunction(
        () => {
          const h = window.__haptictwin;
          return h && h.ready && h.meshCount > 0 && h.framesRendered > 10;
        },
        null,
        { timeout: READY_TIMEOUT_MS, polling: 100 },
      );
    } catch {
      const h = await page.evaluate(() => {
        const h = window.__haptictwin;
        return h ? { ready: h.ready, meshCount: h.meshCount, framesRendered: h.framesRendered, messages: h.messages, connection: h.connection, warnings: h.warnings } : null;
      });
      throw new CheckFailed('ready', `page not ready after ${READY_TIMEOUT_MS / 1000} s: ${JSON.stringify(h)}` +
        (pageErrors.length ? `; page errors: ${pageErrors.join(' | ')}` : ''));
    }
    const readyS = (Date.now() - t0) / 1000;
    check(pageErrors.length === 0, 'page errors', pageErrors.join(' | '));


    // 2. not blank; the robot draws pixels (screenshots with and without it)
    const bg = await page.evaluate(() => {
      const c = getComputedStyle(document.body).backgroundColor.match(/\d+/g).map(Number);
      return (c[0] << 16) | (c[1] << 8) | c[2];
    });
    const canvas = page.locator('#viewport canvas');
    const shotA = await canvas.screenshot();
    await page.evaluate(() => window.__haptictwin.setRobotVisible(false));
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const shotB = await canvas.screenshot();
    await page.evaluate(() => window.__haptictwin.setRobotVisible(true));
    const dataUrl = (b) => `data:image/png;base64,${b.toString('base64')}`;
    const px = await pixelStats(page, dataUrl(shotA), dataUrl(shotB), bg);
    check(px.notBg / px.n > 0.005, 'canvas not blank',
      `only ${px.notBg} of ${px.n} canvas pixels differ from the background #${bg.toString(16).padStart(6, '0')}`);
    check(px.diff / px.n > 0.002, 'robot drawn',
      `hiding the robot changed only ${px.diff} of ${px.n} pixels: its meshes do not show`);

    // 3.-5. the joint panel
    const readPanel = () =>
      page.evaluate(() => {
        const els = [...document.querySelectorAll('#joints [data-joint][data-value]')];
        const s = window.__haptictwin.lastState;
        return {
          names: els.map((e) => e.dataset.joint),
          values: els.map((e) => Number(e.dataset.value)),
          raw: els.map((e) => e.dataset.value),
          q: s ? s.q.slice() : null,
          t: s ? s.t : null,
        };
      });
    const first = await readPanel();
    await page.waitForTimeout(FOLLOW_WAIT_MS);
    const second = await readPanel();

    const want = model.joints.map((j) => j.name);
    check(second.names.length === want.length, 'panel rows',
      `${second.names.length} joint values in the panel, api/model has ${want.length} joints`);
    check(JSON.stringify(second.names) === JSON.stringify(want), 'panel rows',
      `panel joints ${JSON.stringify(second.names)} differ from api/model ${JSON.stringify(want)}`);
    check(second.raw.every((v) => v !== '' && Number.isFinite(Number(v))), 'panel values',
      `non-numeric data-value: ${JSON.stringify(second.raw)}`);
    const changed = second.values.filter((v, i) => v !== first.values[i]).length;
    check(changed > 0, 'panel follows the twin',
      `no joint value changed in ${FOLLOW_WAIT_MS / 1000} s (t ${first.t} -> ${second.t})`);
    for (const r of [first, second]) {
      check(Array.isArray(r.q) && r.q.length === want.length, 'panel equals state',
        `lastState.q has ${r.q ? r.q.length : 'no'} values, expected ${want.length}`);
      const bad = r.values.findIndex((v, i) => !(Math.abs(v - r.q[i]) <= 1e-9));
      check(bad < 0, 'panel equals state',
        `joint ${want[bad]}: panel ${r.values[bad]} but lastState.q ${r.q?.[bad]} (t ${r.t})`);
    }
    check(pageErrors.length === 0, 'page errors', pageErrors.join(' | '));

    // 7. With the app's trajectory CSV: once the session has ended (the app writes the CSV and
    // keeps serving), the panel shows exactly the twin's final joint values as the app recorded
    // them, not only what the page itself received.
    let finalNote = '';
    if (finalCsv) {
      const deadline = Date.now() + 60000;
      while (!fs.existsSync(finalCsv) && Date.now() < deadline) await page.waitForTimeout(200);
      check(fs.existsSync(finalCsv), 'final state', `${finalCsv} did not appear within 60 s`);
      await page.waitForTimeout(1000);  // the last frames reach the page
      const last = lastCsvRow(finalCsv);
      const shown = await readPanel();
      want.forEach((name, i) => {
        const recorded = last['q_' + name];
        check(Number.isFinite(recorded), 'final state', `no column q_${name} in ${finalCsv}`);
        check(Math.abs(shown.values[i] - recorded) <= 1e-12 * Math.max(1, Math.abs(recorded)),
          'panel follows the twin',
          `joint ${name}: the panel shows ${shown.values[i]}, the app recorded ${recorded} at t ${last.time_s}`);
      });
      check(Math.abs(shown.t - last.time_s) <= 1e-9, 'final state',
        `the page's last state is t ${shown.t}, the app's last row t ${last.time_s}`);
      finalNote = `, final panel = the app's last CSV row (t ${last.time_s} s)`;
    }

    const info = await page.evaluate(() => {
      const h = window.__haptictwin;
      return { meshCount: h.meshCount, framesRendered: h.framesRendered, messages: h.messages, rate: h.messageRate, state: h.lastState?.state };
    });
    fs.mkdirSync(path.dirname(path.resolve(shotPath)), { recursive: true });
    await page.screenshot({ path: shotPath });

    console.log(
      `view-test OK: ${model.name}, ready in ${readyS.toFixed(1)} s, ${want.length} joints, ${info.meshCount} meshes, ` +
        `${info.framesRendered} frames, ${info.messages} messages (${info.rate}/s), state ${info.state}, ` +
        `${changed} joint values moved in ${FOLLOW_WAIT_MS / 1000} s (t ${first.t} -> ${second.t}), ` +
        `${((100 * px.notBg) / px.n).toFixed(1)}% non-background pixels, robot ${((100 * px.diff) / px.n).toFixed(1)}%; ` +
        `screenshot ${shotPath}${finalNote}` +
        (consoleErrors.length ? `; console errors: ${consoleErrors.length}` : ''),
    );
  } catch (e) {
    // keep what the page showed when a check failed
    if (page) {
      try {
        fs.mkdirSync(path.dirname(path.resolve(shotPath)), { recursive: true });
        await page.screenshot({ path: shotPath, timeout: 10000 });
        e.message += ` (screenshot of the failure: ${shotPath})`;
      } catch {
        /* no screenshot */
      }
    }
    throw e;
  } finally {
    await browser.close();
  }
}

const watchdog = setTimeout(() => {
  console.error(`view-test FAILED: timeout: the test did not finish in ${TOTAL_TIMEOUT_MS / 1000} s`);
  process.exit(1);
}, TOTAL_TIMEOUT_MS);

main().then(
  () => {
    clearTimeout(watchdog);
    process.exit(0);
  },
  (e) => {
    clearTimeout(watchdog);
    if (e instanceof CheckFailed) console.error(`view-test FAILED: ${e.message}`);
    else console.error(`view-test FAILED: error: ${e && e.message ? e.message : e}\n${e && e.stack ? e.stack : ''}`);
    process.exit(1);
  },
);
