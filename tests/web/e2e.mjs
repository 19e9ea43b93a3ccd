// End-to-end tests of the web client: Debian's Chromium, driven by playwright-core, against a
// real `odori serve` on loopback. Usage: node e2e.mjs ODORI SOURCE_DIR ARTEFACT_DIR
//
// - an evaluator opens the invitation link, does the practice round, scores a whole generation
//   with the mouse and the keyboard, and the server holds exactly one score per candidate, even
//   though the network is cut twice on the way (once with an acknowledgement lost after the
//   server committed the score);
// - an operator creates a session in the dashboard (a routine session on a song the server does
//   not have is refused, naming it), invites an evaluator, starts it, and sees the scores arrive
//   live, then the chart, the replay and the exports;
// - both pages pass basic accessibility checks (names, contrast, focus) on a laptop and a tablet,
//   and the 1-10 buttons stay on one row on a phone 360 px wide;
// - the same link in two tabs: a score refused as a duplicate is said so and dropped, not kept
//   waiting and sent again; the last score of a generation and of the session shows as saved;
//   paused, finished and revoked screens say what is happening and show no dead controls;
// - the dashboard without a token says what is missing; its Events panel shows only the selected
//   session's events, evaluators by name; sessions are listed in natural order (s2 before s10).
// - the agreement table says what good values are and marks a statistic that means nothing;
// - pictures are asked for at the size shown times the pixel ratio and drawn at it; a legend names
//   the colours; B shows the base posture, then an imagined candidate's learned parent;
// - an evaluator reopens a scored candidate from the numbered strip (mouse and keyboard), finds
//   its choices selected, and changes its score: the export keeps both versions, one counting.
// - a routine session on music shows each routine as a <video> with the song as sound, which
//   loads, has a duration, seeks (the server answers byte ranges) and decodes its audio.
// Screenshots of both pages are written to ARTEFACT_DIR.

import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import readline from 'node:readline';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { CuttableProxy } from './cuttable_proxy.mjs';

const require = createRequire(import.meta.url);
const { chromium } = require('playwright-core');

const [odori, source, artefacts] = process.argv.slice(2);
const MUSIC = 'clicks.wav'; // in the server's music folder: routines on its beats, videos with it
if (!odori || !source || !artefacts) {
  console.error('usage: node e2e.mjs ODORI SOURCE_DIR ARTEFACT_DIR');
  process.exit(2);
}
fs.mkdirSync(artefacts, { recursive: true });
const OPERATOR = 'e2e-operator-token-0123456789';
const WAIT = { timeout: 60000 }; // a deadline for failure, not a measured time

async function startServer() {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'odori-web-'));
  const db = path.join(dir, 'odori.sqlite');
  execFileSync(odori, ['space', 'demo', '--db', db], { stdio: 'ignore' });
  const music = path.join(dir, 'music');
  fs.mkdirSync(music);
  fs.writeFileSync(path.join(music, MUSIC), clicksWav(120, 10));
  const child = spawn(odori, ['serve', '--db', db, '--port', '0', '--demo', '--operator-token', OPERATOR,
    '--web', path.join(source, 'clients', 'web'), '--music-dir', music], { stdio: ['ignore', 'pipe', 'inherit'] });
  const lines = readline.createInterface({ input: child.stdout });
  const info = {};
  for await (const line of lines) {
    const serving = line.match(/serving on (http:\/\/[^ ]+)/);
    if (serving) info.base = serving[1];
    const evaluator = line.match(/^evaluator URL: (.+)$/);
    if (evaluator) info.evaluatorUrl = evaluator[1];
    if (line.startsWith('health:')) break;
  }
  lines.on('line', () => {});
  info.port = Number(new URL(info.base).port);
  info.child = child;
  info.dir = dir;
  return info;
}

// A mono 16-bit WAV of short 1 kHz clicks on every beat: music whose beats are known.
function clicksWav(bpm, seconds, rate = 22050) {
  const n = Math.floor(seconds * rate);
  const wav = Buffer.alloc(44 + 2 * n);
  wav.write('RIFF', 0); wav.writeUInt32LE(36 + 2 * n, 4); wav.write('WAVE', 8);
  wav.write('fmt ', 12); wav.writeUInt32LE(16, 16); wav.writeUInt16LE(1, 20); wav.writeUInt16LE(1, 22);
  wav.writeUInt32LE(rate, 24); wav.writeUInt32LE(2 * rate, 28); wav.writeUInt16LE(2, 32); wav.writeUInt16LE(16, 34);
  wav.write('data', 36); wav.writeUInt32LE(2 * n, 40);
  for (let k = 0; k < seconds * bpm / 60; ++k) {
    const start = Math.floor(k * 60 / bpm * rate);
    for (let i = 0; i < 0.03 * rate && start + i < n; ++i) {
      const x = Math.sin(2 * Math.PI * 1000 * i / rate) * Math.exp(-i / (0.005 * rate));
      wav.writeInt16LE(Math.round(0.8 * 32767 * x), 44 + 2 * (start + i));
    }
  }
  return wav;
}

async function csvRows(base, session) {
  const r = await fetch(`${base}/sessions/${session}/scores.csv`, { headers: { Authorization: `Bearer ${OPERATOR}` } });
  assert.equal(r.status, 200, 'the operator can export the scores');
  const [header, ...records] = parseCsv(await r.text());
  return records.map((l) => Object.fromEntries(l.map((v, i) => [header[i], v])));
}

// RFC 4180: quoted fields may hold commas, quotes (doubled) and line breaks.
function parseCsv(text) {
  const rows = [];
  let row = [], field = '', quoted = false;
  for (let i = 0; i < text.length; ++i) {
    const c = text[i];
    if (quoted) {
      if (c === '"' && text[i + 1] === '"') { field += '"'; ++i; }
      else if (c === '"') quoted = false;
      else field += c;
    } else if (c === '"') quoted = true;
    else if (c === ',') { row.push(field); field = ''; }
    else if (c === '\n' || c === '\r') {
      if (c === '\r' && text[i + 1] === '\n') ++i;
      row.push(field); rows.push(row); row = []; field = '';
    } else field += c;
  }
  if (field || row.length) { row.push(field); rows.push(row); }
  return rows;
}

