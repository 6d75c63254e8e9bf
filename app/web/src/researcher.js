// Researcher view: progress, the vote histogram, the participant list and the exports,
// with the token from the URL fragment (never sent in a URL, so it stays out of server
// logs). Values are inserted as text.
(function () {
  'use strict';
  const token = new URLSearchParams(location.hash.slice(1)).get('token') || '';
  const headers = { Authorization: 'Bearer ' + token };
  const table = document.getElementById('progress');
  const status = document.getElementById('status');
  const svgNs = 'http://www.w3.org/2000/svg';
  function row(k, v) {
    const tr = table.insertRow();
    tr.insertCell().textContent = k;
    tr.insertCell().textContent = typeof v === 'object' && v !== null ? JSON.stringify(v) : String(v);
  }
  function el(name, attrs, text) {
    const e = document.createElementNS(svgNs, name);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    return e;
  }
  // The histogram {votes: items} as bars (an SVG drawn here: nothing to load).
  function histogram(hist) {
    const keys = Object.keys(hist).map(Number).sort((a, b) => a - b);
    const box = document.getElementById('histogram');
    box.replaceChildren();
    if (keys.length === 0) return;
    const lo = keys[0], hi = keys[keys.length - 1], n = hi - lo + 1;
    const most = Math.max(...Object.values(hist));
    const w = 480, h = 200, left = 40, bottom = 30, bar = (w - left - 10) / n;
    const svg = el('svg', { viewBox: `0 0 ${w} ${h}`, width: w, height: h, role: 'img',
      'aria-label': 'items per number of votes' });
    svg.append(el('line', { x1: left, y1: h - bottom, x2: w - 10, y2: h - bottom, stroke: '#333' }));
    svg.append(el('text', { x: 4, y: 14, 'font-size': 12 }, 'items'));
    svg.append(el('text', { x: w - 10, y: h - 4, 'font-size': 12, 'text-anchor': 'end' }, 'votes'));
    for (let v = lo; v <= hi; ++v) {
      const count = hist[String(v)] || 0, bh = (h - bottom - 24) * count / most, x = left + (v - lo) * bar;
      svg.append(el('rect', { x: x + 1, y: h - bottom - bh, width: Math.max(1, bar - 2), height: bh, fill: '#2a6fdb' }));
      if (n <= 30 || v % Math.ceil(n / 15) === 0)
        svg.append(el('text', { x: x + bar / 2, y: h - bottom + 14, 'font-size': 11, 'text-anchor': 'middle' }, String(v)));
      if (count > 0)
        svg.append(el('text', { x: x + bar / 2, y: h - bottom - bh - 3, 'font-size': 10, 'text-anchor': 'middle' }, String(count)));
    }
    box.append(svg);
  }
  const columns = ['worker', 'session_id', 'study_id', 'status', 'code', 'hit', 'answers', 'practice_answers', 'started', 'completed'];
  const when = (t) => (t ? new Date(t * 1000).toISOString().replace('T', ' ').slice(0, 19) : '');
  let participants = [];
  function participantTable(list) {
    const t = document.getElementById('participants');
    t.replaceChildren();
    const head = t.createTHead().insertRow();
    for (const c of columns) {
      const th = document.createElement('th');
      th.textContent = c;
      head.append(th);
    }
    const body = t.createTBody();
    for (const p of list) {
      const tr = body.insertRow();
      for (const c of columns) tr.insertCell().textContent = c === 'started' || c === 'completed' ? when(p[c]) : String(p[c] ?? '');
    }
  }
  async function refresh() {
    const r = await fetch('/api/researcher/progress', { headers, cache: 'no-store' });
    const p = await r.json();
    if (r.status !== 200) { status.textContent = p.error || ('error ' + r.status); return; }
    status.textContent = 'Updated ' + new Date().toLocaleTimeString();
    table.replaceChildren();
    row('study type', p.type);
    row('HITs planned / composed', p.hits_planned + ' / ' + p.hits_composed);
    row('workers per HIT', p.workers_per_hit);
    row('assignments by status', p.assignments);
    row('participants', p.workers);
    // One source for the practice counts: the server's own verdicts (the quality rules
    // below only see the participants who completed a HIT).
    row('practice passed / screened out', p.workers_qualified + ' / ' + p.workers_screened_out);
    row('answers stored', p.answers);
    row('votes per item (min / mean / max)', p.votes_per_item.min + ' / ' + p.votes_per_item.mean.toFixed(2) + ' / ' + p.votes_per_item.max);
    row('median minutes to complete a HIT', p.minutes_to_complete_median === null ? '—' : p.minutes_to_complete_median.toFixed(1));
    if (p.quality && p.quality.hits !== undefined) {
      row('completed HITs judged / rejected by the quality rules', p.quality.hits_judged + ' / ' + p.quality.hits_rejected);
      row('completing participants dropped by the quality rules', p.quality.workers_dropped);
    } else if (p.quality) {
      row('quality rules', p.quality.note || '');
    }
    histogram(p.votes_per_item.histogram);
    const l = await fetch('/api/researcher/participants', { headers, cache: 'no-store' });
    if (l.status === 200) {
      participants = (await l.json()).participants;
      participantTable(participants);
    }
  }
  function download(name, blob) {
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = name;
    a.click();
  }
  document.getElementById('export').addEventListener('click', async () => {
    const r = await fetch('/api/researcher/responses.csv', { headers, cache: 'no-store' });
    if (r.status !== 200) { status.textContent = 'export failed: ' + r.status; return; }
    download('responses.csv', await r.blob());
  });
  document.getElementById('export-participants').addEventListener('click', () => {
    const cell = (s) => (/[",\n\r]/.test(s) ? '"' + s.replace(/"/g, '""') + '"' : s);
    const lines = [columns.join(',')].concat(participants.map((p) =>
      columns.map((c) => cell(c === 'started' || c === 'completed' ? when(p[c]) : String(p[c] ?? ''))).join(',')));
    download('participants.csv', new Blob([lines.join('\n') + '\n'], { type: 'text/csv' }));
  });
  refresh();
  setInterval(refresh, 10000);
})();
