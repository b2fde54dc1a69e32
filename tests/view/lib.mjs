// Shared by the view tests and the bench: start `tthex view` on a mesh and
// Debian's chromium under playwright-core (no browser download).
import { spawn } from 'node:child_process';
import { existsSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join } from 'node:path';
import { createInterface } from 'node:readline';

export const SRC = process.env.TTHEX_SRC || join(import.meta.dirname, '..', '..');
export const TTHEX = process.env.TTHEX || join(SRC, 'build', 'tthex');

// playwright-core is a devDependency of view/web (npm ci there).
export function playwright() {
  const req = createRequire(join(SRC, 'view', 'web', 'package.json'));
  return req('playwright-core');
}

export function chromiumPath() {
  for (const p of [process.env.CHROMIUM, '/usr/bin/chromium', '/usr/bin/chromium-browser']) {
    if (p && existsSync(p)) return p;
  }
  throw new Error('no chromium: install Debian\'s chromium package (./test.sh does)');
}

export async function launchBrowser() {
  const { chromium } = playwright();
  return chromium.launch({
    executablePath: chromiumPath(),
    headless: true,
    // WebGL without a GPU: SwiftShader, which newer Chromium only uses when asked
    args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader',
      '--disable-gpu-sandbox', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--disable-quic'],
  });
}

// Starts `tthex view MESH --no-browser --port 0` in cwd; resolves to
// {url, base, token, proc, stderr(), stop()} once the URL line is printed.
export function startView(mesh, cwd, extra = []) {
  return new Promise((resolve, reject) => {
    const proc = spawn(TTHEX, ['view', mesh, '--no-browser', '--port', '0', ...extra],
      { cwd, stdio: ['ignore', 'pipe', 'pipe'] });
    let err = '';
    proc.stderr.on('data', (d) => { err += d; });
    const timer = setTimeout(() => reject(new Error(`tthex view printed no URL in 120 s: ${err}`)), 120000);
    proc.on('exit', (code) => { clearTimeout(timer); reject(new Error(`tthex view exited ${code}: ${err}`)); });
    const lines = createInterface({ input: proc.stdout });
    lines.once('line', (url) => {
      clearTimeout(timer);
      const u = new URL(url);
      const stop = () => new Promise((res) => {
        if (proc.exitCode !== null) return res(proc.exitCode);
        proc.removeAllListeners('exit');
        proc.once('exit', (code, sig) => res(code ?? sig));
        proc.kill('SIGTERM');
      });
      resolve({ url, base: u.origin, token: u.searchParams.get('token'), proc, stderr: () => err, stop });
    });
  });
}

// Waits until the page has loaded (and re-loaded `loads` times).
export async function waitReady(page, loads = 1, timeout = 120000) {
  await page.waitForFunction((n) => window.__tthex && window.__tthex.ready && window.__tthex.loads >= n
    && document.querySelector('#status:not(.busy)'), loads, { timeout });
  await page.waitForTimeout(150);  // the frame after the last requestAnimationFrame
}

// Decodes an 8-bit, non-interlaced PNG (what Chromium's screenshots are)
// into {width, height, channels, data}.
export function decodePng(buf) {
  const { inflateSync } = createRequire(import.meta.url)('node:zlib');
  if (buf.readUInt32BE(0) !== 0x89504e47) throw new Error('not a PNG');
  let off = 8, width = 0, height = 0, type = 0;
  const idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off), name = buf.toString('latin1', off + 4, off + 8);
    const body = buf.subarray(off + 8, off + 8 + len);
    if (name === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      if (body[8] !== 8 || body[12] !== 0) throw new Error('PNG: only 8-bit non-interlaced');
      type = body[9];
    } else if (name === 'IDAT') idat.push(body);
    off += 12 + len;
  }
  const ch = { 2: 3, 6: 4, 0: 1, 4: 2 }[type];
  if (!ch) throw new Error(`PNG: colour type ${type}`);
  const raw = inflateSync(Buffer.concat(idat)), stride = width * ch;
  const data = Buffer.alloc(stride * height);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)], src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const row = data.subarray(y * stride, (y + 1) * stride), up = y ? data.subarray((y - 1) * stride, y * stride) : null;
    for (let i = 0; i < stride; i++) {
      const a = i >= ch ? row[i - ch] : 0, b = up ? up[i] : 0, c = up && i >= ch ? up[i - ch] : 0;
      let p = 0;
      if (f === 1) p = a;
      else if (f === 2) p = b;
      else if (f === 3) p = (a + b) >> 1;
      else if (f === 4) {
        const q = a + b - c, pa = Math.abs(q - a), pb = Math.abs(q - b), pc = Math.abs(q - c);
        p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      row[i] = (src[i] + p) & 255;
    }
  }
  return { width, height, channels: ch, data };
}

