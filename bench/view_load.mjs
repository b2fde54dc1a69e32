// Times tthex view on one mesh: the server's start (read, adjacency,
// quality) and the page's load of the boundary in headless chromium (the
// fetches, the geometry build, colouring, the first frame), best of RUNS.
// usage: node bench/view_load.mjs MESH [RUNS]
import { performance } from 'node:perf_hooks';
import { launchBrowser, startView, waitReady } from '../tests/view/lib.mjs';
import { dirname } from 'node:path';

const mesh = process.argv[2];
const runs = Number(process.argv[3] || 3);
const t0 = performance.now();
const v = await startView(mesh, dirname(mesh));
const start = (performance.now() - t0) / 1000;
const browser = await launchBrowser();
try {
  const summary = await (await fetch(`${v.base}/api/summary`, { headers: { Authorization: `Bearer ${v.token}` } })).json();
  console.log(`mesh: ${summary.hexes} hexes, ${summary.nodes} nodes, ${summary.boundary_faces} boundary faces`);
  console.log(`server start (read, adjacency, quality) ${start.toFixed(2)} s`);
  let best = Infinity;
  for (let i = 0; i < runs; i++) {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const t1 = performance.now();
    await page.goto(v.url);
    await waitReady(page, 1, 300000);
    const wall = (performance.now() - t1) / 1000 - 0.15;  // waitReady's settle time
    const t = await page.evaluate(() => window.__tthex);
    console.log(`run ${i + 1}: page load ${wall.toFixed(2)} s (navigation to first frame); the app starts at ${t.moduleStart.toFixed(2)} s, ready at ` +
      `${t.firstLoadSeconds.toFixed(2)} s; last ${t.loadSeconds.toFixed(2)} s: fetch ${t.phases[0]} + build ${t.phases[1]} + colour/clip ${t.phases[2]} + frame ${t.phases[3]}`);
    best = Math.min(best, wall);
    await page.close();
  }
  console.log(`boundary load in the page: ${best.toFixed(2)} s (best of ${runs}; target < 5 s)`);
} finally {
  await browser.close();
  await v.stop();
}
