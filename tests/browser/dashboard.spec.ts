// The dashboard against phenorigd and rig-sim as processes (rig.ts): what a technician does at
// the rig, checked in what the browser shows and against what the API serves.
import { expect, test, type Page } from '@playwright/test';
import { TOKEN, TOKEN_PORT } from './rig';

const shots = process.env.PHENORIG_BROWSER_OUT ?? 'test-results';

async function shoot(page: Page, name: string) {
  await page.screenshot({ path: `${shots}/pages/${name}.png`, fullPage: true });
}

// Pixels in a screenshot of one element, decoded in the page (no PNG package needed): those not
// white (drawn), and those green (a leaf) or brown (a stem, in the organ colours) among them.
async function pixels(page: Page, selector: string): Promise<{ drawn: number; green: number; brown: number }> {
  const png = await page.locator(selector).screenshot();
  return page.evaluate(async (b64) => {
    const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
    const bitmap = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
    const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
    const g = canvas.getContext('2d')!;
    g.drawImage(bitmap, 0, 0);
    const { data } = g.getImageData(0, 0, bitmap.width, bitmap.height);
    const n = { drawn: 0, green: 0, brown: 0 };
    for (let i = 0; i < data.length; i += 4) {
      const [r, gr, b] = [data[i], data[i + 1], data[i + 2]];
      if (r >= 235 && gr >= 235 && b >= 235) continue;
      n.drawn++;
      if (gr > r + 10 && gr > b + 10) n.green++;
      if (r > gr + 20 && gr > b + 20) n.brown++;
    }
    return n;
  }, png.toString('base64'));
}

test('the rig page shows the controller, its state and the camera', async ({ page }) => {
  await page.goto('/');
  await expect(page.getByTestId('controller-state')).toHaveText(/idle|homing|moving/);
  await expect(page.getByTestId('camera')).toContainText('PHENORIG-WEB');
  await shoot(page, 'rig');
});

test('a plant registered in the dashboard is scanned, and its progress and traits appear', async ({ page, request }) => {
  await page.goto('/#/plants');
  await page.getByRole('button', { name: 'Add plant' }).click();
  const form = page.getByTestId('plant-form');
  await form.locator('input[name=id]').fill('B-1');
  await form.locator('input[name=genotype]').fill('Williams 82');
  await form.locator('input[name=sowing_date]').fill('2026-11-20');
  await form.locator('input[name=stage]').fill('V3');
  await form.getByRole('button', { name: 'Register' }).click();
  const row = page.locator('tr[data-plant="B-1"]');
  await expect(row).toContainText('Williams 82');
  await shoot(page, 'plants');

  await row.getByRole('button', { name: 'Scan now' }).click();
  await expect(page.getByTestId('note')).toContainText('queued');
  await page.goto('/#/rig');
  // The turn's progress, live from the event stream, then the stored state.
  await expect(page.getByText(/\d+ of 36 frames/)).toBeVisible({ timeout: 60_000 });
  await shoot(page, 'rig-scanning');
  await expect(page.getByTestId('scan-state')).toHaveText('stored', { timeout: 120_000 });

  // The job reconstructs and measures it; the traits reach the plant's page.
  await expect
    .poll(async () => (await (await request.get('/api/traits?plant=B-1')).json()).length, { timeout: 240_000, intervals: [2000] })
    .toBeGreaterThan(0);
  await page.goto('/#/plant/B-1');
  await expect(page.getByLabel('trait')).toContainText('plant_height_m');
});

