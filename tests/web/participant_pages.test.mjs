// The participant's side of a study in a real browser (Debian's chromium through
// playwright-core) against real `blendmetric serve` processes, at a phone's 390x844 in
// portrait and 844x390 in landscape (touch, no mouse) and at a desktop's 1366x768: the page
// weight and console before the stimuli, the layout of a trial, a double tap and a
// repeated key answering one question only, the keys matching the labels, two tabs and
// a second browser ending with one HIT and no lost answer, reopening after completion,
// screening out, a full study before consent, the timeout warning and page, and the
// server down at consent and mid-HIT. Screenshots go to BLENDMETRIC_SCREENSHOT_DIR when set.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { answerTrial, chromiumPath, csvRows, makeStudy, playwright, skip, startServer, stopServer } from './support.mjs';

const viewports = [
  { name: 'portrait', width: 390, height: 844, touch: true },
  { name: 'landscape', width: 844, height: 390, touch: true },
  { name: 'desktop', width: 1366, height: 768, touch: false },
];
// Several browsers from loopback at once: no per-address limits.
const serveArgs = ['--rate-limit', '10000', '--connections-per-address', '0'];
const shots = process.env.BLENDMETRIC_SCREENSHOT_DIR;
const token = { Authorization: 'Bearer browser-test-token' };

function context(browser, v) {
  return browser.newContext({ viewport: { width: v.width, height: v.height }, isMobile: v.touch, hasTouch: v.touch,
    deviceScaleFactor: v.touch ? 2 : 1 });
}

// A page that records what would show in its console: errors (a 404, a resource the
// Content-Security-Policy blocks) and uncaught exceptions.
async function watchedPage(ctx) {
  const page = await ctx.newPage();
  page.problems = [];
  // A refusal of the API that the page turns into a participant page is logged by the
  // browser too ("Failed to load resource: ... 409"): not a problem.
  page.on('console', (m) => {
    if (m.type() === 'error' && !(m.location().url || '').includes('/api/')) page.problems.push(m.text());
  });
  page.on('pageerror', (e) => page.problems.push(e.message));
  page.on('response', (r) => { if (r.status() >= 400 && !r.url().includes('/api/')) page.problems.push(r.status() + ' ' + r.url()); });
  return page;
}

