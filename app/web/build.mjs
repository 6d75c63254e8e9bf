// Builds the static page: our sources and the pinned jsPsych browser bundles, flat in
// one folder (the server serves one path segment under /web/). Usage: node build.mjs OUT
import { copyFileSync, mkdirSync, readdirSync, existsSync } from 'node:fs';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = process.argv[2] || join(here, 'dist');
mkdirSync(out, { recursive: true });
const modules = join(here, 'node_modules');
const vendor = {
  'jspsych.js': 'jspsych/dist/index.browser.min.js',
  'jspsych.css': 'jspsych/css/jspsych.css',
  'plugin-html-button-response.js': '@jspsych/plugin-html-button-response/dist/index.browser.min.js',
  'plugin-instructions.js': '@jspsych/plugin-instructions/dist/index.browser.min.js',
  'plugin-preload.js': '@jspsych/plugin-preload/dist/index.browser.min.js',
  'plugin-call-function.js': '@jspsych/plugin-call-function/dist/index.browser.min.js',
};
for (const [name, path] of Object.entries(vendor)) {
  const from = join(modules, path);
  if (!existsSync(from)) {
    console.error(`build.mjs: ${from} is missing: run npm ci in ${here} first`);
    process.exit(1);
  }
  copyFileSync(from, join(out, name));
}
for (const name of readdirSync(join(here, 'src'))) copyFileSync(join(here, 'src', name), join(out, name));
console.log(`web page built in ${out}`);
