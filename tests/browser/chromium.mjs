// Shared by the browser scripts: starts Debian's Chromium with WebGL on SwiftShader, gives each
// task a fresh page with three.js r92 loaded, and bounds the whole run in time.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = path.dirname(fileURLToPath(import.meta.url));
// The minified build of the same r92 release: the page parses it in half the time.
export const threePath = path.join(here, 'node_modules', 'three', 'build', 'three.min.js');
const chromiumPath = process.env.GLINT_CHROMIUM || '/usr/bin/chromium';

// Chromium as root needs --no-sandbox; the networking flags keep it from calling out of this
// closed machine; ANGLE on SwiftShader gives WebGL without a GPU.
const chromiumFlags = [
  '--no-sandbox', '--disable-quic', '--no-first-run', '--disable-background-networking',
  '--disable-component-update', '--disable-sync',
  '--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
];

export function readThreeSource() {
  const source = fs.readFileSync(threePath, 'utf8');
  if (!/REVISION ?= ?["']92["']/.test(source)) throw new Error(`${threePath} is not three.js r92`);
  return source;
}

// Runs work(browser) with a Chromium that is closed afterwards, and ends the process with exit
// code 3 if everything has not finished within timeLimitMs.
export async function withChromium(timeLimitMs, work) {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'glint-chromium-'));
  let context = null;
  const watchdog = setTimeout(() => {
    process.stderr.write(`gave up after ${timeLimitMs / 1000} s\n`);
    if (context) context.close().catch(() => {});
    fs.rmSync(profile, { recursive: true, force: true });
    process.exit(3);
  }, timeLimitMs);
  try {
    context = await chromium.launchPersistentContext(profile, {
      executablePath: chromiumPath, headless: true, args: chromiumFlags, timeout: 30000,
    });
    const threeSource = readThreeSource();
    const openPage = async () => {
      const page = await context.newPage();
      // three.js reports shader compile and link failures with console.error, not by throwing;
      // its warnings (a non-empty program log) and Chromium's own messages are passed on only.
      const problems = [];
      page.on('console', (message) => {
        if (message.type() === 'error' && /THREE\./.test(message.text())) problems.push(message.text());
        else if (message.type() === 'error' || message.type() === 'warning') {
          process.stderr.write(`console: ${message.text().split('\n').slice(0, 3).join('\n')}\n`);
        }
      });
      page.on('pageerror', (error) => problems.push(error.message));
      await page.setContent('<!DOCTYPE html><html><body style="margin:0"></body></html>');
      await page.addScriptTag({ content: threeSource });
      problems.length = 0;
      return { page, problems };
    };
    return await work(openPage);
  } finally {
    if (context) await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
    clearTimeout(watchdog);
  }
}