// Text against its effective background: WCAG's contrast ratio of every visible text element.
async function lowestContrast(page) {
  return page.evaluate(() => {
    const rgb = (s) => (s.match(/[\d.]+/g) || []).map(Number);
    const lum = ([r, g, b]) => {
      const f = (c) => { c /= 255; return c <= 0.03928 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4; };
      return 0.2126 * f(r) + 0.7152 * f(g) + 0.0722 * f(b);
    };
    const background = (e) => {
      for (; e; e = e.parentElement) {
        const c = rgb(getComputedStyle(e).backgroundColor);
        if (c.length === 3 || c[3] > 0) return c.slice(0, 3);
      }
      return [255, 255, 255];
    };
    let worst = { ratio: 21, text: '' };
    for (const e of document.querySelectorAll('body *')) {
      const own = [...e.childNodes].some((n) => n.nodeType === 3 && n.textContent.trim());
      if (!own || !e.getClientRects().length || getComputedStyle(e).visibility === 'hidden') continue;
      if (e.closest('[hidden]') || e.closest('svg')) continue;
      const a = lum(rgb(getComputedStyle(e).color)), b = lum(background(e));
      const ratio = (Math.max(a, b) + 0.05) / (Math.min(a, b) + 0.05);
      if (ratio < worst.ratio) worst = { ratio, text: e.textContent.trim().slice(0, 40) };
    }
    return worst;
  });
}

async function unnamedControls(page) {
  return page.evaluate(() => [...document.querySelectorAll('button, input, select, textarea')]
    .filter((e) => e.getClientRects().length && e.type !== 'hidden')
    .filter((e) => !(e.getAttribute('aria-label') || e.textContent.trim() || e.labels?.length || e.title || e.placeholder))
    .map((e) => e.outerHTML.slice(0, 80)));
}

async function checkAccessibility(page, what) {
  const contrast = await lowestContrast(page);
  assert.ok(contrast.ratio >= 4.5, `${what}: text "${contrast.text}" has contrast ${contrast.ratio.toFixed(2)} < 4.5`);
  assert.deepEqual(await unnamedControls(page), [], `${what}: every control has a name`);
  // A live page may replace the focused control as it renders the next event, which drops focus
  // back to the body; a person would press Tab again, and so does the check (a few times at most).
  let outline = 'body';
  for (let press = 0; press < 5 && outline === 'body'; ++press) {
    await page.keyboard.press('Tab');
    outline = await page.evaluate(() => {
      const s = getComputedStyle(document.activeElement);
      return document.activeElement === document.body ? 'body' : `${s.outlineStyle} ${s.outlineWidth}`;
    });
  }
  assert.ok(outline !== 'body' && !outline.startsWith('none'), `${what}: the focused control shows a focus ring (${outline})`);
  const overflow = await page.evaluate(() => document.scrollingElement.scrollWidth - window.innerWidth);
  assert.ok(overflow <= 1, `${what}: nothing sticks out sideways (${overflow}px)`);
}

async function until(condition, what) {
  for (let i = 0; i < 600; ++i) {
    if (await condition()) return;
    await new Promise((resolve) => setTimeout(resolve, 100));
  }
  throw new Error(`never happened: ${what}`);
}

const dotsIn = (page, kind) => page.locator(`#strip .dot.${kind}`).count();

// Records, in the page, what the evaluator sees each time the notice or the strip changes:
// a state that lasts only until the next generation arrives cannot be missed by polling.
async function recordScreens(page) {
  await page.evaluate(() => {
    window.screens = [];
    const notice = document.getElementById('notice');
    const strip = document.getElementById('strip');
    const look = () => window.screens.push({
      notice: notice.hidden ? '' : notice.textContent,
      saved: strip.querySelectorAll('.dot.saved').length,
    });
    const observer = new MutationObserver(look);
    for (const node of [notice, strip])
      observer.observe(node, { attributes: true, childList: true, subtree: true, characterData: true });
  });
}
const screensSeen = (page) => page.evaluate(() => window.screens);

