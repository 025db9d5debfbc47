// What the browser tests and the bench share: the viewer built by Vite and served by
// `vite preview` (sirv: Range requests answered with 206) with generated streams under
// samples/, and Debian's chromium driven by playwright-core.
import { mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { build, preview } from 'vite';
import { WEB } from '../test/fixtures.mjs';

export const VIEWER = join(WEB, 'viewer');
export const SAMPLES = join(VIEWER, 'dist', 'samples');

/** Builds the viewer into viewer/dist (samples/ made empty). */
export async function buildViewer() {
  await build({ root: VIEWER, configFile: join(VIEWER, 'vite.config.js'), logLevel: 'error' });
  mkdirSync(SAMPLES, { recursive: true });
}

/** Serves viewer/dist on a free local port; returns {url, close}. */
export async function serve() {
  const server = await preview({ root: VIEWER, configFile: join(VIEWER, 'vite.config.js'), logLevel: 'error',
    preview: { port: 0, host: '127.0.0.1', strictPort: false } });
  const url = server.resolvedUrls.local[0];
  return { url, close: () => server.close() };
}

/** Headless chromium with a fresh profile and none of its background traffic. */
export async function launch() {
  const profile = mkdtempSync(join(tmpdir(), 'salient-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    viewport: { width: 800, height: 500 },
    args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--no-first-run', '--disable-default-apps', '--disable-extensions'],
  });
  return { context, close: async () => { await context.close(); rmSync(profile, { recursive: true, force: true }); } };
}

/** Throttles `page`'s network to `bytesPerSecond` each way, 20 ms latency (DevTools protocol). */
export async function throttle(page, bytesPerSecond) {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Network.enable');
  await cdp.send('Network.emulateNetworkConditions', { offline: false, latency: 20,
    downloadThroughput: bytesPerSecond, uploadThroughput: bytesPerSecond });
}
