// jsPsych plugin: one triplet question. The reference face in the middle, candidates A
// (left) and C (right) either side, in one row on any screen; the participant taps or
// clicks the one more similar to the reference, or presses A / C (or the left / right
// arrow). Records choice 'a' or 'c' as shown and the response time from the moment the
// faces are on screen. Input is ignored until the faces have been visible for lock_ms
// (input-lock.js), so a double tap or a repeated key answers one question, not also
// the next one unseen.
var jsPsychBlendmetricTriplet = (function (jspsych) {
  'use strict';
  const info = {
    name: 'blendmetric-triplet',
    version: '1.1.0',
    parameters: {
      ref_image: { type: jspsych.ParameterType.IMAGE, default: undefined },
      a_image: { type: jspsych.ParameterType.IMAGE, default: undefined },
      c_image: { type: jspsych.ParameterType.IMAGE, default: undefined },
      prompt: { type: jspsych.ParameterType.HTML_STRING, default: 'Which face is more similar to the face in the middle?' },
      progress: { type: jspsych.ParameterType.STRING, default: '' },
      left_key: { type: jspsych.ParameterType.KEY, default: 'a' },
      right_key: { type: jspsych.ParameterType.KEY, default: 'c' },
      lock_ms: { type: jspsych.ParameterType.INT, default: BlendmetricInput.LOCK_MS },
    },
    data: {
      choice: { type: jspsych.ParameterType.STRING },
      rt: { type: jspsych.ParameterType.INT },
    },
  };

  class TripletPlugin {
    constructor(jsPsych) { this.jsPsych = jsPsych; }

    trial(display, trial) {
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
        cap.textContent = label;
        if (key) {
          const hint = document.createElement('span');
          hint.className = 'bm-keys';  // shown only with a keyboard and mouse (style.css)
          hint.textContent = ' (key ' + key.toUpperCase() + ')';
          cap.append(hint);
        }
        b.append(img, cap);
        return b;
      };
      const left = panel(trial.a_image, 'A', trial.left_key, 'bm-candidate');
      const middle = panel(trial.ref_image, 'Reference', null, 'bm-reference');
      const right = panel(trial.c_image, 'C', trial.right_key, 'bm-candidate');
      left.dataset.choice = 'a';
      right.dataset.choice = 'c';
      const row = document.createElement('div');
      row.className = 'bm-row';
      row.append(left, middle, right);
      const turn = document.createElement('div');
      turn.className = 'bm-turn';
      turn.textContent = 'Tip: turn your phone sideways to see the faces larger.';
      BlendmetricInput.run(this.jsPsych, display, trial, {
        row,
        after: turn,
        buttons: [left, right],
        choices: ['a', 'c'],
        keys: [[trial.left_key, 'arrowleft'], [trial.right_key, 'arrowright']],
      });
    }
  }
  TripletPlugin.info = info;
  return TripletPlugin;
})(jsPsychModule);