test('the 3D view draws the scanned cloud, with nothing fetched from elsewhere', async ({ page, request, baseURL }) => {
  const scans = await (await request.get('/api/scans?plant=B-1')).json();
  expect(scans.length).toBe(1);
  const elsewhere: string[] = [];
  page.on('request', (r) => {
    if (!r.url().startsWith(baseURL!) && !r.url().startsWith('blob:') && !r.url().startsWith('data:')) elsewhere.push(r.url());
  });
  await page.goto('/#/plant/B-1');
  await page.getByTestId('scans').getByRole('button').first().click();
  await expect(page.getByTestId('cloud-view')).toHaveAttribute('data-drawn', /\d+/, { timeout: 30_000 });
  const points = Number(await page.getByTestId('cloud-view').getAttribute('data-drawn'));
  expect(points).toBeGreaterThan(1000);  // a V3 soybean carved at the rig's voxel: thousands of points
  // The view of the plant covers far more than 2,000 pixels, a good share of them its leaves'
  // green (the rest the stem's and the points' dark edges); an empty canvas has none.
  const rgb = await pixels(page, '[data-testid=cloud-view] canvas');
  console.log(`3D view, RGB: ${JSON.stringify(rgb)}`);
  expect(rgb.drawn).toBeGreaterThan(2000);
  expect(rgb.green).toBeGreaterThan(rgb.drawn * 0.3);
  // By organ (the rig file names the species, so the job found them): the stem in brown.
  await page.getByTestId('cloud-view').evaluate((e) => delete e.dataset.drawn);
  await page.getByLabel('colour by').selectOption('organ');
  await expect(page.getByTestId('cloud-view')).toHaveAttribute('data-drawn', /\d+/, { timeout: 30_000 });
  await expect(page.locator('figure.cloud figcaption')).toContainText('organs.ply');
  const organs = await pixels(page, '[data-testid=cloud-view] canvas');
  console.log(`3D view, by organ: ${JSON.stringify(organs)}`);
  expect(organs.brown).toBeGreaterThan(50);  // a stem some 15 cm tall, a pixel or two wide at this zoom
  expect(organs.green).toBeGreaterThan(organs.drawn * 0.3);
  await shoot(page, 'plant-3d-organs');
  await page.getByLabel('colour by').selectOption('rgb');
  await expect(page.getByTestId('quality')).toContainText('frames registered');
  // The organs table holds the API's organs, each leaf's length in mm with ± its bootstrap SD.
  const served = (await (await request.get(`/api/scans/${scans[0].id}/organs`)).json()).organs;
  const table = page.getByTestId('organs');
  await expect(table.locator('tbody tr')).toHaveCount(served.length);
  const leaf = served.find((o: { organ: string; uncertainty?: Record<string, number> }) => o.organ === 'leaf' && o.uncertainty?.length_m !== undefined);
  expect(leaf).toBeTruthy();
  const cell = table.locator(`tr[data-organ=leaf][data-instance="${leaf.instance}"] td[data-trait=length_m]`);
  await expect(cell).toHaveText(`${(leaf.traits.length_m * 1000).toPrecision(3)} ± ${(leaf.uncertainty.length_m * 1000).toPrecision(2)}`);
  await expect(table).toContainText("the job's bootstrap of its cloud");
  // Every stored frame as a thumbnail, in angle order; each loads as it scrolls into view (the
  // organs table above may have pushed the strip below the window).
  await expect(page.getByTestId('frames').getByRole('button')).toHaveCount(36);
  await expect(page.getByTestId('frames').getByRole('button').first()).toContainText('0°');
  await page.getByTestId('frames').getByRole('button').first().scrollIntoViewIfNeeded();
  await expect(page.getByTestId('frames').locator('img').first()).toBeVisible();
  await shoot(page, 'plant-3d');
  expect(elsewhere).toEqual([]);  // three.js and every asset come from phenorigd itself
  // The same page on a tablet beside the rig.
  await page.setViewportSize({ width: 768, height: 1024 });
  await expect(page.getByTestId('cloud-view')).toBeVisible();
  await shoot(page, 'plant-tablet');
});

test('a running scan is cancelled from the rig page, which says so', async ({ page, request }) => {
  const started = await (await request.post('/api/scans', { data: { plant: 'S-W82-2' } })).json();
  await page.goto('/#/rig');
  await expect(page.getByText(/[1-9]\d* of 36 frames/)).toBeVisible({ timeout: 60_000 });
  await page.getByRole('button', { name: 'Cancel scan' }).click();
  await expect(page.getByTestId('scan-state')).toHaveText('cancelled', { timeout: 60_000 });
  const scan = await (await request.get(`/api/scans/${started.id}`)).json();
  expect(scan.state).toBe('cancelled');
  expect(scan.images_taken).toBeLessThan(36);
  await shoot(page, 'rig-cancelled');
});