async function evaluatorScoresAGeneration(browser, server) {
  const proxy = new CuttableProxy(server.port);
  const proxyPort = await proxy.listen();
  const link = server.evaluatorUrl.replace(`:${server.port}/`, `:${proxyPort}/`);
  const context = await browser.newContext({ viewport: { width: 1280, height: 860 } });
  const page = await context.newPage();
  await page.goto(link);
  await page.locator('#connection[data-state="online"]').waitFor(WAIT);

  // The practice round: two learned postures, scored with the keyboard, not sent.
  await page.locator('#banner:not([hidden])').waitFor(WAIT);
  assert.match(await page.locator('#progress').textContent(), /Practice 1 of 2/);
  for (let i = 0; i < 2; ++i) {
    await page.keyboard.press('5');
    await page.keyboard.press('6');
    await page.keyboard.press('Enter');
  }
  await page.waitForFunction(() => !window.odori.state.practicing, null, WAIT);
  const total = await page.locator('#strip .dot').count();
  assert.equal(total, 8, 'the demo generation gives this evaluator 8 candidates');
  assert.equal(await dotsIn(page, 'saved'), 0, 'practice scores are not counted');

  // Each criterion says what it means (the paper's two have descriptions by default).
  const definitions = await page.locator('#criteria .definition').allTextContents();
  assert.equal(definitions.length, 2, 'both criteria are described');
  assert.match(definitions[0], /base posture/);

  // Views switch with the arrow keys.
  const before = await page.locator('#candidate').getAttribute('src');
  await page.keyboard.press('ArrowRight');
  assert.notEqual(await page.locator('#candidate').getAttribute('src'), before, 'ArrowRight shows another view');
  assert.equal(await page.locator('.view[aria-selected="true"]').textContent(), 'front');
  await page.keyboard.press('ArrowLeft');

  // B puts the base posture beside the candidate, in the same view; the button does the same.
  assert.equal(await page.locator('#base-figure').isVisible(), false);
  await page.keyboard.press('b');
  await page.locator('#base-figure').waitFor({ state: 'visible', ...WAIT });
  assert.match(await page.locator('#base').getAttribute('src'), /\.base\.png\?/);
  await page.waitForFunction(() => {
    const img = document.getElementById('base');
    return img.complete && img.naturalWidth > 0;
  }, null, WAIT);
  await page.keyboard.press('ArrowRight');
  assert.match(await page.locator('#base').getAttribute('src'), /view=front/, 'the base posture follows the view');
  await page.keyboard.press('ArrowLeft');
  const boxes = await page.evaluate(() => ['base', 'candidate'].map((id) => {
    const r = document.getElementById(id).getBoundingClientRect();
    return [Math.round(r.top), Math.round(r.width)];
  }));
  assert.deepEqual(boxes[0], boxes[1], 'side by side, the same size');
  const shown = await page.evaluate(() => window.odori.state.current);
  assert.match(await page.locator('#base').getAttribute('src'), new RegExp(`frame=${shown.candidate}`),
    'the base posture is framed as the candidate beside it is');
  await page.screenshot({ path: path.join(artefacts, 'evaluator-compare.png') });
  if (shown.parent_image) {
    // An imagined candidate: the button (as B) goes on to the learned posture it came from.
    await page.locator('#compare').click();
    await page.locator('#base-caption', { hasText: 'Learned parent' }).waitFor(WAIT);
    assert.match(await page.locator('#base').getAttribute('src'), new RegExp(`\\.parent-${shown.candidate}\\.png\\?`));
    await page.waitForFunction(() => {
      const img = document.getElementById('base');
      return img.complete && img.naturalWidth > 0;
    }, null, WAIT);
    await page.screenshot({ path: path.join(artefacts, 'evaluator-parent.png') });
  }
  await page.locator('#compare').click();
  assert.equal(await page.locator('#base-figure').isVisible(), false, 'the button puts it away again');

  // The picture is asked for at the size it is shown (this screen's pixel ratio is 1), and a
  // legend names the colours the renderer uses.
  const asked = await page.evaluate(() => {
    const img = document.getElementById('candidate');
    const u = new URL(img.src);
    return { w: u.searchParams.get('w'), h: u.searchParams.get('h'), css: img.getBoundingClientRect().width };
  });
  assert.equal(asked.w, asked.h);
  assert.ok(Number(asked.w) >= asked.css && Number(asked.w) < asked.css * 1.6,
    `a picture shown ${asked.css}px wide is asked for at ${asked.w}px`);
  assert.ok(await page.locator('#legend').isVisible(), 'the legend is shown beside the picture');
  const legend = await page.locator('#legend li:visible').allTextContents();
  for (const name of ['left side', 'right side', 'limbs changed from the base posture', 'their joints', 'eyes'])
    assert.ok(legend.some((t) => t.includes(name)), `the legend names ${name} (${legend})`);

  let scored = 0;
  const byMouse = async (retention, innovation, comment) => {
    await page.locator(`button.value[data-criterion="basic feature retention"][data-value="${retention}"]`).click();
    await page.locator(`button.value[data-criterion="innovation"][data-value="${innovation}"]`).click();
    if (comment) await page.locator('#comment').fill(comment);
    await page.locator('#submit').click();
    ++scored;
  };
  const byKeyboard = async (retention, innovation) => {
    await page.keyboard.press(String(retention % 10));
    await page.keyboard.press(String(innovation % 10));
    await page.keyboard.press('Enter');
    ++scored;
  };
  const savedCount = async (n) => page.waitForFunction((k) => document.querySelectorAll('#strip .dot.saved').length === k, n, WAIT);

  await byMouse(8, 3, 'clean lines, a bit stiff');
  await savedCount(1);
  assert.match(await page.locator('#status').textContent(), /Saved/, 'the page says the server has the score');
  await byKeyboard(7, 4);
  await savedCount(2);
  // A comment a spreadsheet would run as a formula (CSV injection).
  await byMouse(10, 2, '=HYPERLINK("http://x","y")');
  await savedCount(3);

  // The network goes away: the page says so, and scores wait in its outbox.
  proxy.cut();
  await page.locator('#connection[data-state="offline"]').waitFor(WAIT);
  assert.match(await page.locator('#connection').textContent(), /Offline/);
  await byKeyboard(6, 6);
  await byMouse(5, 9);
  assert.equal(await dotsIn(page, 'pending'), 2, 'two scores wait for the server');
  assert.equal(await dotsIn(page, 'saved'), 3);
  // Three saved and two waiting: the candidate shown is the sixth, not the fourth.
  assert.match(await page.locator('#progress').textContent(), /^6 of 8 /, 'the header gives the place of the candidate shown');
  await page.screenshot({ path: path.join(artefacts, 'evaluator-offline.png') });
  proxy.restore();
  await savedCount(5);
  assert.equal(await dotsIn(page, 'pending'), 0);
  // A dot turns saved on the score.accepted event, which may come just before the reply that
  // empties the outbox: wait for that too, or the cut below could swallow it.
  await until(async () => (await page.evaluate(() => window.odori.state.outbox.size)) === 0,
    'every sent score is acknowledged');

  // An acknowledgement lost after the commit: the page resends under the same score_id.
  proxy.swallow();
  await byKeyboard(9, 1);
  await until(async () => (await csvRows(server.base, 's1')).length === 6, 'the server commits the sixth score');
  assert.equal(await page.evaluate(() => window.odori.state.outbox.size), 1, 'the page has no acknowledgement yet');
  proxy.cut();
  await page.locator('#connection[data-state="offline"]').waitFor(WAIT);
  proxy.restore();
  await savedCount(6);

  // A reload in the middle keeps the place.
  await page.reload();
  await page.locator('#connection[data-state="online"]').waitFor(WAIT);
  await savedCount(6);
  await page.screenshot({ path: path.join(artefacts, 'evaluator.png') });
  // The last score finishes the generation, and this evaluator is the whole panel: the page says
  // every candidate is scored, then shows the next generation by itself.
  await recordScreens(page);
  await byKeyboard(4, 8);
  await byMouse(3, 10);
  await page.locator('#progress', { hasText: 'generation 1 of 0–2' }).waitFor(WAIT);
  const screens = await screensSeen(page);
  const done = screens.some((s) => s.saved === 8 && /scored every candidate/.test(s.notice));
  assert.ok(done, `the page said the generation was done (it showed ${JSON.stringify(screens.slice(-4))})`);
  assert.equal(scored, 8);

  const rows = await csvRows(server.base, 's1');
  assert.equal(rows.length, 8, 'the server has exactly one score per candidate');
  assert.equal(new Set(rows.map((r) => r.candidate)).size, 8, 'no candidate is scored twice');
  const first = rows.find((r) => r.comment && r.comment.includes('clean lines'));
  assert.ok(first, 'the comment reached the server');
  const formula = rows.find((r) => r.comment.includes('HYPERLINK'));
  assert.equal(formula.comment, `'=HYPERLINK("http://x","y")`, 'a formula is written as text, an apostrophe first');

  // A tablet: the same page, readable and usable.
  const tablet = await browser.newContext({ viewport: { width: 820, height: 1180 }, hasTouch: true });
  const tabletPage = await tablet.newPage();
  await tabletPage.goto(link);
  await tabletPage.locator('#connection[data-state="online"]').waitFor(WAIT);
  await checkAccessibility(tabletPage, 'evaluator page on a tablet');
  await tablet.close();

  // A phone 360 px wide: each criterion's 1-10 buttons on one row, nothing sticking out.
  // Its screen has three device pixels to a CSS pixel: the picture is asked for, and drawn, that
  // much larger, rounded up to one of the sizes the server keeps.
  const phone = await browser.newContext({ viewport: { width: 360, height: 740 }, hasTouch: true, deviceScaleFactor: 3 });
  const phonePage = await phone.newPage();
  await phonePage.goto(link);
  await phonePage.locator('#stage button.value').first().waitFor({ state: 'visible', ...WAIT });
  const rowsOfButtons = await phonePage.evaluate(() => [...document.querySelectorAll('#criteria .values')]
    .map((g) => new Set([...g.querySelectorAll('button.value')].map((b) => Math.round(b.getBoundingClientRect().top))).size));
  assert.deepEqual(rowsOfButtons, [1, 1], `each criterion's buttons on one row at 360 px (rows: ${rowsOfButtons})`);
  const sideways = await phonePage.evaluate(() => document.scrollingElement.scrollWidth - window.innerWidth);
  assert.ok(sideways <= 1, `nothing sticks out sideways at 360 px (${sideways}px)`);
  await phonePage.waitForFunction(() => {
    const img = document.getElementById('candidate');
    return img.complete && img.naturalWidth > 0;
  }, null, WAIT);
  const sharp = await phonePage.evaluate(() => {
    const img = document.getElementById('candidate');
    return { css: img.getBoundingClientRect().width, w: Number(new URL(img.src).searchParams.get('w')), natural: img.naturalWidth };
  });
  const steps = [240, 320, 480, 640, 800, 960, 1280, 1600];
  assert.equal(sharp.w, steps.find((step) => step >= Math.ceil(sharp.css * 3)),
    `shown ${sharp.css} CSS px wide at a pixel ratio of 3, asked for at ${sharp.w}`);
  assert.equal(sharp.natural, sharp.w, 'the server drew it at the size asked for');
  await phonePage.screenshot({ path: path.join(artefacts, 'evaluator-phone.png') });
  await phone.close();
  await context.close();
  await proxy.close();
}

