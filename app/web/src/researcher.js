// Researcher view: progress and export, with the token from the URL fragment (never
// sent in a URL, so it stays out of server logs). Values are inserted as text.
(function () {
  'use strict';
  const token = new URLSearchParams(location.hash.slice(1)).get('token') || '';
  const headers = { Authorization: 'Bearer ' + token };
  const table = document.getElementById('progress');
  const status = document.getElementById('status');
  function row(k, v) {
    const tr = table.insertRow();
    tr.insertCell().textContent = k;
    tr.insertCell().textContent = typeof v === 'object' && v !== null ? JSON.stringify(v) : String(v);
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
    row('workers (screened out)', p.workers + ' (' + p.workers_screened_out + ')');
    row('answers stored', p.answers);
    row('votes per item (min / mean / max)', p.votes_per_item.min + ' / ' + p.votes_per_item.mean.toFixed(2) + ' / ' + p.votes_per_item.max);
    row('median minutes to complete a HIT', p.minutes_to_complete_median === null ? '—' : p.minutes_to_complete_median.toFixed(1));
    if (p.quality && p.quality.hits !== undefined) {
      row('HITs judged / rejected by the quality rules', p.quality.hits_judged + ' / ' + p.quality.hits_rejected);
      row('workers failing qualification / dropped', p.quality.workers_failed_qualification + ' / ' + p.quality.workers_dropped);
    } else if (p.quality) {
      row('quality rules', p.quality.note || '');
    }
  }
  document.getElementById('export').addEventListener('click', async () => {
    const r = await fetch('/api/researcher/responses.csv', { headers, cache: 'no-store' });
    if (r.status !== 200) { status.textContent = 'export failed: ' + r.status; return; }
    const a = document.createElement('a');
    a.href = URL.createObjectURL(await r.blob());
    a.download = 'responses.csv';
    a.click();
  });
  refresh();
  setInterval(refresh, 10000);
})();
