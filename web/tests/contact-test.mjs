#!/usr/bin/env node
// Headless test of the page's work cell and contact tint.
//   node tests/contact-test.mjs <url> <screenshot.png>
// The server (tests/view_contact_demo --period P in the C++ tree) serves a scene and a state
// whose bodies_in_contact switches between "the last body in contact" and "nothing in contact"
// every P seconds. Checks, in headless Chromium:
//   1. the page gets ready and holds the scene's meshes (api/model's scene.visuals of them)
//   2. the scene draws pixels (screenshots with and without it)
//   3. while a state with bit k set is shown, body k is tinted 'contact' and every one of its
//      materials glows CONTACT_TINT (d91ad9); no other body is tinted; the picture has magenta
//      (the glow alone, on white, is pale pink: the page colours the surface too)
//   4. once a state without contact is shown, every material has its own emissive and base
//      colours back and the magenta is gone
// Saves a screenshot of the contact (the whole page), prints one line, exits 0, or 1 naming the failed check.
// Browser: $CHROMIUM, default /usr/bin/chromium.

import { pixelStats } from './pixel-stats.mjs';
import fs from 'node:fs';
import path from 'node:path';
import { chromium } from 'playwright-core';

const [url, shotPath] = process.argv.slice(2);
if (!url || !shotPath) {
  console.error('usage: node tests/contact-test.mjs <url> <screenshot.png>');
  process.exit(2);
}
const CONTACT_HEX = 'd91ad9';
const TIMEOUT_MS = 30000;

class CheckFailed extends Error {}
function check(cond, name, detail) {
  if (!cond) throw new CheckFailed(`${name}: ${detail}`);
}