async function operatorWatchesLive(browser, server) {
  const context = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
  const dashboard = await context.newPage();
  await dashboard.goto(`${server.base}/operator.html#token=${OPERATOR}`);
  await dashboard.locator('#connection[data-state="online"]').waitFor(WAIT);
  assert.ok(!dashboard.url().includes(OPERATOR), 'the token leaves the address bar');
  await checkAccessibility(dashboard, 'dashboard');

  // A routine session on a song the server does not have: the form says which.
  await dashboard.locator('#c-routines').check();
  await dashboard.locator('#c-music').fill('no-such-song.wav');
  await dashboard.locator('#create button[type="submit"]').click();
  await dashboard.locator('#create-status.error', { hasText: 'no-such-song.wav' }).waitFor(WAIT);
  await dashboard.locator('#c-music').fill('');
  await dashboard.locator('#c-routines').uncheck();

  // Create a session in the form.
  await dashboard.locator('#c-population').fill('4');
  await dashboard.locator('#c-generations').fill('2');
  await dashboard.locator('#c-seed').fill('7');
  await dashboard.locator('#c-machine').check();
  await dashboard.locator('#create button[type="submit"]').click();
  await dashboard.locator('#create-status', { hasText: 'Created s2' }).waitFor(WAIT);
  await dashboard.locator('#detail h2', { hasText: 'Session s2' }).waitFor(WAIT);

  // Invite an evaluator and start.
  await dashboard.locator('#invite-name').fill('Ms. Tanaka');
  await dashboard.locator('#invite-name').press('Enter');
  const linkInput = dashboard.locator('.invites input');
  await linkInput.waitFor(WAIT);
  const link = await linkInput.inputValue();
  assert.match(link, /\/\?token=/);
  // On the panel before she opens her link.
  await dashboard.locator('tr[data-invite] td', { hasText: 'Ms. Tanaka' }).waitFor(WAIT);
  assert.match(await dashboard.locator('tr[data-invite]').innerText(), /has not opened the link/);
  const invite = await dashboard.evaluate(() => window.odori.state.invites.s2[0].invite);
  // The server keeps who is invited: another browser's dashboard lists her too.
  const elsewhere = await (await browser.newContext({ viewport: { width: 1400, height: 1000 } })).newPage();
  await elsewhere.goto(`${server.base}/operator.html#token=${OPERATOR}`);
  await elsewhere.locator('#sessions button', { hasText: 's2 ·' }).click();
  await elsewhere.locator(`tr[data-invite="${invite}"] td`, { hasText: 'Ms. Tanaka' }).waitFor(WAIT);
  assert.match(await elsewhere.locator(`tr[data-invite="${invite}"]`).innerText(), /invited at .*has not opened the link/);
  await elsewhere.context().close();
  await dashboard.locator('button[data-action="start"]').click();
  await dashboard.locator('#detail .phase.running').waitFor(WAIT);

  // The evaluator scores; the dashboard shows each score as it arrives.
  const evaluator = await (await browser.newContext()).newPage();
  await evaluator.goto(link);
  await evaluator.locator('#connection[data-state="online"]').waitFor(WAIT);
  await dashboard.locator('tr[data-evaluator] td', { hasText: 'Ms. Tanaka' }).waitFor(WAIT);
  // The first bred generation is varied: fewer candidates (3 of 4), some bred far.
  for (let generation = 0; generation < 2; ++generation) {
    for (let i = 1; i <= (generation === 0 ? 4 : 3); ++i) {
      await evaluator.locator('#stage:not([hidden]) #submit').waitFor(WAIT);
      await evaluator.keyboard.press(String(2 + i));
      await evaluator.keyboard.press(String(9 - i - generation));
      await evaluator.keyboard.press('Enter');
      const n = generation * 4 + i;
      await dashboard.locator('#score-total', { hasText: `${n} scores in all` }).waitFor(WAIT);
      if (generation === 0 && i === 2) {
        await dashboard.locator('tr[data-evaluator] td', { hasText: '2 of 4' }).waitFor(WAIT);
        await dashboard.screenshot({ path: path.join(artefacts, 'dashboard.png'), fullPage: true });
      }
    }
  }
  await dashboard.locator('#detail .phase.finished').waitFor(WAIT);
  await dashboard.locator('svg.chart').waitFor(WAIT);
  // The Events panel names her as the operator did, never by her hashed id.
  const events = await dashboard.locator('#events').innerText();
  assert.match(events, /score\.accepted Ms\. Tanaka g0c/, 'events name the evaluator');
  assert.ok(!events.includes(invite), 'events never show the evaluator\'s hashed id');

  // Another session's events (s1 is paused and resumed) reach the dashboard, which follows s1
  // too, but are not listed among s2's.
  call(server, 'session.control', { session: 's1', action: 'pause' });
  call(server, 'session.control', { session: 's1', action: 'resume' });
  await until(() => dashboard.evaluate(() => window.odori.state.events.of('s1').some((e) => e.name === 'session.resumed')),
    'the dashboard receives s1\'s events');
  const shown = await dashboard.locator('#events').innerText();
  assert.ok(!/session\.(paused|resumed)/.test(shown), `s2's Events panel lists no event of s1 (${shown.slice(0, 200)})`);
  // The machine evaluator learned from the first generation and was measured on the second.
  await dashboard.locator('.machine tr[data-generation="1"]').waitFor(WAIT);
  assert.match(await dashboard.locator('.machine tr[data-generation="0"]').innerText(), /4 \/ — \(learning\)/);
  const second = await dashboard.locator('.machine tr[data-generation="1"]').innerText();
  assert.match(second, /\d\.\d\d/, 'its error on the second generation is shown');
  assert.match(second, /1 \(varied\)/, 'the first bred generation is said to be varied');
  // Trust is earned as a panel member earns it: the table says against whom it is measured.
  assert.match(await dashboard.locator('.machine h3').innerText(), /as well as a typical member does/);
  assert.match(await dashboard.locator('.machine thead').innerText(), /Agreement, fitness \(α\)\s+Typical member, fitness \(α\)\s+Confidence/);

  // Replay the finished session generation by generation.
  await dashboard.locator('button', { hasText: 'Replay generations' }).click();
  await dashboard.locator('#replay h2', { hasText: 'generation 0 of 0–1' }).waitFor(WAIT);
  await dashboard.locator('#replay button', { hasText: 'Next' }).click();
  await dashboard.locator('#replay h2', { hasText: 'generation 1 of 0–1' }).waitFor(WAIT);
  assert.equal(await dashboard.locator('#replay figure').count(), 3);
  await dashboard.screenshot({ path: path.join(artefacts, 'dashboard-replay.png'), fullPage: true });

  // A routine danced in physics: its video and balance report.
  await dashboard.locator('#routines button[data-routine="tap_phrase_b"]').click();
  await dashboard.locator('#balance-verdict').waitFor(WAIT);
  assert.match(await dashboard.locator('#balance-verdict').textContent(), /Stayed balanced|Fell at/);
  await dashboard.waitForFunction(() => {
    const img = document.querySelector('#routine-shown img');
    return img && img.complete && img.naturalWidth === 360;
  }, null, WAIT);

  // Exports download.
  const [download] = await Promise.all([
    dashboard.waitForEvent('download', WAIT),
    dashboard.locator('button', { hasText: 'Export CSV' }).click(),
  ]);
  const csv = parseCsv(fs.readFileSync(await download.path(), 'utf8'));
  assert.equal(csv.length, 1 + 7, 'the CSV export holds the 7 scores');

  // Close asks first: dismissed, the session runs on; accepted, it closes.
  await dashboard.locator('#sessions button', { hasText: 's1 ·' }).click();
  await dashboard.locator('#detail h2', { hasText: 'Session s1' }).waitFor(WAIT);
  await dashboard.locator('#detail .phase.running').waitFor(WAIT);
  let asked = '';
  dashboard.once('dialog', (d) => { asked = d.message(); d.dismiss(); });
  await dashboard.locator('button[data-action="close"]').click();
  await until(async () => asked !== '', 'Close asks for confirmation');
  assert.match(asked, /Close session s1\?/);
  assert.equal(call(server, 'session.get', { session: 's1' }).phase, 'running', 'a dismissed Close changes nothing');
  dashboard.once('dialog', (d) => d.accept());
  await dashboard.locator('button[data-action="close"]').click();
  await dashboard.locator('#detail .phase.closed').waitFor(WAIT);
  await context.close();
}