async function api(port, path, body) {
  const r = await fetch(`http://127.0.0.1:${port}${path}`, body === undefined ? { headers: token }
    : { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
  return r.json();
}
const participants = async (port) => (await api(port, '/api/researcher/participants')).participants;
const url = (port, worker) => `http://127.0.0.1:${port}/?PROLIFIC_PID=${worker}&STUDY_ID=st1&SESSION_ID=se-${worker}&no_redirect=1`;

async function consent(page) {
  await page.click('text=I agree to take part');
  await page.click('#jspsych-instructions-next');
  await page.click('#jspsych-instructions-next');
}

async function press(page, v, selector) {
  await (v.touch ? page.tap(selector) : page.click(selector));
}

// The three faces of the trial on screen: one row, the reference in the middle of the
// screen, all inside the viewport, as large as the layout allows.
async function checkLayout(page, v) {
  await page.waitForSelector('.bm-trial:not(.bm-locked)');
  const box = async (sel) => page.locator(sel).boundingBox();
  const [a, ref, c] = [await box('[data-choice="a"]'), await box('.bm-reference'), await box('[data-choice="c"]')];
  for (const b of [a, ref, c]) {
    assert.ok(Math.abs(b.y - ref.y) < 2, v.name + ': the faces are in one row');
    assert.ok(b.x >= 0 && b.x + b.width <= v.width + 0.5 && b.y + b.height <= v.height + 0.5, v.name + ': a face is off screen ' + JSON.stringify(b));
  }
  assert.ok(a.x + a.width <= ref.x && ref.x + ref.width <= c.x, v.name + ': A left, the reference in the middle, C right');
  assert.ok(Math.abs(ref.x + ref.width / 2 - v.width / 2) < 4, v.name + ': the reference is central');
  const used = (c.x + c.width - a.x) / v.width;
  const img = await page.locator('.bm-reference img').boundingBox();
  // The row spans the width, or the faces are as tall as the height allows (landscape) or capped (desktop).
  assert.ok(used > 0.9 || img.height >= Math.min(340, v.height - 130), v.name + ': faces could be larger: ' + JSON.stringify({ used, img }));
  const hints = await page.locator('.bm-keys').first().isVisible();
  assert.equal(hints, !v.touch, v.name + ': key hints only with a keyboard and mouse');
  if (shots) await page.screenshot({ path: join(shots, `trial-${v.name}.png`) });
  return img.width;
}

test('the participant pages at phone and desktop sizes', { skip, timeout: 400000 }, async () => {
  const { chromium } = playwright();
  const dir = mkdtempSync(join(tmpdir(), 'blendmetric-pages-'));
  const browser = await chromium.launch({ executablePath: chromiumPath, args: ['--no-sandbox'] });
  const servers = [];
  const serve = async (study, args = []) => {
    const s = await startServer(study, [...serveArgs, ...args]);
    servers.push(s);
    return s;
  };
  try {
    const study = makeStudy(dir);
    const key = csvRows(readFileSync(join(study, 'qualification.csv'), 'utf8'));
    const config = JSON.parse(readFileSync(join(study, 'study.json'), 'utf8'));
    const { port } = await serve(study);
    const sizes = {};

    for (const v of viewports) {
      const worker = 'w' + v.name;
      const ctx = await context(browser, v);
      // ---- Page weight before the stimuli; nothing blocked, no 404 (study-data.js).
      const page = await watchedPage(ctx);
      let bytes = 0, transferred = 0;
      const counting = async (r) => {
        if (r.url().includes('/stimuli/')) return;
        const body = await r.body().catch(() => Buffer.alloc(0));
        bytes += body.length;
        transferred += (await r.request().sizes()).responseBodySize;
      };
      page.on('response', counting);
      await page.goto(url(port, worker));
      await page.waitForSelector('text=I agree to take part');
      await page.waitForLoadState('networkidle');
      page.off('response', counting);
      console.log(`# ${v.name}: ${bytes} bytes (${transferred} transferred) before the consent page is complete`);
      assert.ok(bytes < 150 * 1024, `the page weighs ${bytes} bytes before the stimuli`);
      assert.ok(!/EDIT THIS TEXT/.test(await page.textContent('body')));
      await consent(page);
      await page.click('text=Start the practice');

      // ---- A double tap (or click) and a repeated tap right after the next question shows:
      // one answer only.
      await page.waitForSelector(`.bm-progress:text-is("Practice question 1 of ${key.length}")`);
      sizes[v.name] = await checkLayout(page, v);
      const first = `.bm-trial button[data-choice="${key[0].answer}"]`;
      const wrong = `.bm-trial button[data-choice="${key[1].answer === 'a' ? 'c' : 'a'}"]`;
      const spot = await page.locator(wrong).boundingBox();  // the same place on the next question
      if (v.touch) {
        await page.tap(first);
        await page.waitForTimeout(90);
        await page.tap(first, { force: true }).catch(() => {});
      } else {
        await page.dblclick(first);
      }
      await page.waitForSelector(`.bm-progress:text-is("Practice question 2 of ${key.length}")`);
      // A tap (click) and a key 250 ms after the new question is there, as the second
      // tap of a slow double tap lands: raw input, no waiting for the element, so it
      // comes when meant to even on a slow machine.
      await page.waitForTimeout(250);
      const locked = await page.locator('.bm-trial.bm-locked').count();
      const [x, y] = [spot.x + spot.width / 2, spot.y + spot.height / 2];
      await (v.touch ? page.touchscreen.tap(x, y) : page.mouse.click(x, y));
      if (!v.touch) await page.keyboard.press(key[1].answer === 'a' ? 'c' : 'a');
      await page.waitForTimeout(700);
      assert.equal(await page.textContent('.bm-progress'), `Practice question 2 of ${key.length}`,
        v.name + ': the repeat answered nothing' + (locked ? '' : ' (the input was no longer locked 250 ms after the question appeared)'));
      // The side just tapped does not look chosen on the new question.
      const look = (c) => page.$eval(`.bm-trial button[data-choice="${c}"]`, (b) => [getComputedStyle(b).borderColor, b.className]);
      const [lookA, lookC] = [await look('a'), await look('c')];
      assert.ok(!lookA[1].includes('bm-picked') && !lookC[1].includes('bm-picked'));
      if (v.touch) assert.equal(lookA[0], lookC[0], v.name + ': both sides look the same');  // (a mouse over one is a hover)
      let mine = (await participants(port)).find((p) => p.worker === worker);
      assert.equal(mine.practice_answers, 1, v.name + ': one practice answer stored after the double tap');
      // Keys match the labels (desktop): C answers C, L does nothing.
      if (!v.touch) {
        await page.keyboard.press('l');
        await page.waitForTimeout(100);
        assert.equal(await page.textContent('.bm-progress'), `Practice question 2 of ${key.length}`);
        await page.keyboard.press(key[1].answer);
        await page.waitForSelector(`.bm-progress:text-is("Practice question 3 of ${key.length}")`);
      } else {
        await answerTrial(page, `Practice question 2 of ${key.length}`, key[1].answer, true);
      }
      for (let i = 2; i < key.length; ++i) await answerTrial(page, `Practice question ${i + 1} of ${key.length}`, key[i].answer, v.touch);
      await press(page, v, 'text=Start the study');

      // ---- Two tabs and a second browser: one HIT, no answer lost, the stale ones told.
      const clicks = {};
      for (let q = 1; q <= 3; ++q) clicks[q] = await answerTrial(page, `Question ${q} of 12`, q % 2 ? 'a' : 'c', v.touch);
      await page.waitForTimeout(300);  // delivered
      const other = await context(browser, v);  // another browser: no localStorage, the same id
      const page2 = await watchedPage(other);
      await page2.goto(url(port, worker));
      await page2.waitForSelector('.bm-progress:text-is("Question 4 of 12")');  // no consent, no practice again
      await press(page, v, '.bm-trial button[data-choice="a"]');  // the stale tab answers ...
      await page.waitForSelector('#bm-page-moved');  // ... and is told, that answer not stored
      for (let q = 4; q <= 6; ++q) clicks[q] = await answerTrial(page2, `Question ${q} of 12`, q % 2 ? 'a' : 'c', v.touch);
      await page2.waitForTimeout(300);
      const page3 = await watchedPage(ctx);  // a new tab of the first browser
      await page3.goto(url(port, worker));
      await page3.waitForSelector('.bm-progress:text-is("Question 7 of 12")');
      await press(page2, v, '.bm-trial button[data-choice="c"]');
      await page2.waitForSelector('#bm-page-moved');
      for (let q = 7; q <= 12; ++q) clicks[q] = await answerTrial(page3, `Question ${q} of 12`, q % 3 ? 'c' : 'a', v.touch);
      await page3.waitForSelector('#bm-page-complete');
      assert.equal(await page3.textContent('#bm-code'), config.completion.code);
      assert.match(await page3.getAttribute('#bm-return', 'href'), new RegExp('cc=' + config.completion.code));
      const all = (await participants(port)).filter((p) => p.worker === worker);
      assert.equal(all.length, 1, v.name + ': one HIT for the participant');
      assert.equal(all[0].status, 'complete');
      assert.equal(all[0].session_id, 'se-' + worker);
      const csv = await (await fetch(`http://127.0.0.1:${port}/api/researcher/responses.csv`, { headers: token })).text();
      const rows = csvRows(csv).filter((r) => r.worker === worker && r.qualification === '0');
      assert.equal(rows.length, 12);
      for (const r of rows) assert.equal(r.choice, clicks[Number(r.question)], v.name + ': question ' + r.question);

      // ---- Reopening after completion, in this browser and in a fresh one: the completion
      // page and code, no new HIT.
      const again = await watchedPage(await context(browser, v));
      await again.goto(url(port, worker));
      await again.waitForSelector('#bm-page-complete');
      assert.equal(await again.textContent('#bm-code'), config.completion.code);
      await page.reload();
      await page.waitForSelector('#bm-page-complete');
      assert.equal((await participants(port)).filter((p) => p.worker === worker).length, 1);

      // ---- Screened out: the code and the way back to Prolific; a reload shows it again,
      // not the consent.
      const s = await watchedPage(ctx);
      await s.goto(url(port, 'x' + v.name));
      await consent(s);
      await press(s, v, 'text=Start the practice');
      for (let i = 0; i < key.length; ++i) await answerTrial(s, `Practice question ${i + 1} of ${key.length}`, key[i].answer === 'a' ? 'c' : 'a', v.touch);
      await s.waitForSelector('#bm-page-screened');
      assert.equal(await s.textContent('#bm-code'), config.completion.screened_out_code);
      assert.match(await s.getAttribute('#bm-return', 'href'), new RegExp('cc=' + config.completion.screened_out_code));
      await s.reload();
      await s.waitForSelector('#bm-page-screened');
      assert.equal(await s.locator('text=I agree to take part').count(), 0);
      for (const p of [page, page2, page3, again, s]) assert.deepEqual(p.problems, [], v.name + ': console');
      await other.close();
      await ctx.close();
    }
    console.log('# face widths: ' + JSON.stringify(sizes));

    // ---- A full study: said before consent, with "return the study".
    const fullStudy = makeStudy(dir, 'full');
    const full = await serve(fullStudy);
    for (let w = 0; (await api(full.port, '/api/status', { worker: 'newcomer' })).status === 'open'; ++w) {
      assert.ok(w < 100);
      const s = await api(full.port, '/api/session', { worker: 'filler' + w });
      await api(full.port, '/api/answer', { assignment: s.assignment, token: s.token, phase: 'qualification', question: 1, choice: key[0].answer, rt_ms: 900 });
    }
    await Promise.all(viewports.map(async (v) => {
      const page = await watchedPage(await context(browser, v));
      await page.goto(url(full.port, 'late' + v.name));
      await page.waitForSelector('#bm-page-full');
      assert.match(await page.textContent('#bm-page-full'), /return the study/);
      assert.equal(await page.locator('text=I agree to take part').count(), 0);
      assert.deepEqual(page.problems, []);
    }));

    // ---- The HIT timeout (18 s here): a warning first, whose Continue keeps the place, then
    // the timeout page with advice, also after a reload. The page warns in the last quarter
    // (4.5 s here, polled each second): a shorter limit left a window a loaded machine's
    // timers could miss, so the page went straight to the timeout page.
    const quick = makeStudy(dir, 'quick', (c) => { c.hit_timeout_minutes = 0.3; c.claim_timeout_minutes = 0.3; });
    const q = await serve(quick);
    await Promise.all(viewports.map(async (v) => {
      const page = await watchedPage(await context(browser, v));
      await page.goto(url(q.port, 't' + v.name));
      await consent(page);
      await press(page, v, 'text=Start the practice');
      await answerTrial(page, `Practice question 1 of ${key.length}`, key[0].answer, v.touch);
      await page.waitForSelector('#bm-timeout-warning', { timeout: 30000 });
      await press(page, v, '#bm-keep');
      await page.waitForSelector('#bm-timeout-warning', { state: 'detached' });
      await page.waitForSelector('#bm-timeout-warning', { timeout: 30000 });  // the place kept: warned again
      await page.waitForSelector('#bm-page-timeout', { timeout: 30000 });
      assert.match(await page.textContent('#bm-page-timeout'), /return the study/);
      assert.equal(await page.locator('#bm-restart').count(), 1);
      if (shots && v.name === 'portrait') await page.screenshot({ path: join(shots, 'timeout-portrait.png') });
      await page.reload();
      await page.waitForSelector('#bm-page-timeout');
      assert.deepEqual(page.problems.filter((p) => !/Failed to load resource/.test(p)), []);
    }));

    // ---- The server down at consent, and again mid-HIT: a connection-lost notice, and
    // the page goes on by itself when the server is back (no reload).
    const downStudy = makeStudy(dir, 'down');
    let down = await serve(downStudy);
    const port3 = down.port;
    const pages = await Promise.all(viewports.map(async (v) => {
      const page = await (await context(browser, v)).newPage();
      await page.goto(url(port3, 'd' + v.name));
      await page.waitForSelector('text=I agree to take part');
      await page.evaluate(() => { window.bmNotReloaded = true; });
      return page;
    }));
    await stopServer(down);
    await Promise.all(pages.map(async (page) => {
      await consent(page);
      await page.waitForSelector('#bm-connection-lost');
    }));
    if (shots) await pages[0].screenshot({ path: join(shots, 'connection-lost-portrait.png') });
    down = await serve(downStudy, ['--port', String(port3)]);
    await Promise.all(pages.map(async (page, i) => {
      await page.waitForSelector('text=Start the practice', { timeout: 15000 });
      await page.waitForSelector('#bm-connection-lost', { state: 'detached' });
      assert.equal(await page.evaluate(() => window.bmNotReloaded), true);
      await press(page, viewports[i], 'text=Start the practice');
      await answerTrial(page, `Practice question 1 of ${key.length}`, key[0].answer, viewports[i].touch);
    }));
    await stopServer(down);
    await Promise.all(pages.map(async (page, i) => {
      await answerTrial(page, `Practice question 2 of ${key.length}`, key[1].answer, viewports[i].touch);
      await page.waitForSelector('#bm-connection-lost');
    }));
    down = await serve(downStudy, ['--port', String(port3)]);
    await Promise.all(pages.map((page) => page.waitForSelector('#bm-connection-lost', { state: 'detached', timeout: 15000 })));
    const stored = await participants(port3);
    for (const v of viewports) assert.equal(stored.find((p) => p.worker === 'd' + v.name).practice_answers, 2, v.name);
  } finally {
    await browser.close();
    for (const s of servers) await stopServer(s);
    rmSync(dir, { recursive: true, force: true });
  }
});
