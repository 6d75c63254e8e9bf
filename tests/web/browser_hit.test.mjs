// In a real browser: Debian's chromium, driven by playwright-core, completes a HIT
// through the real page against a real `blendmetric serve` (consent, instructions,
// qualification, a reload mid-HIT), then checks that the stored answers equal the
// clicks (export and researcher endpoint), and that the page opened from disk
// downloads a correct CSV, and that jsPsych's own data CSV of it imports to the same
// rows. Skips with a message when chromium, playwright-core or the built page is missing.
// Environment: BLENDMETRIC_CLI, BLENDMETRIC_WEB_DIR, BLENDMETRIC_SCREENSHOT_DIR (optional: where the trial screenshot goes).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { answerTrial, chromiumPath, cli, csvRows, makeStudy, playwright, skip, startServer } from './support.mjs';

test('a HIT through the real page lands in SQLite and the export, and lab mode downloads a CSV', { skip, timeout: 180000 }, async () => {
  const { chromium } = playwright();
  const dir = mkdtempSync(join(tmpdir(), 'blendmetric-browser-'));
  const study = makeStudy(dir);
  const key = csvRows(readFileSync(join(study, 'qualification.csv'), 'utf8'));
  const code = JSON.parse(readFileSync(join(study, 'study.json'), 'utf8')).completion.code;
  const { proc, port } = await startServer(study);
  const browser = await chromium.launch({ executablePath: chromiumPath, args: ['--no-sandbox'] });
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    // A preview (no worker id): consent and instructions, then a preview note; no HIT is taken.
    await page.goto(`http://127.0.0.1:${port}/`);
    await page.click('text=I agree to take part');
    await page.click('#jspsych-instructions-next');
    await page.click('#jspsych-instructions-next');
    await page.waitForSelector('text=This is a preview of the study');
    const progress = async () => (await fetch(`http://127.0.0.1:${port}/api/researcher/progress`,
      { headers: { Authorization: 'Bearer browser-test-token' } })).json();
    assert.equal((await progress()).workers, 0);

    const worker = '5f0c0ffee0c0ffee0c0ffee1';
    await page.goto(`http://127.0.0.1:${port}/?PROLIFIC_PID=${worker}&STUDY_ID=st1&SESSION_ID=se1&no_redirect=1`);
    await page.click('text=I agree to take part');
    await page.click('#jspsych-instructions-next');
    await page.click('#jspsych-instructions-next');
    await page.click('text=Start the practice');
    for (let i = 0; i < key.length; ++i) await answerTrial(page, `Practice question ${i + 1} of ${key.length}`, key[i].answer);
    await page.click('text=Start the study');
    const clicks = {};
    for (let q = 1; q <= 12; ++q) {
      if (q === 1 && process.env.BLENDMETRIC_SCREENSHOT_DIR) {
        await page.waitForSelector('.bm-trial img');
        await page.screenshot({ path: join(process.env.BLENDMETRIC_SCREENSHOT_DIR, 'triplet-trial.png') });
      }
      clicks[q] = await answerTrial(page, `Question ${q} of 12`, q % 3 === 0 ? 'c' : 'a');
      if (q === 5) {
        await page.waitForTimeout(300);  // the answer is on its way; a reload must not lose or repeat it
        await page.reload();
      }
    }
    await page.waitForSelector('#bm-code');
    assert.equal(await page.textContent('#bm-code'), code);
    assert.match(await page.getAttribute('#bm-return', 'href'), new RegExp('cc=' + code));
    assert.deepEqual(errors, []);

    // The stored answers are the clicks.
    execFileSync(cli, ['study', 'export', study, '-o', join(dir, 'export.csv')]);
    const rows = csvRows(readFileSync(join(dir, 'export.csv'), 'utf8')).filter((r) => r.worker === worker);
    const hitRows = rows.filter((r) => r.qualification === '0');
    assert.equal(hitRows.length, 12);
    for (const r of hitRows) assert.equal(r.choice, clicks[Number(r.question)], 'question ' + r.question);
    assert.equal(rows.filter((r) => r.qualification === '1').length, key.length);
    for (const r of hitRows) assert.ok(Number(r.rt_ms) > 0);
    const viaServer = await (await fetch(`http://127.0.0.1:${port}/api/researcher/responses.csv`,
      { headers: { Authorization: 'Bearer browser-test-token' } })).text();
    assert.equal(viaServer, readFileSync(join(dir, 'export.csv'), 'utf8'));
    // The researcher view, on a phone: the participant list with the ids to check
    // Prolific's submissions against, and the vote histogram drawn.
    const phone = await browser.newPage({ viewport: { width: 390, height: 844 }, isMobile: true, hasTouch: true });
    await phone.goto(`http://127.0.0.1:${port}/researcher#token=browser-test-token`);
    await phone.waitForSelector(`#participants td:text-is("${worker}")`);
    const listed = await phone.$$eval('#participants tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
    assert.deepEqual(listed.map((r) => r.slice(0, 5)), [[worker, 'se1', 'st1', 'complete', code]]);
    assert.ok(await phone.locator('#histogram svg rect').count() > 0);
    assert.equal(await phone.evaluate(() => document.documentElement.scrollWidth), 390, 'no sideways scrolling of the page');
    if (process.env.BLENDMETRIC_SCREENSHOT_DIR) {
      await phone.screenshot({ path: join(process.env.BLENDMETRIC_SCREENSHOT_DIR, 'researcher-phone.png'), fullPage: true });
    }
    // The export feeds `aggregate` as it is.
    execFileSync(cli, ['aggregate', join(dir, 'export.csv'), '--triplets', join(study, 'triplets.csv'), '-o', join(dir, 'labels.csv')]);

    // Lab mode: the page from disk, one HIT, a CSV download.
    const context = await browser.newContext({ acceptDownloads: true });
    const lab = await context.newPage();
    await lab.goto(`file://${study}/web/index.html?hit=h0002&participant=P01`);
    await lab.click('text=I agree to take part');
    await lab.click('#jspsych-instructions-next');
    await lab.click('#jspsych-instructions-next');
    for (let i = 0; i < key.length; ++i) await answerTrial(lab, `Practice question ${i + 1} of ${key.length}`, key[i].answer);
    const downloaded = lab.waitForEvent('download');
    const labClicks = {};
    for (let q = 1; q <= 12; ++q) labClicks[q] = await answerTrial(lab, `Question ${q} of 12`, q % 2 ? 'c' : 'a');
    const file = join(dir, 'lab.csv');
    await (await downloaded).saveAs(file);
    const labRows = csvRows(readFileSync(file, 'utf8'));
    assert.equal(labRows.length, 12 + key.length);
    for (const r of labRows.filter((x) => x.qualification === '0')) {
      assert.equal(r.hit, 'h0002');
      assert.equal(r.worker, 'P01');
      assert.equal(r.choice, labClicks[Number(r.question)]);
    }
    execFileSync(cli, ['aggregate', file, '--qualification', join(study, 'qualification.csv'), '-o', join(dir, 'lab-labels.csv')]);
    // jsPsych's own data of the same session, imported, gives the same rows as the
    // page's download (rt and all).
    writeFileSync(join(dir, 'jspsych.csv'), await lab.evaluate(() => window.jsPsych.data.get().csv()));
    execFileSync(cli, ['study', 'import', '--jspsych', join(dir, 'jspsych.csv'), '-o', join(dir, 'imported.csv')]);
    assert.deepEqual(csvRows(readFileSync(join(dir, 'imported.csv'), 'utf8')), labRows);
  } finally {
    await browser.close();
    proc.kill('SIGTERM');
    rmSync(dir, { recursive: true, force: true });
  }
});
