// What the browser tests share: where the executable, the built page, chromium and
// playwright-core are (and a skip message when one is missing), a study made as a
// researcher makes it, a `blendmetric serve` child process, and answering a trial.
import { spawn, execFileSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
export const cli = process.env.BLENDMETRIC_CLI || join(here, '../../build/release/app/cli/blendmetric');
export const webDir = process.env.BLENDMETRIC_WEB_DIR || join(here, '../../build/release/web');
export const chromiumPath = '/usr/bin/chromium';
const playwrightPath = join(here, '../../app/web/node_modules/playwright-core');
const missing = [[chromiumPath, 'chromium'], [playwrightPath, 'playwright-core (npm ci in app/web)'],
  [join(webDir, 'index.html'), 'the built web page'], [cli, 'the blendmetric executable']]
  .filter(([p]) => !existsSync(p)).map(([, what]) => what);
export const skip = missing.length ? 'browser test skipped: missing ' + missing.join(', ') : false;
export const playwright = () => createRequire(import.meta.url)(playwrightPath);

export function csvRows(text) {
  const [head, ...lines] = text.trim().split('\n');
  const cols = head.split(',');
  return lines.map((l) => Object.fromEntries(l.split(',').map((v, i) => [cols[i], v])));
}

// A study in dir/name over 8 expressions, with 2 votes per triplet; `edit` changes its
// study.json.
export function makeStudy(dir, name = 'study', edit = null) {
  const run = (...args) => execFileSync(cli, args, { cwd: dir, env: { ...process.env, BLENDMETRIC_WEB_DIR: webDir } });
  if (!existsSync(join(dir, 'triplets.csv'))) {
    run('grid', '-o', 'grid.csv');
    run('select', '--from', 'grid.csv', '--count', '8', '-o', 'expressions.csv');
    run('triplets', 'expressions.csv', '-o', 'triplets.csv');
  }
  // Stimuli from the renderer (headless OSMesa), as a researcher makes them.
  run('study', 'create', 'expressions.csv', 'triplets.csv', '--image-size', '256', '--votes', '2', '-o', name);
  const study = join(dir, name);
  if (edit) {
    const path = join(study, 'study.json');
    const config = JSON.parse(readFileSync(path, 'utf8'));
    edit(config);
    execFileSync('sh', ['-c', 'cat > "$0"', path], { input: JSON.stringify(config, null, 2) });
  }
  return study;
}

export async function startServer(study, args = []) {
  const proc = spawn(cli, ['serve', study, '--token', 'browser-test-token', ...(args.includes('--port') ? [] : ['--port', '0']), ...args]);
  const port = await new Promise((resolve, reject) => {
    let out = '';
    proc.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/on http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) resolve(Number(m[1]));
    });
    proc.on('exit', (code) => reject(new Error('serve exited with ' + code + ': ' + out)));
  });
  return { proc, port };
}

export function stopServer(server) {
  return new Promise((resolve) => {
    if (server.proc.exitCode !== null) return resolve();
    server.proc.removeAllListeners('exit');
    server.proc.on('exit', () => resolve());
    server.proc.kill('SIGTERM');
  });
}

// Answers the trial whose progress line reads `label`; returns the choice clicked (or
// tapped, on a touch screen).
export async function answerTrial(page, label, choice, tap = false) {
  await page.waitForSelector(`.bm-progress:text-is("${label}")`);
  await page.waitForSelector('.bm-trial:not(.bm-locked)');
  const sel = `.bm-trial button[data-choice="${choice}"]`;
  await (tap ? page.tap(sel) : page.click(sel));
  await page.waitForSelector(`.bm-progress:text-is("${label}")`, { state: 'detached' });
  return choice;
}