// The dashboard and the evaluator page opened without a token say what is missing, and
// nothing on them fails.
async function pagesWithoutAToken(browser, server) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 860 } });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`${server.base}/operator.html`);
  await page.locator('#login-token').waitFor(WAIT);
  assert.match(await page.locator('#connection').textContent(), /needs the operator token/);
  assert.match(await page.locator('.login').innerText(), /needs the operator token/);
  await page.goto(`${server.base}/`);
  await page.locator('#notice:not([hidden])').waitFor(WAIT);
  assert.match(await page.locator('#notice').textContent(), /needs an invitation link/);
  assert.match(await page.locator('#connection').textContent(), /needs an invitation link/);
  assert.equal(await page.locator('#stage').isVisible(), false, 'no controls to use');
  assert.deepEqual(errors, [], 'no script error');
  await context.close();
}

// One evaluator with the same link open in two tabs, both scoring the same candidate; then the
// session to its end, with a pause on the way and the link revoked after.
async function sameLinkInTwoTabs(browser, server) {
  const space = call(server, 'space.list', {}).spaces[0];
  const limbs = space.limbs.filter((l) => l.free && l.elements > 1).map((l) => l.limb);
  const session = call(server, 'session.create', { space: space.space, limbs, population: 3, generations: 2, seed: 5 }).session;
  call(server, 'session.control', { session, action: 'start' });
  const invite = call(server, 'invite.create', { session, name: 'two tabs' });
  const context = await browser.newContext({ viewport: { width: 1280, height: 860 } });
  const a = await context.newPage();
  const b = await context.newPage();
  // Tab B's WebSocket goes through the test, which can hold back what the server sends it
  // (so that B has not heard of A's score when it submits its own) and sees what B sends.
  const toB = { holding: false, held: [], sent: [], socket: null };
  await b.routeWebSocket(/\/ws$/, (ws) => {
    const upstream = ws.connectToServer();
    toB.socket = ws;
    ws.onMessage((m) => { toB.sent.push(JSON.parse(m)); upstream.send(m); });
    upstream.onMessage((m) => { if (toB.holding) toB.held.push(m); else ws.send(m); });
  });
  for (const page of [a, b]) {
    await page.goto(invite.url);
    await page.locator('#stage button.value').first().waitFor({ state: 'visible', ...WAIT });
  }
  const shownIn = (page) => page.evaluate(() => window.odori.state.current.candidate);
  const first = await shownIn(a);
  assert.equal(await shownIn(b), first, 'both tabs show the same candidate');
  const score = async (page, x, y) => {
    await page.keyboard.press(String(x));
    await page.keyboard.press(String(y));
    await page.keyboard.press('Enter');
  };

  // A scores it; B, not knowing, scores it too.
  toB.holding = true;
  await score(a, 7, 8);
  await until(async () => (await a.evaluate(() => window.odori.state.outbox.size)) === 0, 'A\'s score is acknowledged');
  await score(b, 4, 4);
  await until(async () => toB.held.some((m) => JSON.parse(m).type === 'error'), 'the server refuses B\'s score');
  toB.holding = false;
  for (const m of toB.held.splice(0)) toB.socket.send(m);
  await until(async () => (await b.evaluate(() => window.odori.state.outbox.size)) === 0,
    'tab B drops the refused duplicate from its outbox');
  const status = await b.locator('#status').textContent();
  assert.match(status, new RegExp(`already scored ${first}`), `B says why its score was not counted (${status})`);
  assert.ok(!/resume/.test(status), 'B does not promise to send it when the session resumes');
  assert.ok(!/waiting for the server/.test(await b.locator('#progress').textContent()), 'nothing waits');
  assert.equal(await b.locator(`#strip .dot.saved[data-candidate="${first}"]`).count(), 1, 'B shows it saved');
  // A reload sends nothing again.
  toB.sent.length = 0;
  await b.reload();
  await b.locator('#connection[data-state="online"]').waitFor(WAIT);
  assert.deepEqual(toB.sent.filter((m) => m.type === 'score.submit'), [],
    `B sends no score after a reload (it sent ${JSON.stringify(toB.sent)})`);
  const rows = await csvRows(server.base, session);
  assert.deepEqual(rows.map((r) => [r.candidate, r['basic feature retention']]), [[first, '7']], 'A\'s score alone stands');
  await b.close();

  // The rest of generation 0 from A; then a pause: the page says so and offers nothing to press.
  for (let i = 0; i < 2; ++i) await score(a, 5, 6);
  await a.locator('#progress', { hasText: 'generation 1 of 0–1' }).waitFor(WAIT);
  call(server, 'session.control', { session, action: 'pause' });
  await a.locator('#notice', { hasText: 'paused' }).waitFor(WAIT);
  assert.equal(await a.locator('#stage').isVisible(), false, 'paused: no scoring controls');
  assert.equal(await a.locator('button.value:visible, #submit:visible').count(), 0, 'paused: no button that does nothing');
  await a.screenshot({ path: path.join(artefacts, 'evaluator-paused.png') });
  call(server, 'session.control', { session, action: 'resume' });
  await a.locator('#stage button.value').first().waitFor({ state: 'visible', ...WAIT });

  // The last score of the session shows as saved on the finished screen.
  let last = '';
  for (let i = 0; i < 3; ++i) {
    last = await shownIn(a);
    await score(a, 6, 3);
  }
  await a.locator('#notice', { hasText: 'finished' }).waitFor(WAIT);
  await a.locator('#notice', { hasText: `Saved: the server has your score for ${last}` }).waitFor(WAIT);
  assert.equal(await a.locator('#stage').isVisible(), false, 'finished: the last candidate is not left on screen');
  assert.equal(await a.locator('button.value[aria-checked="true"]:visible').count(), 0, 'no choice stays selected');
  assert.equal(await a.locator('#strip .dot.saved').count(), 3, 'every dot of the last generation is saved');
  await a.screenshot({ path: path.join(artefacts, 'evaluator-finished.png') });

  // The link revoked: the page says it no longer works and shows nothing else.
  call(server, 'invite.revoke', { session, invite: invite.invite });
  await a.locator('#notice', { hasText: 'no longer works' }).waitFor(WAIT);
  assert.equal(await a.locator('#stage').isVisible(), false);
  assert.equal(await a.locator('#strip .dot').count(), 0, 'revoked: no progress dots');
  await context.close();
}

