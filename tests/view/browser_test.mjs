// tthex view in a real browser: Debian's chromium, headless, driven by
// playwright-core. The page must draw (pixel checks of screenshots), react
// to the metric and the clip, coarsen a typed node and undo it, show why a
// node on a cube edge is refused, save a file that `tthex info` reads back
// with the page's counts, and refuse a save out of its folder; the API
// without the token answers 403.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync, copyFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import {
  TTHEX, api, decodePng, launchBrowser, makeSample, pixelDiff, pixelStats, probeNodes, startView, waitReady,
} from './lib.mjs';

const dir = mkdtempSync(join(tmpdir(), 'tthex-view-'));
const work = join(dir, 'work');  // the folder tthex view runs in; saves stay inside
execFileSync('mkdir', ['-p', work]);
const results = [];
let failed = 0;

async function test(name, f) {
  try {
    await f();
    results.push(`ok - ${name}`);
    console.log(`ok - ${name}`);
  } catch (e) {
    failed++;
    console.log(`not ok - ${name}\n  ${String(e.stack || e).split('\n').slice(0, 4).join('\n  ')}`);
  }
}
function check(cond, what) {
  if (!cond) throw new Error(what);
}

const sample = makeSample(work);
let v = null, browser = null;
try {
  // node ids from a separate session (its probing coarsens and undoes)
  const probe = await startView(sample, work);
  const nodes = (await api(probe, '/api/summary')).body.nodes;
  const { merge, edge } = await probeNodes(probe, nodes);
  await probe.stop();
  check(merge && edge, `probe found no mergeable (${merge}) or edge node (${edge})`);

  v = await startView(sample, work);
  browser = await launchBrowser();
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  const canvas = page.getByTestId('canvas');
  const shot = async () => decodePng(await canvas.screenshot());
  const text = async (id) => (await page.getByTestId(id).textContent()).trim();
  const waitText = (id, f, timeout = 60000) => page.waitForFunction(
    ([id, src]) => new Function('t', `return ${src}`)(document.querySelector(`[data-testid="${id}"]`).textContent.trim()),
    [id, f], { timeout });
  const idle = async () => {
    await page.waitForFunction(() => !document.querySelector('#status.busy'), null, { timeout: 60000 });
    await page.waitForTimeout(200);
  };

  await page.goto(v.url);
  await waitReady(page);
  const hexes0 = Number(await text('hex-count'));
  const first = await shot();

  await test('the canvas is not blank (screenshot pixels)', async () => {
    const s = pixelStats(first);
    check(s.foreground > 0.15, `only ${(100 * s.foreground).toFixed(1)} % of the canvas is drawn`);
    check(s.colours > 50, `only ${s.colours} colours`);
    check(errors.length === 0, `page errors: ${errors.join('; ')}`);
  });

  await test('colour by another metric changes pixels', async () => {
    await page.getByTestId('metric').selectOption('kk_aspect_ratio_max');
    await idle();
    const d = pixelDiff(first, await shot());
    check(d > 0.05, `only ${(100 * d).toFixed(2)} % of pixels changed`);
    await page.getByTestId('metric').selectOption('scaled_jacobian');
    await idle();
  });

  await test('a crinkle clip along x changes pixels and shows cut cells', async () => {
    const before = await shot();
    await page.getByTestId('clip-axis').selectOption('x');
    await page.getByTestId('clip-offset').fill('600');
    await idle();
    const info = await text('clip-info');
    check(/^[1-9]\d* cells cut/.test(info), `clip info: '${info}'`);
    const d = pixelDiff(before, await shot());
    check(d > 0.02, `only ${(100 * d).toFixed(2)} % of pixels changed`);
    await page.getByTestId('clip-axis').selectOption('');
    await idle();
  });

  await test('orbit, zoom and fit move the picture; fit brings it back', async () => {
    const box = await canvas.boundingBox();
    const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
    const before = await shot();
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    await page.mouse.move(cx + 120, cy + 40, { steps: 6 });
    await page.mouse.up();
    await page.waitForTimeout(300);
    const orbited = await shot();
    check(pixelDiff(before, orbited) > 0.05, 'orbit changed nothing');
    await page.mouse.wheel(0, -400);
    await page.waitForTimeout(300);
    check(pixelDiff(orbited, await shot()) > 0.05, 'zoom changed nothing');
    await page.getByTestId('fit').click();
    await page.waitForTimeout(300);
    const d = pixelDiff(before, await shot());
    check(d < 0.01, `fit is ${(100 * d).toFixed(2)} % away from the first picture`);
  });

  await test('a click on the surface selects the node under it', async () => {
    const box = await canvas.boundingBox();
    await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
    await waitText('node-info', "/^node \\d+\\n/.test(t)");
    const info = await text('node-info');
    check(/on the boundary/.test(info), `node info: ${info}`);
    check(await page.getByTestId('coarsen-2').isEnabled(), 'coarsen 2 not enabled after a pick');
  });

  await test('type a node id, coarsen 2: one hex fewer; undo: back; redo, undo', async () => {
    await page.getByTestId('node-input').fill(String(merge));
    await page.getByTestId('node-go').click();
    await waitText('node-info', `t.startsWith('node ${merge}\\n')`);
    const info = await text('node-info');
    check(/elements/.test(info) && /interior/.test(info), `node info: ${info}`);
    check(await page.getByTestId('coarsen-4').isEnabled(), 'coarsen 4 is greyed');
    check(await page.getByTestId('coarsen-8').isEnabled(), 'coarsen 8 is greyed');
    await page.getByTestId('coarsen-2').click();
    await waitText('hex-count', `t === '${hexes0 - 1}'`);
    await waitText('message', '/merged 1 pair/.test(t)');
    await page.getByTestId('undo').click();
    await waitText('hex-count', `t === '${hexes0}'`);
    await page.getByTestId('redo').click();
    await waitText('hex-count', `t === '${hexes0 - 1}'`);
    await page.getByTestId('undo').click();
    await waitText('hex-count', `t === '${hexes0}'`);
    check(await page.getByTestId('undo').isDisabled(), 'undo still enabled with nothing to undo');
  });

  await test('a node on a cube edge: coarsening is refused, the rule shown in words by the node', async () => {
    await page.getByTestId('node-input').fill(String(edge));
    await page.getByTestId('node-go').click();
    await waitText('node-info', `t.startsWith('node ${edge}\\n')`);
    check(/on the boundary/.test(await text('node-info')), 'not on the boundary');
    await page.getByTestId('coarsen-2').click();
    await page.getByTestId('refusal').waitFor({ state: 'visible', timeout: 60000 });
    const words = await text('refusal');
    check(/refused \(edge-check/.test(words) && /Edge check \(thesis 4\.6\)/.test(words), `refusal: ${words}`);
    check(/nothing merged/.test(await text('message')), `message: ${await text('message')}`);
    check(Number(await text('hex-count')) === hexes0, 'the hex count changed');
  });

  await test('box region tool: drag over the surface, coarsen the region', async () => {
    await page.getByTestId('region-tool').click();
    const box = await canvas.boundingBox();
    const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
    await page.mouse.move(cx - 60, cy - 60);
    await page.mouse.down();
    await page.mouse.move(cx + 60, cy + 60, { steps: 5 });
    await page.mouse.up();
    await page.getByTestId('region-tool').click();
    const spec = await page.getByTestId('region-spec').inputValue();
    check(/^box:(-?[\d.e+-]+,){5}-?[\d.e+-]+$/.test(spec), `region spec: '${spec}'`);
    await page.getByTestId('coarsen-region').click();
    await waitText('hex-count', `Number(t) < ${hexes0}`);
    await waitText('message', '/merged \\d+ pair/.test(t)');
    check(Number(await text('transition-count')) > 0, 'no transition element after coarsening');
  });

  await test('save: tthex info reads the file back with the page\'s counts', async () => {
    // .tth keeps the transition elements; .vtu their 8 corners (and every node)
    for (const name of ['saved.tth', 'saved.vtu']) {
      await page.getByTestId('save-path').fill(name);
      await page.getByTestId('save').click();
      await waitText('message', `t.startsWith('saved ${name}')`);
      const out = join(dir, 'info.json');
      execFileSync(TTHEX, ['info', join(work, name), '--json', out], { stdio: 'ignore' });
      const info = JSON.parse(readFileSync(out, 'utf8'));
      check(info.hexes === Number(await text('hex-count')), `${name}: hexes ${info.hexes} vs ${await text('hex-count')}`);
      check(info.nodes === Number(await text('node-count')), `${name}: nodes ${info.nodes} vs ${await text('node-count')}`);
      if (name.endsWith('.tth'))
        check(info.transition === Number(await text('transition-count')), `transition ${info.transition}`);
    }
  });

  await test('a save path with .. is refused and writes nothing', async () => {
    for (const p of ['../escape.vtu', 'sub/../../escape.vtu', join(dir, 'abs.vtu')]) {
      await page.getByTestId('save-path').fill(p);
      await page.getByTestId('save').click();
      await waitText('message', "/refused/.test(t)");
      await page.evaluate(() => { document.querySelector('[data-testid="message"]').textContent = ''; });
    }
    check(!existsSync(join(dir, 'escape.vtu')) && !existsSync(join(dir, 'abs.vtu')), 'a file was written');
  });

  await test('without the token: 403 and no data', async () => {
    for (const p of ['/api/summary', '/api/boundary', '/', '/app.js']) {
      const res = await fetch(v.base + p);
      const body = await res.text();
      check(res.status === 403, `${p}: ${res.status}`);
      check(!/hexes|TTHV|three/i.test(body), `${p}: the 403 carries data`);
    }
    const other = await browser.newPage();
    const r = await other.goto(v.base + '/');
    check(r.status() === 403, `a fresh page without the token: ${r.status()}`);
    await other.close();
  });

  // the docs' screenshot: a crinkle clip through the coarsened region and
  // an edge node's refusal beside it
  await page.getByTestId('save-path').fill('out.vtu');
  await page.getByTestId('clip-axis').selectOption('x');
  await page.getByTestId('clip-offset').fill('540');
  await idle();
  await page.getByTestId('node-input').fill(String(edge));
  await page.getByTestId('node-go').click();
  await waitText('node-info', `t.startsWith('node ${edge}\\n')`);
  await page.getByTestId('coarsen-2').click();
  await page.getByTestId('refusal').waitFor({ state: 'visible', timeout: 60000 });
  await idle();
  const png = join(process.env.TTHEX_BUILD || dir, 'view_screenshot.png');
  await page.screenshot({ path: png });
  console.log(`screenshot: ${png}`);
  check(errors.length === 0, `page errors: ${errors.join('; ')}`);
} catch (e) {
  failed++;
  console.log(`not ok - setup: ${e.stack || e}`);
} finally {
  if (browser) await browser.close();
  if (v) {
    const code = await v.stop();
    if (code !== 0) {
      failed++;
      console.log(`not ok - tthex view stopped with ${code} on SIGTERM: ${v.stderr()}`);
    }
  }
  rmSync(dir, { recursive: true, force: true });
}
console.log(`${results.length} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
