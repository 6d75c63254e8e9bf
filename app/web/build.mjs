// Builds the static page: our sources and the pinned jsPsych browser bundles, flat in
// one folder (the server serves one path segment under /web/). Usage: node build.mjs OUT
// jsPsych's stylesheet embeds its Open Sans fonts as data: URLs (475 KB, three times the
// rest of the page, and blocked by the server's Content-Security-Policy anyway): they are
// stripped, the page uses the system's fonts, and the build fails if the stylesheet
// still refers to anything (url(...)), so a new jsPsych cannot bring them back unseen.
import { copyFileSync, mkdirSync, readdirSync, existsSync, readFileSync, writeFileSync } from 'node:fs';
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
  if (name.endsWith('.css')) {
    const css = readFileSync(from, 'utf8').replace(/@font-face\s*\{[^}]*\}/g, '')
      .replace(/\/\*[\s\S]*?\*\//g, '').replace(/\n\s*\n/g, '\n');
    if (/url\(|@import/.test(css)) {
      console.error(`build.mjs: ${from} still loads a resource after stripping its fonts`);
      process.exit(1);
    }
    writeFileSync(join(out, name), css);
  } else {
    copyFileSync(from, join(out, name));
  }
}
for (const name of readdirSync(join(here, 'src'))) copyFileSync(join(here, 'src', name), join(out, name));
console.log(`web page built in ${out}`);