// An evaluator changes its mind: the numbered strip opens a scored candidate with the choices
// given before, and submitting sends a revision that replaces that score (the export keeps
// both versions, marks the one that counts); the strip works from the keyboard too.
async function evaluatorRevisesAScore(browser, server) {
  const space = call(server, 'space.list', {}).spaces[0];
  const limbs = space.limbs.filter((l) => l.free && l.elements > 1).map((l) => l.limb);
  // A panel of two: the generation stays open after this evaluator has scored all of it.
  const session = call(server, 'session.create', { space: space.space, limbs, population: 3, generations: 1, seed: 11, panel: 2 }).session;
  call(server, 'session.control', { session, action: 'start' });
  const invite = call(server, 'invite.create', { session, name: 'second thoughts' });
  const context = await browser.newContext({ viewport: { width: 1280, height: 860 } });
  const page = await context.newPage();
  await page.goto(invite.url);
  await page.locator('#stage button.value').first().waitFor({ state: 'visible', ...WAIT });
  const order = await page.evaluate(() => window.odori.state.items.map((c) => c.candidate));
  for (const v of [5, 6, 7]) {
    await page.keyboard.press(String(v));
    await page.keyboard.press(String(v));
    await page.keyboard.press('Enter');
  }
  await page.locator('#notice', { hasText: 'scored every candidate' }).waitFor(WAIT);
  assert.deepEqual(await page.locator('#strip button.dot').allInnerTexts(), ['1', '2', '3'], 'the candidates are numbered');
  assert.equal(await page.locator('#strip button.dot.saved').count(), 3);

  // With the mouse: the first one opens with its choices, a change replaces its score.
  await page.locator(`#strip button[data-candidate="${order[0]}"]`).click();
  await page.locator('#stage:not([hidden]) #submit', { hasText: 'Submit changed score' }).waitFor(WAIT);
  assert.equal(await page.locator('#item-title').textContent(), `Candidate ${order[0]}`);
  assert.equal(await page.locator('button.value[aria-checked="true"]').count(), 2, 'its two choices are selected');
  assert.deepEqual(await page.locator('button.value[aria-checked="true"]').evaluateAll((b) => b.map((x) => x.dataset.value)),
    ['5', '5'], 'the choices given before are selected');
  await page.screenshot({ path: path.join(artefacts, 'evaluator-revising.png') });
  await page.keyboard.press('9');
  await page.keyboard.press('2');
  await page.keyboard.press('Enter');
  await page.locator('#notice', { hasText: `changed score for ${order[0]}` }).waitFor(WAIT);
  await until(async () => (await page.evaluate(() => window.odori.state.outbox.size)) === 0, 'the revision is acknowledged');

  // With the keyboard: the second one opens with Enter, Escape keeps its score.
  await page.locator(`#strip button[data-candidate="${order[1]}"]`).focus();
  await page.keyboard.press('Enter');
  await page.locator('#stage:not([hidden]) #submit', { hasText: 'Submit changed score' }).waitFor(WAIT);
  assert.deepEqual(await page.locator('button.value[aria-checked="true"]').evaluateAll((b) => b.map((x) => x.dataset.value)),
    ['6', '6'], 'the keyboard opens it with its choices too');
  await page.keyboard.press('Escape');
  await page.locator('#notice', { hasText: 'scored every candidate' }).waitFor(WAIT);
  await checkAccessibility(page, 'evaluator page with numbered candidates');

  // The export: both versions of the first score, with times, the latest the one that counts.
  const rows = await csvRows(server.base, session);
  const first = rows.filter((r) => r.candidate === order[0]);
  assert.deepEqual(first.map((r) => [r['basic feature retention'], r.latest, r.revises !== '']),
    [['5', '0', false], ['9', '1', true]], `both versions, the revision counting (${JSON.stringify(first)})`);
  assert.ok(first.every((r) => r.stored_at), 'each version has its time');
  assert.equal(rows.filter((r) => r.candidate === order[1]).length, 1, 'Escape sent nothing');
  const got = call(server, 'session.get', { session });
  assert.equal(got.evaluators[0].scores, 3, 'the revised score is counted once');
  await context.close();
}

