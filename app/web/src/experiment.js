// The Blendmetric crowd experiment. Two ways to run:
//  - served by `blendmetric serve`: the worker id comes from Prolific's PROLIFIC_PID
//    (or ?worker=ID), the server assigns a HIT, every answer is sent as it is given and
//    retried until the server has stored it; a reload resumes the same HIT (the
//    assignment token is kept in localStorage); the end redirects to Prolific.
//  - opened from disk (lab mode): one HIT from study-data.js (?hit=h0003, else random),
//    and the answers are downloaded as CSV at the end.
// Without a worker id a served page is a preview: consent and instructions only.
(function () {
  'use strict';
  const params = new URLSearchParams(location.search);
  const offline = location.protocol === 'file:';
  const target = document.getElementById('experiment');
  const safeId = (s) => (typeof s === 'string' && /^[A-Za-z0-9_][A-Za-z0-9_.-]{0,63}$/.test(s) ? s : '');
  const worker = safeId(params.get('PROLIFIC_PID')) || safeId(params.get('worker')) || safeId(params.get('participant'));
  const storeKey = 'blendmetric:' + location.pathname + ':' + worker;

  function message(html) {
    target.innerHTML = '<div class="jspsych-display-element"><div class="jspsych-content-wrapper"><div class="jspsych-content bm-note">' + html + '</div></div></div>';
  }
  function text(s) {  // for anything that came over the network or from the URL
    const d = document.createElement('div');
    d.textContent = String(s);
    return d.innerHTML;
  }

  // ---- Talking to the server -------------------------------------------------------
  async function api(path, body) {
    const res = await fetch(path, body === undefined ? { cache: 'no-store' } : {
      method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body), cache: 'no-store',
    });
    let json = {};
    try { json = await res.json(); } catch (e) { /* empty */ }
    return { status: res.status, json };
  }
  const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
  // Sends one answer until the server confirms it (or refuses it for good).
  async function deliver(body) {
    for (let attempt = 0; ; ++attempt) {
      try {
        const r = await api('/api/answer', body);
        if (r.status === 200) return r.json;
        if (r.status >= 400 && r.status < 500 && r.status !== 429) return { refused: r.status, error: r.json.error };
      } catch (e) { /* network: retry */ }
      await sleep(Math.min(8000, 250 * 2 ** attempt));
    }
  }

  // ---- Timeline pieces ----------------------------------------------------------------
  function consentTrials(study) {
    return [{
      type: jsPsychHtmlButtonResponse,
      stimulus: '<h2>' + text(study.title) + '</h2><div class="bm-note">' + study.consent + '</div>' +
        (study.payment_note ? '<p class="bm-note"><i>' + study.payment_note + '</i></p>' : ''),
      choices: ['I agree to take part', 'I do not agree'],
      data: { phase: 'consent' },
    }, {
      type: jsPsychInstructions,
      pages: study.instructions.map((p) => '<div class="bm-note">' + p + '</div>'),
      show_clickable_nav: true,
      button_label_next: 'Next',
      button_label_previous: 'Back',
      conditional_function: () => true,
    }];
  }

  // `who` = { worker, hit }: recorded with each triplet trial so that the data of
  // jsPsych.data.get().csv() is importable (`blendmetric study import --jspsych`).
  function questionTrial(q, phase, index, total, onAnswer, who) {
    const progress = (phase === 'qualification' ? 'Practice question ' : 'Question ') + index + ' of ' + total;
    if (q.kind === 'category') {
      return {
        type: jsPsychBlendmetricCategory, face_image: q.face_image, choices: q.choices, progress,
        on_finish: (data) => onAnswer(q, phase, data),
      };
    }
    return {
      type: jsPsychBlendmetricTriplet, ref_image: q.ref_image, a_image: q.a_image, c_image: q.c_image, progress,
      data: { phase, worker: who.worker, hit: phase === 'qualification' ? 'qualification' : who.hit, question: q.question,
        triplet: phase === 'qualification' ? q.item : q.triplet, ref: q.ref, a: q.a, c: q.c, control: q.control ? 1 : 0 },
      on_finish: (data) => onAnswer(q, phase, data),
    };
  }

  function images(hit, qualification) {
    const all = new Set();
    for (const q of qualification.concat(hit.questions)) {
      for (const k of ['ref_image', 'a_image', 'c_image', 'face_image']) if (q[k]) all.add(q[k]);
      for (const c of q.choices || []) all.add(c.image);
    }
    return [...all];
  }

  function preload(hit, qualification) {
    return {
      type: jsPsychPreload, images: images(hit, qualification), show_progress_bar: true,
      message: 'Loading the faces…', continue_after_error: false, max_load_time: 120000,
      error_message: 'The images could not be loaded. Please reload the page.',
    };
  }

  // ---- Served mode --------------------------------------------------------------------
  async function served() {
    const info = await api('/api/study');
    if (info.status !== 200) return message('The study is not available right now (' + text(info.status) + ').');
    const study = info.json;
    if (!worker) {
      const jsPsych = initJsPsych({ display_element: target, on_finish: () => message(
        '<h3>Preview</h3><p>This is a preview of the study. Open it from Prolific to take part.</p>') });
      return jsPsych.run(consentTrials(study));
    }
    const saved = JSON.parse(localStorage.getItem(storeKey) || '{}');
    if (saved.token) return startHit(study, saved.token);
    const jsPsych = initJsPsych({ display_element: target });
    const timeline = consentTrials(study);
    timeline[0].on_finish = (data) => {
      if (data.response !== 0) {
        jsPsych.abortExperiment('<p>You chose not to take part. You can close this page (on Prolific, please return the study).</p>');
      }
    };
    timeline.push({ type: jsPsychCallFunction, func: () => {} });
    jsPsych.run(timeline).then(() => {
      if (!jsPsych.data.get().filter({ phase: 'consent' }).values().every((d) => d.response === 0)) return;
      startHit(study, '');
    });
  }

  async function startHit(study, token) {
    const s = await api('/api/session', {
      worker, token, study_id: safeId(params.get('STUDY_ID')), session_id: safeId(params.get('SESSION_ID')),
    });
    if (s.status === 403 && s.json.status === 'screened_out') return screenedOut(s.json.screened_out_code);
    if (s.status !== 200) return message('<p>' + text(s.json.error || ('Error ' + s.status)) + '</p>');
    if (s.json.status === 'full') return message('<p>' + text(s.json.message) + '</p>');
    const session = s.json;
    localStorage.setItem(storeKey, JSON.stringify({ token: session.token }));
    const pending = [];
    const onAnswer = (q, phase, data) => {
      pending.push(deliver({ assignment: session.assignment, token: session.token, phase, question: q.question,
        choice: data.choice, rt_ms: data.rt }));
    };
    const doneHit = new Set(session.answered.hit), doneQual = new Set(session.answered.qualification);
    const qual = session.qualification.filter((q) => !doneQual.has(q.question));
    const todo = session.hit.questions.filter((q) => !doneHit.has(q.question));
    const jsPsych = initJsPsych({ display_element: target });
    const timeline = [preload(session.hit, session.qualification)];
    if (session.qualification.length > 0) {
      if (doneQual.size === 0) {
        timeline.push({ type: jsPsychHtmlButtonResponse, choices: ['Start'],
          stimulus: '<p class="bm-note">First a few practice questions whose answers are clear. ' +
            'They check that the task works for you.</p>' });
      }
      qual.forEach((q) => timeline.push(questionTrial(q, 'qualification', q.question, session.qualification.length, onAnswer, { worker, hit: session.hit.id })));
      timeline.push({ type: jsPsychCallFunction, async: true, func: (done) => {
        Promise.all(pending).then((replies) => {
          const verdict = replies.map((r) => r.qualified).filter((v) => v !== undefined).pop();
          const refused = replies.find((r) => r.refused);
          if (verdict === false) {
            localStorage.removeItem(storeKey);
            jsPsych.abortExperiment('');
            screenedOut(replies.map((r) => r.screened_out_code).filter(Boolean).pop() || '');
          } else if (refused) {
            jsPsych.abortExperiment('<p>' + text(refused.error || 'The server refused an answer.') + '</p>');
          }
          done();
        });
      } });
      timeline.push({ type: jsPsychHtmlButtonResponse, choices: ['Start the study'],
        stimulus: '<p class="bm-note">Thank you. Now the study itself: ' + session.hit.questions.length + ' questions.</p>' });
    }
    todo.forEach((q) => timeline.push(questionTrial(q, 'hit', q.question, session.hit.questions.length, onAnswer, { worker, hit: session.hit.id })));
    timeline.push({ type: jsPsychCallFunction, async: true, func: (done) => {
      message('<p>Saving your answers…</p>');
      Promise.all(pending).then(() => api('/api/complete', { assignment: session.assignment, token: session.token }))
        .then((r) => { done(); finished(r); });
    } });
    jsPsych.run(timeline);
  }

  function finished(r) {
    if (r.status !== 200) return message('<p>' + text(r.json.error || ('Error ' + r.status)) + '</p>');
    localStorage.removeItem(storeKey);
    const url = r.json.redirect_url;
    message('<h3>' + text(r.json.message) + '</h3>' +
      (r.json.code ? '<p>Your completion code: <span class="bm-code" id="bm-completion-code">' + text(r.json.code) + '</span></p>' : '') +
      (url ? '<p><a id="bm-return" href="' + text(url) + '">Return to Prolific</a> (you will be sent there in a few seconds)</p>' : ''));
    if (url && /^https?:\/\//.test(url) && !params.has('no_redirect')) setTimeout(() => { location.href = url; }, 4000);
  }

  function screenedOut(code) {
    localStorage.removeItem(storeKey);
    message('<h3>Thank you</h3><p>Unfortunately the practice answers did not match what this study needs, so it ends here.</p>' +
      (code ? '<p>Your code for Prolific: <span class="bm-code">' + text(code) + '</span></p>' : ''));
  }

  // ---- Lab mode (opened from disk) ------------------------------------------------------
  function lab() {
    const study = window.BLENDMETRIC_STUDY;
    if (!study) return message('<p>study-data.js is missing: open the index.html inside a study folder.</p>');
    const participant = worker || 'lab-' + Math.random().toString(36).slice(2, 10);
    const wanted = safeId(params.get('hit'));
    const hit = study.hits.find((h) => h.id === wanted) || study.hits[Math.floor(Math.random() * study.hits.length)];
    const rows = [];
    const onAnswer = (q, phase, data) => rows.push({ q, phase, choice: data.choice, rt: data.rt });
    const jsPsych = initJsPsych({ display_element: target });
    // As in jsPsych's own examples: a lab can save jsPsych.data.get().csv() from the
    // console or its own wrapper; `blendmetric study import --jspsych` reads that file.
    window.jsPsych = jsPsych;
    const timeline = consentTrials(study);
    timeline[0].on_finish = (data) => {
      if (data.response !== 0) jsPsych.abortExperiment('<p>You chose not to take part.</p>');
    };
    timeline.push(preload(hit, study.qualification));
    study.qualification.forEach((q) => timeline.push(questionTrial(q, 'qualification', q.question, study.qualification.length, onAnswer, { worker: participant, hit: hit.id })));
    hit.questions.forEach((q) => timeline.push(questionTrial(q, 'hit', q.question, hit.questions.length, onAnswer, { worker: participant, hit: hit.id })));
    jsPsych.run(timeline).then(() => {
      if (rows.length === 0) return;
      const csv = study.type === 'categorisation' ? categorisationCsv(participant, hit, rows) : responsesCsv(participant, hit, rows);
      const name = 'responses-' + participant + '-' + hit.id + '.csv';
      const url = URL.createObjectURL(new Blob([csv], { type: 'text/csv' }));
      message('<h3>' + text(study.completion_message || 'Thank you!') + '</h3><p>The answers are saved as a CSV file: ' +
        '<a id="bm-download" download="' + text(name) + '" href="' + url + '">download ' + text(name) + '</a>.</p>');
      document.getElementById('bm-download').click();
    });
  }

  function cell(s) {
    s = String(s);
    return /[",\n\r]/.test(s) ? '"' + s.replace(/"/g, '""') + '"' : s;
  }
  // The responses format of `blendmetric aggregate`.
  function responsesCsv(participant, hit, rows) {
    const out = ['worker,hit,question,triplet,ref,a,c,choice,rt_ms,control,qualification'];
    for (const r of rows) {
      const qual = r.phase === 'qualification';
      out.push([participant, qual ? 'qualification' : hit.id, r.q.question, qual ? r.q.item : r.q.triplet, r.q.ref, r.q.a, r.q.c,
        r.choice, r.rt, r.q.control ? 1 : 0, qual ? 1 : 0].map(cell).join(','));
    }
    return out.join('\n') + '\n';
  }
  function categorisationCsv(participant, hit, rows) {
    const out = ['worker,hit,question,face,choice,rt_ms'];
    for (const r of rows) out.push([participant, hit.id, r.q.question, r.q.face, r.choice, r.rt].map(cell).join(','));
    return out.join('\n') + '\n';
  }

  if (offline) lab(); else served().catch((e) => message('<p>Something went wrong: ' + text(e.message) + '</p>'));
})();
