// Colours of the report: by face and by surface kind from the palette cloud2cad embeds in the
// page (its one palette: the STEP faces and the segments PLY have the same colours), and a
// residual heat map with its colour bar.

export const KIND_COLOURS = {};
export let UNASSIGNED = [0.62, 0.62, 0.62];
let faceColours = [];

// The page's palette: {kinds: {plane: [r, g, b], ...}, faces: [[r, g, b] per face id], unassigned}.
export function usePalette(palette) {
  Object.assign(KIND_COLOURS, palette.kinds);
  UNASSIGNED = palette.unassigned;
  faceColours = palette.faces;
}

export function faceColour(face) {
  return face >= 0 && face < faceColours.length ? faceColours[face] : UNASSIGNED;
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
