// Reads the report and the scene that cloud2cad embedded in the page (script tags of type
// application/json; binary arrays as little-endian base64).

function decode(base64, Type) {
  if (!base64) return new Type(0);
  const bin = atob(base64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer);
}

function json(id) {
  const el = document.getElementById(id);
  if (!el) throw new Error(`the page has no ${id} data`);
  return JSON.parse(el.textContent);
}

// STEP unit names as a person writes them.
const UNIT_SYMBOLS = { MM: 'mm', CM: 'cm', M: 'm', KM: 'km', INCH: 'in', IN: 'in', FT: 'ft', FOOT: 'ft', MI: 'mi' };

export function loadReport() {
  const report = json('c2c-report');
  const s = json('c2c-scene');
  const scene = {
    title: s.title,
    unit: UNIT_SYMBOLS[String(s.unit).toUpperCase()] ?? s.unit,
    origin: s.origin,
    viewFrom: s.view_from,
    totalPoints: s.total_points,
    positions: decode(s.points.positions, Float32Array),
    labels: decode(s.points.labels, Int32Array),
    residuals: decode(s.points.residuals, Float32Array),
    mesh: {
      positions: decode(s.mesh.positions, Float32Array),
      normals: decode(s.mesh.normals, Float32Array),
      indices: decode(s.mesh.indices, Uint32Array),
      vertexFace: decode(s.mesh.vertex_face, Int32Array),
    },
    edges: {},
    palette: s.palette,
  };
  for (const kind of ['exact', 'tangent', 'approximate'])
    scene.edges[kind] = decode(s.edges[kind], Float32Array);
  return { report, scene };
}
