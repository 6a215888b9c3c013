// Colours of the report: by face (golden-angle hues, as the segments PLY), by surface kind (as
// the STEP faces), and a residual heat map with its colour bar.

export const KIND_COLOURS = {
  plane: [0.36, 0.55, 0.85],
  cylinder: [0.88, 0.65, 0.24],
  sphere: [0.35, 0.70, 0.42],
  cone: [0.78, 0.37, 0.72],
  torus: [0.85, 0.38, 0.30],
  bspline: [0.55, 0.48, 0.36],
  unknown: [0.60, 0.60, 0.60],
};
export const UNASSIGNED = [0.62, 0.62, 0.62];

export function faceColour(face) {
  if (face < 0) return UNASSIGNED;
  const h = ((face * 0.618033988749895) % 1) * 6;
  const i = Math.floor(h), f = h - i;
  const v = 230 / 255, s = 0.75, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  return [[v, t, p], [q, v, p], [p, v, t], [p, q, v], [t, p, v], [v, p, q]][i % 6];
}

// A perceptually ordered ramp from dark blue through green and yellow to red; x in [0, 1].
const RAMP = [[0.19, 0.07, 0.23], [0.16, 0.47, 0.87], [0.10, 0.80, 0.68], [0.64, 0.99, 0.24],
              [0.98, 0.73, 0.22], [0.85, 0.22, 0.05], [0.48, 0.02, 0.01]];
export function heat(x) {
  const t = Math.min(Math.max(x, 0), 1) * (RAMP.length - 1);
  const i = Math.min(Math.floor(t), RAMP.length - 2), f = t - i;
  return RAMP[i].map((c, k) => c + (RAMP[i + 1][k] - c) * f);
}

export function css(rgb) {
  return `rgb(${rgb.map((c) => Math.round(c * 255)).join(',')})`;
}

// Draws the colour bar of the residual view: 0 .. max in the scan's units.
export function drawColourBar(el, max, unit) {
  el.innerHTML = '';
  const title = document.createElement('div');
  title.textContent = `|residual| (${unit})`;
  const canvas = document.createElement('canvas');
  canvas.width = 220; canvas.height = 14;
  const g = canvas.getContext('2d');
  for (let x = 0; x < canvas.width; x++) {
    g.fillStyle = css(heat(x / (canvas.width - 1)));
    g.fillRect(x, 0, 1, canvas.height);
  }
  const ticks = document.createElement('div');
  ticks.style.cssText = 'display:flex;justify-content:space-between;width:220px';
  for (const f of [0, 0.5, 1]) {
    const s = document.createElement('span');
    s.textContent = (f * max).toPrecision(2) + (f === 1 ? '+' : '');
    ticks.appendChild(s);
  }
  el.append(title, canvas, ticks);
}
