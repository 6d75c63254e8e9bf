// jsPsych plugin: one categorisation question. A face at the top and the seed faces
// below; the participant clicks the seed the face is most similar to, or presses its
// number key. Records the seed's id and the response time.
var jsPsychBlendmetricCategory = (function (jspsych) {
  'use strict';
  const info = {
    name: 'blendmetric-category',
    version: '1.0.0',
    parameters: {
      face_image: { type: jspsych.ParameterType.IMAGE, default: undefined },
      choices: { type: jspsych.ParameterType.COMPLEX, default: undefined },  // [{id, image}]
      prompt: { type: jspsych.ParameterType.HTML_STRING, default: 'Which of the faces below is this face most similar to?' },
      progress: { type: jspsych.ParameterType.STRING, default: '' },
    },
    data: {
      choice: { type: jspsych.ParameterType.STRING },
      rt: { type: jspsych.ParameterType.INT },
    },
  };

  class CategoryPlugin {
    constructor(jsPsych) { this.jsPsych = jsPsych; }

    trial(display, trial) {
      const root = document.createElement('div');
      root.className = 'bm-trial';
      const progress = document.createElement('div');
      progress.className = 'bm-progress';
      progress.textContent = trial.progress;
      const head = document.createElement('div');
      head.className = 'bm-prompt';
      head.innerHTML = trial.prompt;
      const face = document.createElement('div');
      face.className = 'bm-face bm-reference';
      const img = document.createElement('img');
      img.src = trial.face_image;
      img.alt = 'face';
      face.append(img);
      const row = document.createElement('div');
      row.className = 'bm-row';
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
        cap.textContent = (i + 1) + ' ' + c.id;
        b.append(im, cap);
        b.addEventListener('click', () => finish(i));
        return b;
      });
      row.append(...buttons);
      root.append(progress, head, face, row);
      display.replaceChildren(root);
      const start = performance.now();
      let done = false;
      const finish = (i) => {
        if (done) return;
        done = true;
        buttons[i].classList.add('bm-picked');
        if (listener) this.jsPsych.pluginAPI.cancelKeyboardResponse(listener);
        const rt = Math.round(performance.now() - start);
        this.jsPsych.pluginAPI.setTimeout(() => this.jsPsych.finishTrial({ choice: trial.choices[i].id, rt }), 150);
      };
      const keys = trial.choices.map((_, i) => String(i + 1));
      const listener = this.jsPsych.pluginAPI.getKeyboardResponse({
        callback_function: (info) => finish(keys.indexOf(info.key)),
        valid_responses: keys,
        rt_method: 'performance',
        persist: false,
        allow_held_key: false,
      });
    }
  }
  CategoryPlugin.info = info;
  return CategoryPlugin;
})(jsPsychModule);
