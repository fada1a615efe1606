// The dashboard in Debian's Chromium (Playwright's own browser download cannot work offline),
// headless, against phenorigd and rig-sim that rig.ts starts. Screenshots of each page are kept
// in test-results/ (or PHENORIG_BROWSER_OUT) as artefacts.
import { defineConfig } from '@playwright/test';

const out = process.env.PHENORIG_BROWSER_OUT ?? 'test-results';

export default defineConfig({
  testDir: '.',
  testMatch: '*.spec.ts',
  outputDir: out,
  timeout: 300_000,
  expect: { timeout: 20_000 },
  workers: 1,
  reporter: [['list']],
  globalSetup: './rig.ts',
  use: {
    baseURL: `http://127.0.0.1:${process.env.PHENORIG_BROWSER_PORT ?? '19750'}`,
    launchOptions: { executablePath: process.env.PHENORIG_CHROMIUM ?? '/usr/bin/chromium' },
    viewport: { width: 1280, height: 900 },
    screenshot: 'only-on-failure',
  },
});
