// The dashboard's figures in headless Chromium (bench_dashboard.sh starts phenorigd and seeds
// it). Prints a table; ratios above 1: the dashboard's way is faster.
import { createRequire } from 'node:module';
import { execFileSync } from 'node:child_process';

const { chromium } = createRequire(`${process.env.PLAYWRIGHT_FROM}/`)('@playwright/test');
const url = process.env.PHENORIG_URL;
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium' });
const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

// First paint and interactive: the plant page's chart drawn with its data (five loads, median).
const paint = [], interactive = [];
for (let i = 0; i < 5; i++) {
  await page.goto('about:blank');
  const t0 = Date.now();
  await page.goto(`${url}/#/plant/S-W82-1`);
  await page.locator('[data-testid=chart][data-y*="0."]').waitFor();
  interactive.push(Date.now() - t0);
  paint.push(await page.evaluate(() => performance.getEntriesByName('first-contentful-paint')[0]?.startTime ?? NaN));
}
console.log(`plant page on loopback (median of 5): first contentful paint ${median(paint).toFixed(0)} ms, chart drawn with its data ${median(interactive).toFixed(0)} ms`);

// The 3D view: from the click to the drawn cloud, then the time between frames while dragging.
async function view(plant, points) {
  await page.goto('about:blank');
  await page.goto(`${url}/#/plant/${plant}`);
  const t0 = Date.now();
  await page.getByTestId('scans').getByRole('button').first().click();
  await page.locator('[data-testid=cloud-view][data-drawn]').waitFor({ timeout: 120000 });
  const first = Date.now() - t0;  // three.js loaded and evaluated, a WebGL context made, the default cloud drawn
  // Then the measured count, from another (so each is loaded afresh, three.js already there).
  const pick = async (n) => {
    await page.getByTestId('cloud-view').evaluate((e) => delete e.dataset.drawn);
    const t1 = Date.now();
    await page.getByLabel('points').selectOption(String(n));
    await page.locator('[data-testid=cloud-view][data-drawn]').waitFor({ timeout: 120000 });
    return Date.now() - t1;
  };
  await pick(50000);
  const load = await pick(points);
  const drawn = Number(await page.getByTestId('cloud-view').getAttribute('data-drawn'));
  // Frames drawn one after another, each waited for.
  const times = await page.getByTestId('cloud-view').evaluate((e) => {
    const out = [];
    for (let k = 0; k < 15; k++) out.push(e.drawOnce());
    return out;
  });
  return { drawn, first, load, frame: median(times) };
}
console.log('\n3D view, headless Chromium with SwiftShader (software GL); frame: median of 15 frames, each drawn and waited for');
console.log('| cloud | served as | points drawn | load ms | frame ms |');
console.log('|---|---|---|---|---|');
let firsts = [];
await view('BENCH-100k', 200000);  // once to load three.js and warm the browser: not counted
const rows = {};
for (const [plant, label] of [['BENCH-100k', '~100k'], ['BENCH-1M', '~1M']]) {
  for (const [points, how] of [[200000, 'thinned to 200k (default)'], [5000000, 'whole (peer)']]) {
    const r = await view(plant, points);
    rows[`${plant}-${points}`] = r;
    firsts.push(r.first);
    console.log(`| ${label} | ${how} | ${r.drawn} | ${r.load} | ${r.frame.toFixed(1)} |`);
  }
}
const big = rows['BENCH-1M-200000'], whole = rows['BENCH-1M-5000000'];
console.log(`~1M points: whole / thinned: load ${(whole.load / big.load).toFixed(2)}, frame ${(whole.frame / big.frame).toFixed(2)}`);
console.log(`a page's first 3D view (three.js evaluated, a WebGL context, the default cloud): median ${median(firsts)} ms`);

// API latency alone, then with the rig page open (it polls /api/rig, /api/status and /api/jobs).
function latency() {
  const out = execFileSync('bash', ['-c', `for i in $(seq 200); do curl -s -o /dev/null -w '%{time_total}\\n' ${url}/api/status; done`]).toString();
  const ms = out.trim().split('\n').map((s) => 1000 * Number(s)).sort((a, b) => a - b);
  return { p50: ms[100], p99: ms[197] };
}
await page.goto('about:blank');
const alone = latency();
const pages = [];
for (let i = 0; i < 4; i++) {
  const p = await browser.newPage();
  await p.goto(`${url}/#/rig`);
  pages.push(p);
}
const polled = latency();
console.log(`\nGET /api/status, 200 requests: alone p50 ${alone.p50.toFixed(2)} ms p99 ${alone.p99.toFixed(2)} ms; with 4 rig pages polling p50 ${polled.p50.toFixed(2)} ms p99 ${polled.p99.toFixed(2)} ms (ratio p50 ${(polled.p50 / alone.p50).toFixed(2)})`);
await browser.close();
