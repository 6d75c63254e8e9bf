// jsPsych plugin: one categorisation question. A face at the top and the seed faces
// below; the participant taps or clicks the seed the face is most similar to, or presses
// its number key. Records the seed's id and the response time; input is locked for
// lock_ms after the faces appear, as in the triplet plugin (input-lock.js).
var jsPsychBlendmetricCategory = (function (jspsych) {
  'use strict';
  const info = {
    name: 'blendmetric-category',
    version: '1.1.0',
    parameters: {
      face_image: { type: jspsych.ParameterType.IMAGE, default: undefined },
      choices: { type: jspsych.ParameterType.COMPLEX, default: undefined },  // [{id, image}]
      prompt: { type: jspsych.ParameterType.HTML_STRING, default: 'Which of the faces below is this face most similar to?' },
      progress: { type: jspsych.ParameterType.STRING, default: '' },
      lock_ms: { type: jspsych.ParameterType.INT, default: BlendmetricInput.LOCK_MS },
    },
    data: {
      choice: { type: jspsych.ParameterType.STRING },
      rt: { type: jspsych.ParameterType.INT },
    },
  };

  class CategoryPlugin {
    constructor(jsPsych) { this.jsPsych = jsPsych; }

    trial(display, trial) {
      const face = document.createElement('div');
      face.className = 'bm-face bm-reference';
      const img = document.createElement('img');
      img.src = trial.face_image;
      img.alt = 'face';
      face.append(img);
      const row = document.createElement('div');
      row.className = 'bm-row bm-wrap';
      const buttons = trial.choices.map((c, i) => {
        const b = document.createElement('button');
        b.type = 'button';
        b.className = 'bm-face bm-candidate bm-small';
        b.dataset.choice = c.id;
        const im = document.createElement('img');
        im.src = c.image;
        im.alt = c.id;
        const cap = document.createElement('div');
        cap.className = 'bm-caption';
        const hint = document.createElement('span');
        hint.className = 'bm-keys';
        hint.textContent = (i + 1) + ' ';
        cap.append(hint, c.id);
        b.append(im, cap);
        return b;
      });
      row.append(...buttons);
      BlendmetricInput.run(this.jsPsych, display, trial, {
        before: face,
        row,
        buttons,
        choices: trial.choices.map((c) => c.id),
        keys: trial.choices.map((_, i) => [String(i + 1)]),
      });
    }
  }
  CategoryPlugin.info = info;
  return CategoryPlugin;
})(jsPsychModule);