test("a plant's weekly scans make a chart whose points are the API's values", async ({ page, request }) => {
  const rows = (await (await request.get('/api/traits?plant=S-W82-1')).json()).filter((r: { trait: string }) => r.trait === 'plant_height_m');
  expect(rows.length).toBe(3);
  await page.goto('/#/plant/S-W82-1');
  await page.getByLabel('trait').first().selectOption('plant_height_m');
  const chart = page.getByTestId('chart');
  await expect(chart).toHaveAttribute('data-y', /\[\[.+\]\]/);
  const drawn: number[] = JSON.parse((await chart.getAttribute('data-y'))!)[0];
  const sorted = rows.sort((a: { date_utc: string }, b: { date_utc: string }) => a.date_utc.localeCompare(b.date_utc));
  expect(drawn).toEqual(sorted.map((r: { value: number }) => r.value));
  // The band is each value's own stored uncertainty (the seed's bootstrap SD), said so below it.
  const band: number[] = JSON.parse((await chart.getAttribute('data-spread'))!)[0];
  expect(band).toEqual(sorted.map((r: { uncertainty: number }) => r.uncertainty));
  await expect(page.getByText("band: ± each value's own uncertainty (one SD; the job's bootstrap of its cloud)")).toBeVisible();
  await expect(page.locator('.chart canvas')).toBeVisible();
  // By days after sowing: the scans were at 10:00 UTC on days 14, 21 and 28 (the growth API
  // counts from the sowing date's midnight, so 14 days and 10 hours).
  await page.getByLabel('x axis').selectOption('days');
  await expect(chart).toHaveAttribute('data-x', /\[\[14\.4/);
  const days: number[] = JSON.parse((await chart.getAttribute('data-x'))!)[0];
  expect(days.map((d) => Number((d - 10 / 24).toFixed(6)))).toEqual([14, 21, 28]);
  expect(JSON.parse((await chart.getAttribute('data-spread'))!)[0]).toEqual(band);  // each growth point finds its own
  await shoot(page, 'plant-chart');
});

test('genotypes are compared on one chart, with the latest values', async ({ page }) => {
  await page.goto('/#/genotypes');
  await page.getByLabel('trait').selectOption('plant_height_m');
  const chart = page.getByTestId('chart');
  // Two genotypes: Williams 82's mean of its two plants (0.05 and 0.055 m a week), PI 416937's one.
  await expect(chart).toHaveAttribute('data-y', /\[\[.+\],\[.+\]\]/);
  const xs: number[][] = JSON.parse((await chart.getAttribute('data-x'))!);
  const ys: number[][] = JSON.parse((await chart.getAttribute('data-y'))!);
  // Lines in genotype order; B-1, scanned today, adds a later point to Williams 82's.
  const at = (line: number, day: number) => Number(ys[line][xs[line].indexOf(day)].toFixed(6));
  expect([14, 21, 28].map((d) => at(1, d))).toEqual([0.105, 0.1575, 0.21]);
  expect([14, 21, 28].map((d) => at(0, d))).toEqual([0.08, 0.12, 0.16]);
  await expect(page.getByTestId('latest')).toContainText('S-PI-1');
  await shoot(page, 'genotypes');
});

test('a bad CSV import names the line that is wrong, and registers nothing', async ({ page, request }) => {
  await page.goto('/#/plants');
  await page.getByRole('button', { name: 'Import CSV' }).click();
  const box = page.getByTestId('csv-import');
  await box.locator('textarea').fill('id,genotype,sowing_date\nC-1,A,2026-11-02\nC-2,B,2026/11/40\n');
  await box.getByRole('button', { name: 'Import' }).click();
  await expect(box.getByRole('alert')).toContainText('upload:3:');
  await expect(box.getByRole('alert')).toContainText('sowing_date');
  const plants = await (await request.get('/api/plants')).json();
  expect(plants.map((p: { id: string }) => p.id)).not.toContain('C-1');
  await shoot(page, 'plants-bad-csv');
});

test('schedules: an added one shows its slot, a due slot and then a missed one are marked', async ({ page, request }) => {
  // A one-off slot at a whole minute (local time, as the daemon reads it) for a plant that
  // nobody places: phenorigd (ticking every second here) makes its waiting scan when the slot
  // comes, and marks it missed 30 s later.
  const slot = new Date(Date.now() + 90_000);  // 30 to 90 s ahead: still planned when the page first shows it
  slot.setSeconds(0, 0);
  const pad = (n: number) => String(n).padStart(2, '0');
  const once = `${slot.getFullYear()}-${pad(slot.getMonth() + 1)}-${pad(slot.getDate())}T${pad(slot.getHours())}:${pad(slot.getMinutes())}`;
  expect((await request.post('/api/schedules', { data: { name: 'once-a', plants: ['S-PI-1'], once } })).status()).toBe(201);

  await page.goto('/#/schedules');
  await page.getByRole('button', { name: 'Add schedule' }).click();
  const form = page.getByTestId('schedule-form');
  await form.locator('input').first().fill('weekly-a');
  await form.locator('input').nth(1).fill('season-a');
  await form.getByRole('button', { name: 'Add' }).click();
  const calendar = page.getByTestId('calendar');
  await expect(calendar).toContainText('weekly-a');
  const once_slot = calendar.locator('.slot', { hasText: 'once-a' });
  await expect(once_slot).toHaveAttribute('data-state', 'planned');
  // The slot is up to 90 s ahead, and the page polls the scans every 15 s.
  await expect(once_slot).toHaveAttribute('data-state', 'due', { timeout: 150_000 });
  await shoot(page, 'schedules-due');
  await expect(once_slot).toHaveAttribute('data-state', 'missed', { timeout: 60_000 });
  await shoot(page, 'schedules');
});

test('a wrong token is refused and said so; the right one opens the dashboard', async ({ page }) => {
  const url = `http://127.0.0.1:${TOKEN_PORT}/`;
  await page.goto(url);
  const form = page.locator('form.login');
  await expect(form).toBeVisible();
  await form.locator('input[type=password]').fill('not-the-token');
  await form.getByRole('button', { name: 'Sign in' }).click();
  await expect(form.getByRole('alert')).toHaveText('the token was refused');
  await shoot(page, 'login-refused');
  await form.locator('input[type=password]').fill(TOKEN);
  await form.getByRole('button', { name: 'Sign in' }).click();
  await expect(page.getByTestId('controller')).toBeVisible();
  await expect(page.locator('form.login')).toHaveCount(0);
});
