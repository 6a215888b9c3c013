// The side panel: solid summary, the face table, rescan hints, relations and timings.
import { KIND_COLOURS, css } from './colours.js';

export function fmt(x, digits = 4) {
  if (typeof x !== 'number') return String(x);
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a >= 1e6 || a < 1e-3) return x.toExponential(digits - 1);
  return String(Number(x.toPrecision(digits)));
}

function vec(v) {
  return `[${v.map((c) => fmt(c)).join(', ')}]`;
}

// A surface parameter as a person reads it: numbers and short vectors as they are, the cone's
// angle in degrees; a grid of points (a B-spline's poles) by its size, a long list of numbers by
// its length (and its range when sorted, as knots are), a frame by its vectors. JSON writes a
// non-finite number as null.
function paramValue(k, v) {
  if (v === null || v === undefined) return '\u2013';
  if (typeof v === 'number') return k === 'half_angle' ? `${fmt((v * 180) / Math.PI)}\u00b0` : fmt(v);
  if (Array.isArray(v)) {
    const numbers = (a) => Array.isArray(a) && a.every((x) => typeof x === 'number');
    if (numbers(v)) {
      if (v.length <= 4) return vec(v);
      const sorted = v.every((x, i) => i === 0 || v[i - 1] <= x);
      return `${v.length} values${sorted ? `, ${fmt(v[0])} to ${fmt(v[v.length - 1])}` : ''}`;
    }
    if (v.every((row) => Array.isArray(row) && row.every(numbers))) {
      return `${v.length} \u00d7 ${Math.max(...v.map((row) => row.length))} grid`;
    }
    if (v.length <= 4) return `[${v.map((x) => paramValue(k, x)).join(', ')}]`;
    if (v.every(numbers)) return `${v.length} \u00d7 ${Math.max(...v.map((row) => row.length))} numbers`;
    return `${v.length} items`;
  }
  if (typeof v === 'object') {
    const parts = Object.entries(v).map(([key, x]) => `${key} ${paramValue(key, x)}`);
    return parts.length ? parts.join(', ') : '{}';
  }
  return String(v);
}

export function paramText(params) {
  return Object.entries(params || {})
    .map(([k, v]) => `${k} ${paramValue(k, v)}`)
    .join('; ');
}

function cell(tr, text, cls) {
  const td = document.createElement('td');
  td.textContent = text;
  if (cls) td.className = cls;
  tr.appendChild(td);
  return td;
}

function rows(table, items, fill, none) {
  const body = document.querySelector(`#${table} tbody`);
  body.innerHTML = '';
  if (!items.length && none) {
    const tr = document.createElement('tr');
    const td = cell(tr, none, 'muted');
    td.colSpan = 9;
    body.appendChild(tr);
  }
  items.forEach((item, i) => {
    const tr = document.createElement('tr');
    fill(tr, item, i);
    body.appendChild(tr);
  });
  return body;
}