// Two simulated evaluators score a small session: the agreement table says what good values
// are, and an ICC over too few candidates is not meaningful, not a number to trust.
async function agreementSaysWhatItMeans(browser, server) {
  const space = call(server, 'space.list', {}).spaces[0];
  const limbs = space.limbs.filter((l) => l.free && l.elements > 1).map((l) => l.limb);
  const session = call(server, 'session.create', { space: space.space, limbs, population: 3, generations: 1, seed: 9, panel: 2 }).session;
  call(server, 'session.control', { session, action: 'start' });
  const env = { ...process.env, ODORI_URL: `${server.base.replace('http://', 'ws://')}/ws`, ODORI_OPERATOR_TOKEN: OPERATOR };
  execFileSync(odori, ['bots', '--session', session, '--count', '2', '--seed', '4'], { env, stdio: 'ignore' });
  const context = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
  const dashboard = await context.newPage();
  await dashboard.goto(`${server.base}/operator.html#token=${OPERATOR}`);
  await dashboard.locator('#connection[data-state="online"]').waitFor(WAIT);
  await dashboard.locator('#sessions button', { hasText: `${session} ·` }).click();
  await dashboard.locator('#detail h2', { hasText: `Session ${session}` }).waitFor(WAIT);
  const stats = call(server, 'session.get', { session }).agreement[0].statistics['innovation'];
  assert.equal(stats.icc_candidates, 3, 'both scored the same three candidates');
  assert.notEqual(stats.icc_average, null, 'the server computed an ICC');
  const row = dashboard.locator('#agreement tbody tr').first();
  assert.match(await row.innerText(), /not meaningful/, 'an ICC over three candidates is not meaningful');
  assert.match(await dashboard.locator('#agreement-guide').innerText(), /0\.80 or more is reliable/);
  await context.close();
}

// Sessions are listed in natural order (s2 before s10), and a long name stays one line.
async function sessionsInNaturalOrder(browser, server) {
  const space = call(server, 'space.list', {}).spaces[0];
  const limbs = space.limbs.filter((l) => l.free && l.elements > 1).map((l) => l.limb);
  while (call(server, 'session.list', {}).sessions.length < 11)
    call(server, 'session.create', { space: space.space, limbs, population: 2, generations: 1, seed: 1 });
  const context = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
  const dashboard = await context.newPage();
  await dashboard.goto(`${server.base}/operator.html#token=${OPERATOR}`);
  await dashboard.locator('#connection[data-state="online"]').waitFor(WAIT);
  await dashboard.locator('#sessions button', { hasText: 's11 ·' }).waitFor(WAIT);
  const ids = (await dashboard.locator('#sessions button > span:first-child').allTextContents()).map((t) => t.split(' ')[0]);
  const natural = [...ids].sort((x, y) => Number(x.slice(1)) - Number(y.slice(1)));
  assert.deepEqual(ids, natural, 'sessions in natural order');
  const heights = () => dashboard.evaluate(() => [...document.querySelectorAll('#sessions button')].map((e) => e.getBoundingClientRect().height));
  const before = await heights();
  await dashboard.evaluate(() => {
    document.querySelector('#sessions button > span').textContent = 's1 · a space whose name is much longer than the list is wide';
  });
  const after = await heights();
  assert.equal(after[0], before[1], `a long name keeps its button one line high (${after[0]} px against ${before[1]} px)`);
  const pill = await dashboard.evaluate(() => {
    const p = document.querySelector('#sessions .phase').getBoundingClientRect();
    return { width: p.width, height: p.height };
  });
  assert.ok(pill.height < 2 * 16 && pill.width > pill.height, `the phase stays a pill (${JSON.stringify(pill)})`);
  await dashboard.locator('#sessions').screenshot({ path: path.join(artefacts, 'dashboard-sessions.png') });
  await context.close();
}

// A request to the server through `odori client call`, as the operator.
function call(server, type, fields) {
  const env = { ...process.env, ODORI_URL: `${server.base.replace('http://', 'ws://')}/ws`, ODORI_OPERATOR_TOKEN: OPERATOR };
  return JSON.parse(execFileSync(odori, ['client', 'call', type, JSON.stringify(fields)], { env }).toString()).result;
}

// A posture session the command-line bots score to its end: it leaves scored postures in the
// space to compose routines from. Returns the space.
function scoredPostures(call, env) {
  const space = call('space.list', {}).spaces[0];
  const limbs = space.limbs.filter((l) => l.free && l.elements > 1).map((l) => l.limb);
  const postures = call('session.create', { space: space.space, limbs, population: 3, generations: 1, seed: 2 }).session;
  call('session.control', { session: postures, action: 'start' });
  execFileSync(odori, ['bots', '--session', postures, '--count', '1', '--seed', '3'], { env, stdio: 'ignore' });
  return space;
}

// A routine session of scored postures (`routines` its settings), started, and an evaluator's
// page open on it once the server has danced its first routines in physics.
async function judgeRoutines(browser, call, env, seed, routines) {
  const space = scoredPostures(call, env);
  const session = call('session.create', { space: space.space, population: 2, generations: 1, seed, routines }).session;
  call('session.control', { session, action: 'start' });
  const invite = call('invite.create', { session, name: 'routine judge' });
  const context = await browser.newContext({ viewport: { width: 1280, height: 860 } });
  const page = await context.newPage();
  await page.goto(invite.url);
  await page.locator('#connection[data-state="online"]').waitFor(WAIT);
  // The server dances each routine in physics before anyone sees it; each one that stands
  // joins the page as it does.
  await page.locator('#strip .dot').first().waitFor(WAIT);
  return { session, context, page };
}