async function main() {
  const pageErrors = [];
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
      '--ignore-gpu-blocklist', '--enable-webgl'],
  });
  let page = null;
  try {
    page = await browser.newPage({ viewport: { width: 960, height: 600 } });
    page.on('pageerror', (e) => pageErrors.push(String(e)));
    const model = await (await fetch(new URL('api/model', url).href)).json();
    check(model.scene && model.scene.visuals > 0, 'model', `api/model has no scene: ${JSON.stringify(model.scene)}`);
    await page.goto(url, { waitUntil: 'load', timeout: TIMEOUT_MS });

    // 1. ready, with the scene's meshes
    await page.waitForFunction(() => window.__haptictwin?.ready && window.__haptictwin.framesRendered > 10,
      null, { timeout: TIMEOUT_MS, polling: 100 });
    const sceneMeshes = await page.evaluate(() => window.__haptictwin.sceneMeshCount);
    check(sceneMeshes === model.scene.visuals, 'scene meshes',
      `the page holds ${sceneMeshes} scene meshes, api/model says ${model.scene.visuals}`);

    const canvas = page.locator('#viewport canvas');
    const dataUrl = (b) => `data:image/png;base64,${b.toString('base64')}`;
    const twoFrames = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    // A state as the page shows it: bodies_in_contact and the tints of that same frame.
    const waitFor = async (inContact) => {
      await page.waitForFunction((c) => {
        const s = window.__haptictwin.lastState;
        return s && ((s.bodies_in_contact ?? 0) !== 0) === c;
      }, inContact, { timeout: TIMEOUT_MS, polling: 20 });
      return page.evaluate(() => {
        const h = window.__haptictwin;
        const bits = h.lastState.bodies_in_contact;
        const tints = h.bodyTints;
        return {
          bits, tints,
          emissive: tints.map((_, k) => h.bodyEmissive(k)),
          own: tints.map((_, k) => h.bodyOwnEmissive(k)),
          color: tints.map((_, k) => h.bodyColor(k)),
          ownColor: tints.map((_, k) => h.bodyOwnColor(k)),
        };
      });
    };

    // 3. contact: the body of every set bit glows, no other body is tinted 'contact'. Waiting
    // for the change from free to touching leaves the whole contact phase (the server's period,
    // seconds) for the checks and screenshots.
    await waitFor(false);
    const on = await waitFor(true);
    fs.mkdirSync(path.dirname(path.resolve(shotPath)), { recursive: true });
    await page.screenshot({ path: shotPath });
    const shotOn = await canvas.screenshot();
    const onTints = await page.evaluate(() => window.__haptictwin.bodyTints);
    on.tints.forEach((t, k) => {
      const set = ((on.bits >>> k) & 1) === 1;
      check((t === 'contact') === set, 'contact tint',
        `body ${k}: tint ${JSON.stringify(t)} with bodies_in_contact ${on.bits}`);
      if (set) {
        check(on.emissive[k].length > 0 && on.emissive[k].every((e) => e === CONTACT_HEX), 'contact tint',
          `body ${k} in contact, its materials glow ${JSON.stringify(on.emissive[k])}, not ${CONTACT_HEX}`);
      }
    });
    check(on.tints.some((t) => t === 'contact'), 'contact tint', `no body tinted for bodies_in_contact ${on.bits}`);
    // 2. the scene draws pixels
    await page.evaluate(() => window.__haptictwin.setSceneVisible(false));
    await twoFrames();
    const shotNoScene = await canvas.screenshot();
    await page.evaluate(() => window.__haptictwin.setSceneVisible(true));
    const pxOn = await pixelStats(page, dataUrl(shotOn), dataUrl(shotNoScene));
    check(pxOn.diff / pxOn.n > 0.005, 'scene drawn',
      `hiding the scene changed only ${pxOn.diff} of ${pxOn.n} pixels`);
    const still = await page.evaluate(() => window.__haptictwin.lastState.bodies_in_contact);
    check(still === on.bits, 'test timing', `the contact changed (${on.bits} -> ${still}) during the screenshots: a longer --period`);
    check(pxOn.magenta / pxOn.n > 0.001, 'contact drawn',
      `only ${pxOn.magenta} of ${pxOn.n} pixels are magenta while body ${onTints.indexOf('contact')} is in contact`);

    // 4. contact ends: every material has its own colour back
    const off = await waitFor(false);
    const offBits = off.bits;
    await twoFrames();
    const shotOff = await canvas.screenshot();
    off.tints.forEach((t, k) => {
      check(t !== 'contact', 'tint restored', `body ${k} still tinted 'contact' with bodies_in_contact 0`);
      check(JSON.stringify(off.emissive[k]) === JSON.stringify(off.own[k]), 'tint restored',
        `body ${k}: emissive ${JSON.stringify(off.emissive[k])}, its own ${JSON.stringify(off.own[k])}`);
      check(JSON.stringify(off.color[k]) === JSON.stringify(off.ownColor[k]), 'tint restored',
        `body ${k}: colour ${JSON.stringify(off.color[k])}, its own ${JSON.stringify(off.ownColor[k])}`);
    });
    const pxOff = await pixelStats(page, dataUrl(shotOff), null);
    const stillOff = await page.evaluate(() => window.__haptictwin.lastState.bodies_in_contact);
    check(stillOff === offBits, 'test timing', `the contact changed during the screenshot: a longer --period`);
    check(pxOff.magenta < 0.1 * pxOn.magenta, 'tint restored',
      `${pxOff.magenta} magenta pixels without contact, ${pxOn.magenta} with it`);
    check(pageErrors.length === 0, 'page errors', pageErrors.join(' | '));
    console.log(`contact-test OK: ${sceneMeshes} scene meshes, scene ${((100 * pxOn.diff) / pxOn.n).toFixed(1)}% of the pixels, ` +
      `bodies_in_contact ${on.bits}: tints ${JSON.stringify(on.tints)}, ${pxOn.magenta} magenta pixels; ` +
      `without contact ${pxOff.magenta}; screenshot ${shotPath}`);
  } catch (e) {
    if (page) {
      try {
        await page.screenshot({ path: shotPath, timeout: 10000 });
      } catch {
        /* none */
      }
    }
    throw e;
  } finally {
    await browser.close();
  }
}

const watchdog = setTimeout(() => {
  console.error('contact-test FAILED: timeout');
  process.exit(1);
}, 120000);
main().then(
  () => {
    clearTimeout(watchdog);
    process.exit(0);
  },
  (e) => {
    clearTimeout(watchdog);
    console.error(`contact-test FAILED: ${e instanceof CheckFailed ? e.message : e.stack ?? e}`);
    process.exit(1);
  },
);