export function buildTables(report, scene, onPickFace, onPickHint) {
  document.getElementById('title').textContent = `cloud2cad report: ${scene.title}`;
  const shown = scene.positions.length / 3;
  const summary = document.getElementById('summary');
  if (report.noise_rule) summary.title = `noise: ${report.noise_rule}`;
  summary.textContent =
    `${report.points.toLocaleString()} points` +
    (shown < report.points ? ` (${shown.toLocaleString()} shown)` : '') +
    `, spacing ${fmt(report.spacing)} ${scene.unit}, noise ${fmt(report.noise)} ${scene.unit}, ` +
    `${report.faces.length} faces`;

  const s = report.solid || {};
  const status = (ok, yes, no) => `<span class="${ok ? 'ok' : 'bad'}">${ok ? yes : no}</span>`;
  const solidRows = [
    ['closed', status(s.closed, 'closed solid', 'open faces')],
    ['valid (BRepCheck)', status(s.valid, 'valid', 'not valid')],
    ['volume', s.closed ? `${fmt(s.volume)} ${scene.unit}\u00b3` : '\u2013'],
    ['area', `${fmt(s.area)} ${scene.unit}\u00b2`],
    ['centroid', s.closed && s.centroid ? vec(s.centroid) : '\u2013'],
    ['principal moments', s.closed && s.principal_moments ? vec(s.principal_moments) : '\u2013'],
  ];
  if (s.repair) solidRows.push(['repair', s.repair]);
  if (s.note) solidRows.push(['why not closed', s.note]);
  if (s.dropped_bodies) solidRows.push(['bodies left out', `${s.dropped_bodies} apart from the part`]);
  rows('solid-table', solidRows, (tr, [k, v]) => {
    cell(tr, k, 'muted');
    cell(tr, '').innerHTML = v;
  });

  const objects = report.objects || [];
  document.getElementById('objects').hidden = !report.support;
  if (report.support)
    rows('object-table', objects, (tr, o) => {
      cell(tr, o.id, 'num');
      cell(tr, o.faces.join(', '));
      cell(tr, o.points.toLocaleString(), 'num');
      const n = o.solid.dropped_bodies || 0;
      const left = n ? `; ${n} ${n === 1 ? 'body' : 'bodies'} left out` : '';
      cell(tr, '').innerHTML = (o.solid.closed
        ? status(o.solid.valid, 'closed, valid', 'closed, not valid')
        : `<span class="bad">open faces</span>${o.solid.note ? `: ${o.solid.note}` : ''}`) + left;
      cell(tr, o.solid.closed ? `${fmt(o.solid.volume)} ${scene.unit}\u00b3` : '\u2013', 'num');
      cell(tr, (o.solid.inferred_faces || []).join(', '));
    }, 'none: the support holds nothing');

  const faceBody = rows('face-table', report.faces, (tr, f) => {
    tr.className = 'pick';
    tr.dataset.face = f.id;
    cell(tr, f.id, 'num');
    const kind = cell(tr, '');
    kind.innerHTML = `<span class="swatch" style="background:${css(KIND_COLOURS[f.type] || KIND_COLOURS.unknown)}"></span>${f.type}`;
    cell(tr, paramText(f.params), 'params');
    cell(tr, f.points.toLocaleString(), 'num');
    cell(tr, fmt(f.rms, 3), 'num');
    cell(tr, fmt(f.max_error, 3), 'num');
    cell(tr, fmt(f.area, 3), 'num');
    cell(tr, f.inferred ? 'inferred' : '');
    tr.addEventListener('click', () => onPickFace(f.id));
  });

  rows('hint-table', report.rescan || [], (tr, h, i) => {
    tr.className = 'pick';
    tr.dataset.hint = i;
    cell(tr, h.note);
    cell(tr, vec(h.center), 'params');
    cell(tr, h.points.toLocaleString(), 'num');
    tr.addEventListener('click', () => onPickHint(i));
  }, 'nothing stands out: every face is covered and explained');
  rows('relation-table', report.relations || [], (tr, r) => {
    cell(tr, r.kind);
    cell(tr, r.faces.join(', '));
    cell(tr, fmt(r.rms_change ?? 0, 3), 'num');
  }, 'none');
  rows('timing-table', Object.entries(report.timings || {}), (tr, [k, v]) => {
    cell(tr, k);
    cell(tr, fmt(v, 3), 'num');
  });
  return faceBody;
}

export function faceInfoHtml(face, unit) {
  const params = Object.entries(face.params || {})
    .map(([k, v]) => `<tr><td class="muted">${k}</td><td class="params">${paramValue(k, v)}</td></tr>`)
    .join('');
  return `<b>Face ${face.id}: ${face.type}</b>${face.inferred ? ' <i>(inferred: no point saw it)</i>' : ''}
    <table>${params}
    <tr><td class="muted">points</td><td>${face.points.toLocaleString()}</td></tr>
    <tr><td class="muted">rms / max error</td><td>${fmt(face.rms, 3)} / ${fmt(face.max_error, 3)} ${unit}</td></tr>
    <tr><td class="muted">area</td><td>${fmt(face.area, 4)} ${unit}\u00b2</td></tr></table>`;
}