// An evaluator watches a routine session on music: each routine is a <video> with the song as
// sound (MP4, H.264 and AAC), which loads, has a duration, and seeks (byte ranges).
async function evaluatorWatchesRoutinesWithMusic(browser, server) {
  const env = { ...process.env, ODORI_URL: `${server.base.replace('http://', 'ws://')}/ws`, ODORI_OPERATOR_TOKEN: OPERATOR };
  const call = (type, fields) =>
    JSON.parse(execFileSync(odori, ['client', 'call', type, JSON.stringify(fields)], { env }).toString()).result;
  const { context, page } = await judgeRoutines(browser, call, env, 5, { length: 3, warmup: 10, music: MUSIC });
  assert.equal(await page.locator('#candidate').isHidden(), true, 'no picture where there is a video');
  const video = page.locator('#candidate-video');
  assert.match(await video.getAttribute('src'), /\.mp4/);
  assert.match(await video.getAttribute('aria-label'), /dancing the routine.*with its music/);
  assert.equal(await video.evaluate((v) => v.controls), true, 'the video has its controls');
  const playable = await page.evaluate(() => document.createElement('video').canPlayType('video/mp4; codecs="avc1.42E01E, mp4a.40.2"'));
  assert.ok(playable, 'this browser plays H.264 and AAC in MP4');
  await page.waitForFunction(() => {
    const v = document.getElementById('candidate-video');
    return v.readyState >= 1 && v.duration > 0;
  }, null, WAIT);
  const duration = await video.evaluate((v) => v.duration);
  assert.ok(duration > 1, `the video lasts the dance (${duration} s)`);
  // Seeking works only when the server answers byte ranges.
  await video.evaluate((v) => { v.muted = true; v.currentTime = v.duration / 2; });
  await page.waitForFunction(() => {
    const v = document.getElementById('candidate-video');
    return !v.seeking && v.currentTime > 0 && v.readyState >= 2;
  }, null, WAIT);
  // The sound: Chromium counts the audio bytes it decoded while playing (muted: no autoplay
  // rule stops it); a browser without that counter is asked through the server's file.
  await video.evaluate((v) => { v.currentTime = 0; return v.play(); });
  await page.waitForFunction(() => {
    const v = document.getElementById('candidate-video');
    return v.currentTime > 0.5 || v.ended;
  }, null, WAIT);
  const audioBytes = await video.evaluate((v) => v.webkitAudioDecodedByteCount);
  if (typeof audioBytes === 'number') assert.ok(audioBytes > 0, 'the browser decoded its sound');
  const src = await video.getAttribute('src');
  const file = Buffer.from(await (await fetch(new URL(src, server.base))).arrayBuffer());
  assert.ok(file.includes('mp4a') && file.includes('avc1'), 'an AAC and an H.264 track');
  const part = await fetch(new URL(src, server.base), { headers: { Range: 'bytes=0-99' } });
  assert.equal(part.status, 206, 'byte ranges for seeking');
  assert.equal(part.headers.get('content-range'), `bytes 0-99/${file.length}`);
  await page.screenshot({ path: path.join(artefacts, 'evaluator-routine-music.png') });
  await context.close();
}

// An evaluator scores a routine session: each candidate is a routine of scored postures,
// planned, danced in Bullet and shown as an animated picture. The postures come from a posture
// session the command-line bots score to its end first.
async function evaluatorScoresRoutines(browser, server) {
  const env = { ...process.env, ODORI_URL: `${server.base.replace('http://', 'ws://')}/ws`, ODORI_OPERATOR_TOKEN: OPERATOR };
  const call = (type, fields) =>
    JSON.parse(execFileSync(odori, ['client', 'call', type, JSON.stringify(fields)], { env }).toString()).result;
  const { session, context, page } = await judgeRoutines(browser, call, env, 4, { length: 3, step: 0.6, warmup: 10 });
  assert.match(await page.locator('#candidate').getAttribute('src'), /\.webp/);
  await page.waitForFunction(() => {
    const img = document.getElementById('candidate');
    return img.complete && img.naturalWidth > 0;
  }, null, WAIT);
  assert.match(await page.locator('#candidate').getAttribute('alt'), /dancing the routine/);
  assert.equal(await page.locator('.view').count(), 0, 'one motion: no view tabs');
  await page.screenshot({ path: path.join(artefacts, 'evaluator-routine.png') });
  // Scored before the other has stood, the page waits for the next routine rather than
  // saying the generation is done (unless the other is shown, or left out, meanwhile).
  await page.keyboard.press('7');
  await page.keyboard.press('8');
  await page.keyboard.press('Enter');
  await until(async () => (await dotsIn(page, 'saved')) === 1, 'the first score is saved');
  await until(async () => {
    const notice = (await page.locator('#notice').isVisible()) ? await page.locator('#notice').innerText() : '';
    return /still dancing 1 more/.test(notice) || (await page.locator('#strip .dot').count()) === 2 ||
      call('session.get', { session }).checking === 0;
  }, 'the page waits for the next routine, or shows it');
  await until(async () => call('session.get', { session }).checking === 0, 'every routine is danced');
  const shown = call('session.get', { session }).candidates.length;
  assert.ok(shown >= 1, 'a routine to score');
  await until(async () => (await page.locator('#strip .dot').count()) === shown, 'every routine that stood to score');
  if (shown === 2) {
    await page.keyboard.press('4');
    await page.keyboard.press('6');
    await page.keyboard.press('Enter');
  }
  await until(async () => call('session.get', { session }).phase === 'finished', 'the routine session finishes');
  const stored = call('space.list', {}).spaces[0].routines.filter((r) => r.routine.startsWith(`${session} `));
  assert.equal(stored.length, 1, 'its best routine joins the space');
  await context.close();
}

const server = await startServer();
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu'],
});
// Every action and wait gets the same deadline for failure, so that nothing can wait forever.
const newContext = browser.newContext.bind(browser);
browser.newContext = async (options) => {
  const context = await newContext(options);
  context.setDefaultTimeout(WAIT.timeout);
  return context;
};
let failed = false;
for (const [name, test] of [
  ['an evaluator scores a whole generation through two network cuts', evaluatorScoresAGeneration],
  ['an operator creates a session and watches the scores arrive', operatorWatchesLive],
  ['an evaluator scores routines, each the robot dancing in simulation', evaluatorScoresRoutines],
  ['an evaluator watches routines on music as videos with sound', evaluatorWatchesRoutinesWithMusic],
  ['the dashboard and the evaluator page without a token say what is missing', pagesWithoutAToken],
  ['the same link in two tabs, a pause, the end of the session and a revoked link', sameLinkInTwoTabs],
  ['an evaluator reopens a scored candidate from the numbered strip and changes its score', evaluatorRevisesAScore],
  ['the agreement table says what good values are and what is not meaningful', agreementSaysWhatItMeans],
  ['the sessions list is in natural order and keeps long names on one line', sessionsInNaturalOrder],
]) {
  // ODORI_E2E_ONLY=regex runs only the tests whose names match (while working on one of them).
  if (process.env.ODORI_E2E_ONLY && !new RegExp(process.env.ODORI_E2E_ONLY).test(name)) continue;
  try {
    await test(browser, server);
    console.log(`ok - ${name}`);
  } catch (e) {
    failed = true;
    console.log(`not ok - ${name}\n${e.stack}`);
  }
}
await browser.close();
if (server.child.exitCode !== null || server.child.signalCode !== null) {
  failed = true;
  console.log(`not ok - the server exited during the tests (${server.child.exitCode ?? server.child.signalCode})`);
} else {
  const exited = new Promise((resolve) => server.child.on('exit', resolve));
  server.child.kill('SIGTERM');
  const deadline = setTimeout(() => {
    console.log('not ok - the server did not stop on SIGTERM');
    failed = true;
    server.child.kill('SIGKILL');
  }, WAIT.timeout);
  await exited;
  clearTimeout(deadline);
}
fs.rmSync(server.dir, { recursive: true, force: true });
console.log(`screenshots in ${artefacts}`);
process.exit(failed ? 1 : 0);
