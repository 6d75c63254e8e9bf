// The Blendmetric crowd experiment. Two ways to run:
//  - served by `blendmetric serve`: the worker id comes from Prolific's PROLIFIC_PID
//    (or ?worker=ID). Before consent the page asks the server what this participant
//    meets (/api/status): a full study, a finished or screened-out participant, or a HIT
//    to resume are shown at once, without consent again. Every answer is sent as it is
//    given and retried until the server has stored it; a reload, another tab or another
//    browser resumes the same HIT (the last page to open holds it: the others are told);
//    the end redirects to Prolific. Every refusal of the server becomes a participant page
//    (pages below), and a lost connection is shown and recovers by itself.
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
  // This page load: the server gives the HIT to the page that asked for it last.
  const pageId = Array.from(crypto.getRandomValues(new Uint8Array(8)), (b) => b.toString(16).padStart(2, '0')).join('');
  // How to leave a Prolific study without completing it, in Prolific's words.
  const RETURN = 'please return the study: on Prolific\'s page of this study, click “Cancel participation”.';

  function message(html, id) {
    target.innerHTML = '<div class="jspsych-content-wrapper"><div class="jspsych-content bm-note"' +
      (id ? ' id="' + id + '"' : '') + '>' + html + '</div></div>';
  }
  // jsPsych keeps what its display element holds: a new timeline starts on an empty page.
  function newJsPsych(options) {
    target.replaceChildren();
    return initJsPsych(Object.assign({ display_element: target }, options));
  }
  function text(s) {  // for anything that came over the network or from the URL
    const d = document.createElement('div');
    d.textContent = String(s);
    return d.innerHTML;
  }
  function button(label, id, onClick) {
    const b = document.createElement('button');
    b.type = 'button';
    b.className = 'jspsych-btn';
    b.id = id;
    b.textContent = label;
    b.addEventListener('click', onClick);
    target.querySelector('.jspsych-content').append(b);
  }

  // ---- Talking to the server -------------------------------------------------------
  async function api(path, body) {  // one try; throws when the server cannot be reached
    const res = await fetch(path, body === undefined ? { cache: 'no-store' } : {
      method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body), cache: 'no-store',
    });
    let json = {};
    try { json = await res.json(); } catch (e) { /* empty */ }
    return { status: res.status, json };
  }
  // The connection: a banner while requests fail, gone when one gets through. Waits
  // between tries can be cut short by its "Try again now".
  const wakers = new Set();
  function nap(ms) {
    return new Promise((resolve) => {
      const done = () => { clearTimeout(t); wakers.delete(done); resolve(); };
      const t = setTimeout(done, ms);
      wakers.add(done);
    });
  }
  let banner = null;
  function connection(ok) {
    if (ok) {
      if (banner) banner.remove();
      banner = null;
      return;
    }
    if (banner) return;
    banner = document.createElement('div');
    banner.id = 'bm-connection-lost';
    banner.setAttribute('role', 'alert');
    banner.innerHTML = '<b>Connection lost.</b> Please keep this page open: it reconnects by itself, ' +
      'and every answer you gave is kept here and saved as soon as the connection is back. ';
    const retry = document.createElement('button');
    retry.type = 'button';
    retry.textContent = 'Try again now';
    retry.addEventListener('click', () => [...wakers].forEach((w) => w()));
    banner.append(retry);
    document.body.prepend(banner);  // above the page, pushing it down: nothing hidden
  }
  // Asks until the server answers (any status but a plain rate limit).
  async function reach(path, body) {
    for (let attempt = 0; ; ++attempt) {
      try {
        const r = await api(path, body);
        connection(true);
        if (r.status !== 429 || r.json.status === 'busy') return r;
      } catch (e) {
        connection(false);
      }
      await nap(Math.min(4000, 250 * 2 ** attempt));
    }
  }

  // ---- The participant's pages -------------------------------------------------------
  function codePage(id, title, body, code, url) {
    message('<h2>' + title + '</h2>' + body +
      (code ? '<p>Your code for Prolific: <span class="bm-code" id="bm-code">' + text(code) + '</span></p>' : '') +
      (url ? '<p><a id="bm-return" href="' + text(url) + '">Go back to Prolific</a> (you are taken there in a few seconds)</p>' : ''), id);
    if (url && /^https?:\/\//.test(url) && !params.has('no_redirect')) setTimeout(() => { location.href = url; }, 4000);
  }
  const pages = {
    complete(r) {
      localStorage.removeItem(storeKey);
      codePage('bm-page-complete', text(r.message || 'Thank you!'),
        '<p>You have completed this study; your answers are saved.</p>', r.code, r.redirect_url);
    },
    screenedOut(r) {
      localStorage.removeItem(storeKey);
      codePage('bm-page-screened', 'Thank you',
        '<p>Some practice answers differed from the expected ones, so the study ends here, as the ' +
        'instructions said. Please submit the code below on Prolific.</p>', r.screened_out_code, r.redirect_url);
    },
    full() {
      localStorage.removeItem(storeKey);
      message('<h2>This study is full</h2><p>Every place in this study has been taken, so there is no ' +
        'task for you this time. Thank you for your interest.</p><p>On Prolific, ' + RETURN + '</p>', 'bm-page-full');
    },
    declined() {
      message('<h2>You chose not to take part</h2><p>Thank you. Nothing was recorded. On Prolific, ' + RETURN +
        '</p>', 'bm-page-declined');
    },
    timedOut(r, restart) {
      const minutes = r.minutes ? ' (' + text(Math.round(r.minutes * 10) / 10) + ' minutes without an answer)' : '';
      message('<h2>Your time ran out</h2><p>This page waited too long' + minutes + ', so your place was ' +
        'given to someone else and the questions cannot be finished here.</p>' +
        (r.can_restart === false ? '<p>The study has no other place free now. On Prolific, ' + RETURN + '</p>'
          : '<p>You can start again with new questions (the practice is not repeated), or, on Prolific, ' + RETURN + '</p>'),
      'bm-page-timeout');
      if (r.can_restart !== false) button('Start again', 'bm-restart', () => { localStorage.removeItem(storeKey); restart(); });
    },
    moved(resume) {
      message('<h2>This study continues in another tab</h2><p>You opened this study again in another tab ' +
        'or browser, so it goes on there, where every question not yet saved is asked again. ' +
        'You can close this tab.</p>', 'bm-page-moved');
      button('Continue in this tab instead', 'bm-take-back', resume);
    },
    busy(again) {
      message('<h2>Please wait a moment</h2><p>Many people on your network are starting this study at ' +
        'once. This page tries again by itself in a minute; please keep it open.</p>', 'bm-page-busy');
      setTimeout(again, 60000);
    },
    error(r) {
      message('<h2>Something went wrong</h2><p>The study server said: ' + text(r.json.error || ('error ' + r.status)) +
        '.</p><p>Please reload the page. If it happens again, ' + RETURN + ' and write to the researcher ' +
        'through Prolific\'s messages.</p>', 'bm-page-error');
    },
  };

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

  function practiceIntro(study, n) {
    return '<p class="bm-note">First ' + n + ' practice questions whose answers are clear. ' +
      (study.practice_decides
        ? '<b>They decide whether you continue:</b> if one is answered differently from the expected answer, the ' +
          'study ends after the practice and you get a code for Prolific.'
        : 'They check that the task works for you.') + '</p>';
  }

  // ---- Served mode --------------------------------------------------------------------
  function saved() {
    try { return JSON.parse(localStorage.getItem(storeKey) || '{}'); } catch (e) { return {}; }
  }

  async function served() {
    message('<p>Loading the study…</p>');
    const info = await reach('/api/study');
    if (info.status !== 200) return pages.error(info);
    const study = info.json;
    if (!worker) {
      const jsPsych = newJsPsych({ on_finish: () => message(
        '<h3>Preview</h3><p>This is a preview of the study. Open it from Prolific to take part.</p>') });
      return jsPsych.run(consentTrials(study));
    }
    const mine = saved();
    const st = await reach('/api/status', { worker, token: mine.token || '', assignment: mine.assignment || '' });
    if (st.status !== 200) return pages.error(st);
    const restart = () => startHit(study);
    switch (st.json.status) {
      case 'complete': return pages.complete(st.json);
      case 'screened_out': return pages.screenedOut(st.json);
      case 'full': return pages.full();
      case 'timed_out': return pages.timedOut(st.json, restart);
      case 'active': return startHit(study);  // consent was given in this or another browser
      default: break;
    }
    const jsPsych = newJsPsych();
    const timeline = consentTrials(study);
    let agreed = false;
    timeline[0].on_finish = (data) => {
      agreed = data.response === 0;
      if (!agreed) jsPsych.abortExperiment('');
    };
    await jsPsych.run(timeline);
    if (!agreed) return pages.declined();
    startHit(study);
  }

  async function startHit(study) {
    message('<p>Preparing your questions…</p>');
    const mine = saved();
    const s = await reach('/api/session', {
      worker, token: mine.token || '', page: pageId,
      study_id: safeId(params.get('STUDY_ID')), session_id: safeId(params.get('SESSION_ID')),
    });
    if (s.status === 403 && s.json.status === 'screened_out') return pages.screenedOut(s.json);
    if (s.status === 429) return pages.busy(() => startHit(study));
    if (s.status !== 200) return pages.error(s);
    if (s.json.status === 'full') return pages.full();
    if (s.json.status === 'complete') return pages.complete(s.json);
    runHit(study, s.json);
  }

  // One HIT in this page. Answers are delivered in the background (the next question does
  // not wait for the network); a refusal ends the HIT here with its page at once.
  function runHit(study, session) {
    const state = { assignment: session.assignment, token: session.token, page: pageId };
    localStorage.setItem(storeKey, JSON.stringify(state));
    const jsPsych = newJsPsych();
    let closed = false, ran = null;
    const close = (show) => {
      if (closed) return;
      closed = true;
      watch.stop();
      window.removeEventListener('storage', onStorage);
      jsPsych.abortExperiment('');
      ran.then(show);
    };
    const restart = () => startHit(study);
    const refused = (r) => {
      if (r.json.status === 'moved') close(() => pages.moved(restart));
      else if (r.json.status === 'timed_out') close(() => pages.timedOut({ minutes: 0, can_restart: true }, restart));
      else if (r.json.status === 'screened_out') close(() => pages.screenedOut(r.json));
      else close(() => pages.error(r));
    };
    // Another tab of this browser took the HIT over: say so now, not at the next answer.
    const onStorage = (e) => {
      if (e.key !== storeKey) return;
      let now = {};
      try { now = JSON.parse(e.newValue || '{}'); } catch (x) { /* ignore */ }
      if (now.page && now.page !== pageId) close(() => pages.moved(restart));
    };
    window.addEventListener('storage', onStorage);
    const watch = timeoutWatch(session, state, (r) => close(() => {
      if (r.status === 'complete') pages.complete(r);
      else if (r.status === 'screened_out') pages.screenedOut(r);
      else pages.timedOut(r, restart);
    }));
    const pending = [];
    let verdict = null;  // the last qualification reply with a verdict
    const deliver = async (body) => {
      for (let attempt = 0; ; ++attempt) {
        try {
          const r = await api('/api/answer', body);
          connection(true);
          if (r.status === 200) {
            watch.contact(true);
            if (r.json.qualified !== undefined) verdict = r.json;
            return;
          }
          if (r.status >= 400 && r.status < 500 && r.status !== 429) return refused(r);
        } catch (e) {
          connection(false);
        }
        await nap(Math.min(4000, 250 * 2 ** attempt));
      }
    };
    const onAnswer = (q, phase, data) => {
      if (closed) return;
      pending.push(deliver({ assignment: session.assignment, token: session.token, page: pageId, phase,
        question: q.question, choice: data.choice, rt_ms: data.rt }));
    };
    const doneHit = new Set(session.answered.hit), doneQual = new Set(session.answered.qualification);
    const qual = session.qualification.filter((q) => !doneQual.has(q.question));
    const todo = session.hit.questions.filter((q) => !doneHit.has(q.question));
    const who = { worker, hit: session.hit.id };
    const timeline = [preload(session.hit, session.qualification)];
    if (session.qualification.length > 0) {
      if (doneQual.size === 0) {
        timeline.push({ type: jsPsychHtmlButtonResponse, choices: ['Start the practice'],
          stimulus: practiceIntro(study, session.qualification.length) });
      }
      qual.forEach((q) => timeline.push(questionTrial(q, 'qualification', q.question, session.qualification.length, onAnswer, who)));
      timeline.push({ type: jsPsychCallFunction, async: true, func: (done) => {
        Promise.all(pending).then(() => {
          if (verdict && verdict.qualified === false && verdict.screened_out_code !== undefined) {
            close(() => pages.screenedOut(verdict));
          }
          done();
        });
      } });
      timeline.push({ type: jsPsychHtmlButtonResponse, choices: ['Start the study'],
        stimulus: '<p class="bm-note">Thank you. Now the study itself: ' + session.hit.questions.length + ' questions.</p>' });
    }
    todo.forEach((q) => timeline.push(questionTrial(q, 'hit', q.question, session.hit.questions.length, onAnswer, who)));
    timeline.push({ type: jsPsychCallFunction, async: true, func: (done) => {
      message('<p>Saving your answers…</p>', 'bm-saving');
      Promise.all(pending).then(async () => {
        if (closed) return done();
        const r = await reach('/api/complete', { assignment: session.assignment, token: session.token });
        if (closed) return done();
        closed = true;
        watch.stop();
        window.removeEventListener('storage', onStorage);
        done();
        if (r.status === 200) return pages.complete(r.json);
        // Not every question stored (another tab's answer was refused meanwhile): ask the
        // rest, in this page.
        if (r.status === 409) return restart();
        if (r.json.status === 'timed_out') return pages.timedOut({ minutes: 0, can_restart: true }, restart);
        pages.error(r);
      });
    } });
    ran = jsPsych.run(timeline);
  }

  // Warns before the HIT's place is given to someone else (the claim's timeout while nothing
  // is answered, then the HIT's after the last answer): from `warn` seconds before it a
  // notice counts down with a "Continue" that keeps the place (a break can go on as long
  // as the participant comes back before each countdown ends). Past the timeout the
  // server is asked, and a HIT it gave away ends with the timeout page.
  function timeoutWatch(session, state, onGone) {
    let answered = session.answered.hit.length + session.answered.qualification.length > 0;
    let last = performance.now(), notice = null, checking = false;
    const limit = () => (answered ? session.hit_timeout_seconds : session.claim_timeout_seconds) || 1800;
    const warnBefore = () => Math.min(120, limit() / 4);
    const hide = () => { if (notice) notice.remove(); notice = null; };
    const contact = (gotAnswer) => {
      last = performance.now();
      if (gotAnswer) answered = true;
      hide();
    };
    // "Continue": the HIT is resumed (which keeps its place) only while the server still
    // holds it for this participant; asking for a session otherwise would start a new one.
    const keep = async () => {
      const st = await reach('/api/status', { worker, token: state.token, assignment: state.assignment });
      if (st.json.status !== 'active') return tick(true);
      const r = await reach('/api/session', { worker, token: state.token, page: pageId });
      if (r.status === 200 && r.json.assignment === state.assignment) contact(false);
      else tick(true);
    };
    const tick = async (force) => {
      const idle = (performance.now() - last) / 1000, left = limit() - idle;
      if (left <= 0 || force === true) {
        if (checking) return;
        checking = true;
        const r = await reach('/api/status', { worker, token: state.token, assignment: state.assignment });
        checking = false;
        if (r.json.status === 'active') return;  // the server still holds it (an answer in flight)
        if (r.json.status === 'timed_out' || r.json.status === 'complete' || r.json.status === 'screened_out') return onGone(r.json);
        return onGone({ status: 'timed_out', minutes: limit() / 60, can_restart: r.json.status === 'open' });
      }
      if (left > warnBefore()) return hide();
      if (!notice) {
        notice = document.createElement('div');
        notice.id = 'bm-timeout-warning';
        notice.setAttribute('role', 'alertdialog');
        notice.innerHTML = '<p><b>Are you still there?</b> Your place in this study is kept for another ' +
          '<span id="bm-timeout-left"></span>. Press Continue to keep it; you can take a break and ' +
          'continue later, as long as you press Continue before the time runs out.</p>';
        const b = document.createElement('button');
        b.type = 'button';
        b.className = 'jspsych-btn';
        b.id = 'bm-keep';
        b.textContent = 'Continue';
        b.addEventListener('click', keep);
        notice.append(b);
        document.body.append(notice);
      }
      const s = Math.max(0, Math.ceil(left));
      notice.querySelector('#bm-timeout-left').textContent = Math.floor(s / 60) + ':' + String(s % 60).padStart(2, '0');
    };
    const timer = setInterval(tick, 1000);
    const onVisible = () => { if (!document.hidden) tick(); };  // a phone woken after a while
    document.addEventListener('visibilitychange', onVisible);
    return {
      contact,
      stop() { clearInterval(timer); document.removeEventListener('visibilitychange', onVisible); hide(); },
    };
  }

  // ---- Lab mode (opened from disk) ------------------------------------------------------
  // study-data.js is loaded only here: the server does not serve it (it holds the
  // qualification answers), so a served page must not ask for it.
  function loadLabData() {
    const s = document.createElement('script');
    s.src = 'study-data.js';
    s.onload = lab;
    s.onerror = () => message('<p>study-data.js is missing: open the index.html inside a study folder.</p>');
    document.head.append(s);
  }

  function lab() {
    const study = window.BLENDMETRIC_STUDY;
    if (!study) return message('<p>study-data.js is missing: open the index.html inside a study folder.</p>');
    const participant = worker || 'lab-' + Math.random().toString(36).slice(2, 10);
    const wanted = safeId(params.get('hit'));
    const hit = study.hits.find((h) => h.id === wanted) || study.hits[Math.floor(Math.random() * study.hits.length)];
    const rows = [];
    const onAnswer = (q, phase, data) => rows.push({ q, phase, choice: data.choice, rt: data.rt });
    const jsPsych = newJsPsych();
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

  if (offline) loadLabData(); else served().catch((e) => message('<p>Something went wrong: ' + text(e.message) + '. Please reload the page.</p>'));
})();