// Fraction of pixels away from the background colour, and distinct colours.
export function pixelStats(img, bg = [0x2b, 0x31, 0x38]) {
  let fg = 0;
  const colours = new Set();
  for (let i = 0; i < img.width * img.height; i++) {
    const o = i * img.channels, r = img.data[o], g = img.data[o + 1], b = img.data[o + 2];
    if (Math.abs(r - bg[0]) + Math.abs(g - bg[1]) + Math.abs(b - bg[2]) > 30) fg++;
    if (colours.size < 5000) colours.add((r << 16) | (g << 8) | b);
  }
  return { foreground: fg / (img.width * img.height), colours: colours.size };
}

// Fraction of pixels that differ by more than a little between two images.
export function pixelDiff(a, b) {
  if (a.width !== b.width || a.height !== b.height) return 1;
  let n = 0;
  for (let i = 0; i < a.width * a.height; i++) {
    const o = i * a.channels, p = i * b.channels;
    if (Math.abs(a.data[o] - b.data[p]) + Math.abs(a.data[o + 1] - b.data[p + 1]) + Math.abs(a.data[o + 2] - b.data[p + 2]) > 24) n++;
  }
  return n / (a.width * a.height);
}

// The API from node: {status, body} (body parsed when JSON).
export async function api(v, path, body, headers = {}) {
  const h = Object.assign({ Authorization: `Bearer ${v.token}` }, headers);
  const init = body === undefined ? { headers: h } : { method: 'POST', headers: h, body: JSON.stringify(body) };
  const res = await fetch(v.base + path, init);
  const text = await res.text();
  let j = text;
  try { j = JSON.parse(text); } catch (e) { /* not JSON */ }
  return { status: res.status, body: j };
}

// A diced sample: TetGen tets of data/cube.off, diced, not smoothed.
export function makeSample(dir, edge = '0.5') {
  const { execFileSync } = createRequire(import.meta.url)('node:child_process');
  const out = join(dir, 'cube.vtu');
  execFileSync(TTHEX, ['mesh', join(SRC, 'data', 'cube.off'), '--edge-size', edge, '--no-smooth', '-o', out],
    { stdio: 'ignore' });
  return out;
}

// Node ids from the API: one whose 2-coarsening merges (interior), one on
// an edge of the cube (two coordinates at +-1, more than 2 elements).
export async function probeNodes(v, nodes) {
  let merge = null, edge = null;
  for (let id = 1; id <= nodes && (!merge || !edge); id++) {
    const r = await api(v, `/api/node/${id}`);
    if (r.status !== 200) continue;
    const n = r.body, atFace = n.position.filter((x) => Math.abs(Math.abs(x) - 1) < 1e-12).length;
    if (!edge && atFace === 2 && n.elements > 2) edge = id;
    if (!merge && !n.on_boundary && n.elements >= 8) {
      const c = await api(v, '/api/coarsen', { nodes: [id], n: 2 });
      if (c.status === 200 && c.body.merged === 1) {
        merge = id;
        await api(v, '/api/undo', {});
      }
    }
  }
  return { merge, edge };
}
