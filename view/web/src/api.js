// The server's API: JSON commands and binary geometry (view/blob.h: "TTHV",
// uint32 header length, JSON header, 4-byte aligned typed arrays).

const params = new URLSearchParams(window.location.search);
const token = params.get('token') || '';
if (token) {
  // The cookie the server set keeps a reload working; keep the token out
  // of the address bar (and of screenshots).
  window.history.replaceState(null, '', window.location.pathname);
}

export class ApiError extends Error {
  constructor(status, message) {
    super(message);
    this.status = status;
  }
}

async function request(path, options = {}) {
  const headers = Object.assign({}, options.headers || {});
  if (token) headers.Authorization = `Bearer ${token}`;
  const res = await fetch(path, Object.assign({}, options, { headers, credentials: 'same-origin' }));
  if (!res.ok) {
    let message = `${res.status} ${res.statusText}`;
    try {
      const j = await res.json();
      if (j.error) message = j.error;
    } catch (e) { /* not JSON */ }
    throw new ApiError(res.status, message);
  }
  return res;
}

export async function getJson(path) {
  return (await request(path)).json();
}

export async function postJson(path, body = {}) {
  const res = await request(path, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify(body),
  });
  return res.json();
}

// A binary answer as {meta, arrays: {name: TypedArray}}.
export async function getBlob(path) {
  const buf = await (await request(path)).arrayBuffer();
  const dv = new DataView(buf);
  const magic = String.fromCharCode(dv.getUint8(0), dv.getUint8(1), dv.getUint8(2), dv.getUint8(3));
  if (magic !== 'TTHV') throw new ApiError(0, `${path}: not a tthex view blob`);
  const n = dv.getUint32(4, true);
  const meta = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, 8, n)));
  const arrays = {};
  for (const a of meta.arrays) {
    const T = a.type === 'f32' ? Float32Array : Uint32Array;
    arrays[a.name] = new T(buf, a.offset, a.count);
  }
  return { meta, arrays };
}
