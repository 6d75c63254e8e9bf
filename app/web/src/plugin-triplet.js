// jsPsych plugin: one triplet question. The reference face in the middle, candidates A
// (left) and C (right) either side; the participant clicks the one more similar to the
// reference, or presses the left / right key. Records choice 'a' or 'c' as shown and
// the response time from the moment the faces are on screen.
var jsPsychBlendmetricTriplet = (function (jspsych) {
  'use strict';
  const info = {
    name: 'blendmetric-triplet',
    version: '1.0.0',
    parameters: {
      ref_image: { type: jspsych.ParameterType.IMAGE, default: undefined },
      a_image: { type: jspsych.ParameterType.IMAGE, default: undefined },
      c_image: { type: jspsych.ParameterType.IMAGE, default: undefined },
      prompt: { type: jspsych.ParameterType.HTML_STRING, default: 'Which face is more similar to the face in the middle?' },
      progress: { type: jspsych.ParameterType.STRING, default: '' },
      left_key: { type: jspsych.ParameterType.KEY, default: 'a' },
      right_key: { type: jspsych.ParameterType.KEY, default: 'l' },
    },
    data: {
      choice: { type: jspsych.ParameterType.STRING },
      rt: { type: jspsych.ParameterType.INT },
    },
  };

  class TripletPlugin {
    constructor(jsPsych) { this.jsPsych = jsPsych; }

    trial(display, trial) {
      const root = document.createElement('div');
      root.className = 'bm-trial';
      const head = document.createElement('div');
      head.className = 'bm-prompt';
      head.innerHTML = trial.prompt;  // the researcher's text
      const progress = document.createElement('div');
      progress.className = 'bm-progress';
      progress.textContent = trial.progress;
      const row = document.createElement('div');
      row.className = 'bm-row';
      const panel = (src, label, key, cls) => {
        const b = document.createElement(key ? 'button' : 'div');
        b.className = 'bm-face ' + cls;
        if (key) b.type = 'button';
        const img = document.createElement('img');
        img.src = src;
        img.alt = label;
        img.draggable = false;
        const cap = document.createElement('div');
        cap.className = 'bm-caption';
        cap.textContent = key ? label + ' (key ' + key.toUpperCase() + ')' : label;
        b.append(img, cap);
        return b;
      };
      const left = panel(trial.a_image, 'A', trial.left_key, 'bm-candidate');
      const middle = panel(trial.ref_image, 'Reference', null, 'bm-reference');
      const right = panel(trial.c_image, 'C', trial.right_key, 'bm-candidate');
      left.dataset.choice = 'a';
      right.dataset.choice = 'c';
      row.append(left, middle, right);
      root.append(progress, head, row);
      display.replaceChildren(root);

      const start = performance.now();
      let done = false;
      const finish = (choice) => {
        if (done) return;
        done = true;
        const rt = Math.round(performance.now() - start);
        (choice === 'a' ? left : right).classList.add('bm-picked');
        if (listener) this.jsPsych.pluginAPI.cancelKeyboardResponse(listener);
        // A short visible confirmation, then the next question.
        this.jsPsych.pluginAPI.setTimeout(() => this.jsPsych.finishTrial({ choice, rt }), 150);
      };
      left.addEventListener('click', () => finish('a'));
      right.addEventListener('click', () => finish('c'));
      const listener = this.jsPsych.pluginAPI.getKeyboardResponse({
        callback_function: (info) => finish(this.jsPsych.pluginAPI.compareKeys(info.key, trial.left_key) ? 'a' : 'c'),
        valid_responses: [trial.left_key, trial.right_key],
        rt_method: 'performance',
        persist: false,
        allow_held_key: false,
      });
    }
  }
  TripletPlugin.info = info;
  return TripletPlugin;
})(jsPsychModule);
