// What the question plugins share: the screen of one question (progress, prompt, the
// faces) and its input. The response time runs from the moment the faces are painted,
// and input is ignored (not queued) until they have been visible for LOCK_MS, so the
// second tap of a double tap, or a key pressed twice, cannot answer the next question
// unseen: a double tap's taps are at most ~300 ms apart, of which the 150 ms confirmation
// of the first answer is already past, while genuine answers take well over a second.
var BlendmetricInput = (function () {
  'use strict';
  const LOCK_MS = 500;
  const CONFIRM_MS = 150;  // the picked face is marked this long before the next question

  // Resolves once every image in `root` is decoded and a frame with them has been painted.
  function painted(root) {
    const decoded = [...root.querySelectorAll('img')].map((img) => (img.decode ? img.decode().catch(() => {}) : null));
    return Promise.all(decoded).then(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  }

  // parts: { before, after (optional elements above and below the row), row, buttons,
  // choices (the choice recorded for each button), keys (for each button, the keys that
  // press it) }.
  function run(jsPsych, display, trial, parts) {
    const root = document.createElement('div');
    root.className = 'bm-trial bm-locked';
    const progress = document.createElement('div');
    progress.className = 'bm-progress';
    progress.textContent = trial.progress;
    const head = document.createElement('div');
    head.className = 'bm-prompt';
    head.innerHTML = trial.prompt;  // the researcher's text
    root.append(progress, head);
    if (parts.before) root.append(parts.before);
    root.append(parts.row);
    if (parts.after) root.append(parts.after);
    display.replaceChildren(root);
    // A tap leaves focus (and on some phones a hover look) on the button under the finger;
    // the new question's buttons must not look chosen.
    if (document.activeElement && document.activeElement.blur) document.activeElement.blur();

    let start = null, open = false, done = false, listener = null;
    const finish = (i) => {
      if (!open || done || i < 0) return;
      done = true;
      const rt = Math.round(performance.now() - start);
      parts.buttons[i].classList.add('bm-picked');
      if (listener) jsPsych.pluginAPI.cancelKeyboardResponse(listener);
      jsPsych.pluginAPI.setTimeout(() => jsPsych.finishTrial({ choice: parts.choices[i], rt }), CONFIRM_MS);
    };
    parts.buttons.forEach((b, i) => b.addEventListener('click', () => finish(i)));
    const allKeys = parts.keys.flat();
    listener = jsPsych.pluginAPI.getKeyboardResponse({
      callback_function: (info) => finish(parts.keys.findIndex((ks) => ks.some((k) => jsPsych.pluginAPI.compareKeys(info.key, k)))),
      valid_responses: allKeys,
      rt_method: 'performance',
      persist: true,  // a key during the lock is ignored, not the end of listening
      allow_held_key: false,
    });
    painted(root).then(() => {
      if (done) return;
      start = performance.now();
      jsPsych.pluginAPI.setTimeout(() => {
        open = true;
        root.classList.remove('bm-locked');
      }, trial.lock_ms);
    });
  }

  return { LOCK_MS, run };
})();
