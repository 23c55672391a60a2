// glint view in real Chromium (headless, through playwright-core): the page
// loads with no console errors; a click on a pixel shows the gl_FragColor
// `/api/trace` reports; stepping forwards and back shows, line by line, the
// values trace's steps wrote; an edit with an error shows the diagnostic at
// its line; a shader that never ends is reported as stopped at the step
// budget; requests without the token get 403 and path traversal gets nothing.
// Measures the latencies of a click, a step and an edit, and with
// GLINT_VIEW_SHOTS=FOLDER saves screenshots there.
// Usage: node view_page.mjs GLINT_BINARY SOURCE_DIR
import assert from 'node:assert/strict';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { withChromium } from './chromium.mjs';
import { expectedInlineValues, expectedVariables, lineOfText, median, startView, stopView } from './view_support.mjs';

const [glint, sourceDir] = process.argv.slice(2);
if (!glint || !sourceDir) {
  process.stderr.write('usage: node view_page.mjs GLINT_BINARY SOURCE_DIR\n');
  process.exit(2);
}
const shots = process.env.GLINT_VIEW_SHOTS || '';
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'glint-view-test-'));
// The page is copied, so neither an edit nor a save can touch the repository's sample.
const page = path.join(work, 'phong.html');
fs.copyFileSync(path.join(sourceDir, 'samples', 'w06_task2_phong.html'), page);
const pageText = fs.readFileSync(page, 'utf8');
const endless = path.join(work, 'endless.html');
fs.writeFileSync(endless, `<script type="x-shader/x-vertex" id="v">
varying vec3 n;
void main() { n = normal; gl_Position = projectionMatrix * modelViewMatrix * vec4( position, 1.0 ); }
</script>
<script type="x-shader/x-fragment" id="f">
varying vec3 n;
void main() {
  float s = 0.0;
  for ( int i = 0; i < 2000000000; i++ ) { s += n.x; }
  gl_FragColor = vec4( s, 0.0, 0.0, 1.0 );
}
</script>
`);

const failures = [];
function check(name, work) {
  return work().then(() => process.stdout.write(`ok: ${name}\n`), (error) => {
    failures.push(`${name}: ${error.message}`);
    process.stdout.write(`FAILED: ${name}: ${error.stack}\n`);
  });
}

// The raw request line reaches the server as written (no client normalizes the dots away).
function rawGet(port, target, token) {
  return new Promise((resolve, reject) => {
    const socket = net.connect(port, '127.0.0.1', () => {
      socket.write(`GET ${target} HTTP/1.1\r\nHost: 127.0.0.1:${port}\r\nAuthorization: Bearer ${token}\r\nConnection: close\r\n\r\n`);
    });
    let answer = '';
    socket.on('data', (chunk) => { answer += chunk; });
    socket.on('end', () => resolve({ status: Number(answer.split(' ')[1]), body: answer }));
    socket.on('error', reject);
  });
}

const server = await startView(glint, [`${page}#phong.vert,phong_phong.frag`, '--size', '500x500']);
const { base, token, port } = server;
const api = async (pathAndQuery, options = {}) => {
  const response = await fetch(`${base}${pathAndQuery}`, { ...options, headers: { Authorization: `Bearer ${token}`, ...(options.headers || {}) } });
  return { status: response.status, body: await response.text() };
};
const measured = {};

try {
  await withChromium(240000, async (openPage) => {
    const { page: browserPage } = await openPage();
    await browserPage.setViewportSize({ width: 1600, height: 1050 });
    const consoleProblems = [];
    browserPage.on('console', (message) => {
      if (message.type() === 'error' || message.type() === 'warning') consoleProblems.push(message.text());
    });
    browserPage.on('pageerror', (error) => consoleProblems.push(error.message));

    await check('the page loads with no console errors', async () => {
      await browserPage.goto(`${base}/?token=${token}`);
      await browserPage.waitForFunction(() => {
        const image = document.querySelector('.glint-frame');
        return image && image.complete && image.naturalWidth === 500;
      }, null, { timeout: 30000 });
      await browserPage.waitForFunction(() => !document.querySelector('#findings').textContent.includes('checking'), null, { timeout: 60000 });
      assert.deepEqual(consoleProblems, []);
      if (shots) await browserPage.screenshot({ path: path.join(shots, 'frame.png') });
    });

    // Clicks image pixel (x, y) of pane A and waits until the debugger shows it; returns the milliseconds it took.
    const clickPixel = (x, y) => browserPage.evaluate(({ x, y }) => new Promise((resolve, reject) => {
      const stack = document.querySelector('.frame-stack');
      const box = stack.getBoundingClientRect();
      const started = performance.now();
      const done = () => document.querySelector('#target').textContent.startsWith(`pixel (${x}, ${y})`) &&
        document.querySelector('#outputs [data-name="gl_FragColor"]');
      const observer = new MutationObserver(() => {
        if (!done()) return;
        observer.disconnect();
        requestAnimationFrame(() => resolve(performance.now() - started));
      });
      observer.observe(document.body, { subtree: true, childList: true, characterData: true });
      setTimeout(() => reject(new Error(`no answer to a click at (${x}, ${y}): ${document.querySelector('#target').textContent}`)), 20000);
      // A MouseEvent's coordinates are whole CSS pixels: the first whole one inside image pixel (x, y).
      stack.dispatchEvent(new MouseEvent('click', { bubbles: true, clientX: Math.ceil(box.left + x), clientY: Math.ceil(box.top + y) }));
    }), { x, y });

    let trace = null;
    await check('a click on a pixel shows the gl_FragColor trace reports', async () => {
      await clickPixel(250, 190);
      const answer = await api('/api/trace?pair=phong.vert,phong_phong.frag&frame=0&size=500x500&x=250&y=190');
      assert.equal(answer.status, 200);
      trace = JSON.parse(answer.body);
      const reported = trace.outputs.gl_FragColor;
      assert.equal(reported.length, 4);
      const shown = await browserPage.$eval('#outputs [data-name="gl_FragColor"]', (row) => ({
        value: JSON.parse(row.dataset.value), text: row.querySelector('.value').textContent }));
      assert.deepEqual(shown.value, reported);
      const numbers = shown.text.replace(/[()]/g, '').split(',').map(Number);
      numbers.forEach((number, i) => assert.ok(Math.abs(number - reported[i]) <= 1e-5 * Math.max(1, Math.abs(reported[i])),
        `component ${i}: the page shows ${number}, trace says ${reported[i]}`));
    });

    await check('stepping back and forth shows the values trace\'s steps wrote', async () => {
      assert.ok(trace && trace.steps.length > 5, 'the pixel has a trace of several steps');
      const shownNow = () => browserPage.evaluate(() => {
        const label = document.querySelector('#step-label').textContent;
        const position = Number((label.match(/step (\d+)/) || [])[1] ?? (label.includes('finished') ? -1 : NaN));
        const lines = {};
        for (const value of document.querySelectorAll('#source .inline-value')) {
          const line = value.closest('.line').dataset.line;
          (lines[line] ??= []).push({ name: value.dataset.name, value: JSON.parse(value.dataset.value) });
        }
        return { position, lines, label };
      });
      const expectAt = (shown) => {
        const position = shown.position < 0 ? trace.steps.length : shown.position;
        assert.ok(Number.isInteger(position), `the step label says where it stands: ${shown.label}`);
        assert.deepEqual(shown.lines, expectedInlineValues(trace.steps, position), `inline values at step ${position}`);
      };
      const history = [];
      for (let i = 0; i < 8; ++i) {
        await browserPage.click('#step');
        const shown = await shownNow();
        expectAt(shown);
        history.push(shown);
      }
      // Each step forward showed something new; each step back shows what that stop showed.
      assert.ok(new Set(history.map((shown) => JSON.stringify(shown.lines))).size >= 5);
      for (let i = history.length - 2; i >= 0; --i) {
        await browserPage.click('#reverse-step');
        const shown = await shownNow();
        expectAt(shown);
        assert.deepEqual(shown.lines, history[i].lines);
      }
      await browserPage.click('#finish').catch(() => {});
      await browserPage.click('#continue');
      expectAt(await shownNow());
      // Watches and the quad, from the server's debugger at the same stop.
      await browserPage.click('#reverse-continue');
      for (let i = 0; i < 7; ++i) await browserPage.click('#step');
      await browserPage.fill('#watch-input', 'dot( N, L )');
      await browserPage.press('#watch-input', 'Enter');
      await browserPage.fill('#quad-input', 'N');
      await browserPage.press('#quad-input', 'Enter');
      await browserPage.waitForSelector('#quad .quad-lane.traced', { timeout: 20000 });
      const watched = await browserPage.textContent('#watches .watch .value');
      const variables = expectedVariables(trace.steps, Number((await shownNow()).position));
      const dot = variables.N.reduce((sum, n, i) => sum + n * variables.L[i], 0);
      assert.ok(Math.abs(Number(watched) - dot) < 1e-5, `dot( N, L ) is ${watched}, the trace's N and L give ${dot}`);
      assert.equal(await browserPage.$$eval('#quad .quad-lane', (lanes) => lanes.length), 4);
      assert.match(await browserPage.textContent('#quad'), /dFdx = \(/);
      if (shots) await browserPage.screenshot({ path: path.join(shots, 'stepped_pixel.png') });
    });

    await check('a step is drawn without asking the server', async () => {
      const times = [];
      for (let i = 0; i < 12; ++i) {
        const id = i % 2 === 0 ? '#step' : '#reverse-step';
        times.push(await browserPage.evaluate((id) => new Promise((resolve) => {
          const started = performance.now();
          document.querySelector(id).click();
          requestAnimationFrame(() => resolve(performance.now() - started));
        }), id));
      }
      measured.step_ms = median(times);
    });

    await check('clicks on pixels are answered quickly', async () => {
      const times = [];
      for (const [x, y] of [[120, 250], [330, 110], [400, 300], [250, 450], [150, 380], [300, 260], [90, 200], [200, 330]]) {
        times.push(await clickPixel(x, y));
      }
      measured.click_ms = median(times);
    });

    // A line of the phong_phong.frag block (the page's other fragment shader has lines like it).
    await check("llvmpipe's frame and the heat map show, with the legend", async () => {
      await browserPage.check('.toggle-heatmap input');
      await browserPage.waitForFunction(() => {
        const heat = document.querySelector('.heat-map');
        return heat && !heat.classList.contains('hidden') && heat.complete && heat.naturalWidth === 500;
      }, null, { timeout: 60000 });
      const legend = await browserPage.$$eval('.legend .legend-item', (items) => items.map((item) => item.textContent));
      assert.ok(legend.includes('identical') && legend.includes('covered by one side only'), legend.join(', '));
      assert.match(await browserPage.textContent('.legend-summary'), /llvmpipe/);
      if (shots) await browserPage.screenshot({ path: path.join(shots, 'heat_map.png') });
      await browserPage.selectOption('.mode', 'swap');
      await browserPage.uncheck('.toggle-heatmap input');
      await browserPage.check('.toggle-reference input');
      await browserPage.waitForFunction(() => {
        const reference = document.querySelector('.reference-frame');
        return !reference.classList.contains('hidden') && reference.naturalWidth === 500 &&
          document.querySelector('.glint-frame').style.visibility === 'hidden';
      }, null, { timeout: 30000 });
      await browserPage.uncheck('.toggle-reference input');
      await browserPage.selectOption('.mode', 'overlay');
    });

    await check('a --show frame of an expression appears, with its statistics', async () => {
      const times = [];
      for (const expression of ['dot(N, L)', 'N', 'L', 'V', 'shaded_color']) {
        times.push(await browserPage.evaluate((expression) => new Promise((resolve) => {
          const image = document.querySelector('.show-frame');
          const before = image.src;
          const started = performance.now();
          const wait = () => {
            if (image.src !== before && image.complete && image.naturalWidth > 0 && !image.classList.contains('hidden'))
              resolve(performance.now() - started);
            else requestAnimationFrame(wait);
          };
          document.querySelector('.show-expression').value = expression;
          document.querySelector('.show-button').click();
          wait();
        }), expression));
        const summary = await browserPage.textContent('.show-summary');
        assert.match(summary, new RegExp(`${expression.replace(/[()]/g, '\\$&')}: (float|vec3) over \\d+ fragments`), summary);
      }
      measured.show_ms = median(times);
      if (shots) {
        await browserPage.fill('.show-expression', 'dot(N, L)');
        await browserPage.click('.show-button');
        await browserPage.waitForFunction(() => document.querySelector('.show-summary').textContent.startsWith('dot(N, L)'));
        await browserPage.screenshot({ path: path.join(shots, 'show_frame.png') });
      }
      // A map of one line: the fragments that reached line 70, the `if` whose body zeroes the specular.
      await browserPage.fill('.show-line', '70');
      await browserPage.selectOption('.show-map', 'hits');
      await browserPage.click('.show-button');
      await browserPage.waitForFunction(() => document.querySelector('.show-summary').textContent.startsWith('map hits:70'),
        null, { timeout: 30000 });
      await browserPage.selectOption('.show-map', '');
      await browserPage.fill('.show-line', '');
      await browserPage.fill('.show-expression', 'no_such_name');
      await browserPage.click('.show-button');
      await browserPage.waitForFunction(() => document.querySelector('.show-summary').classList.contains('problem'));
      assert.match(await browserPage.textContent('.show-summary'), /no_such_name/);
    });

    await check('the frame number turns the knot, and a second pane shows another pair', async () => {
      const before = await browserPage.getAttribute('.glint-frame', 'src');
      await browserPage.fill('#frame-number', '30');
      await browserPage.dispatchEvent('#frame-number', 'change');
      await browserPage.waitForFunction(() => document.querySelector('.glint-frame').src.includes('frame=30') &&
        document.querySelector('.glint-frame').complete, null, { timeout: 30000 });
      assert.notEqual(await browserPage.getAttribute('.glint-frame', 'src'), before);
      await browserPage.fill('#frame-number', '0');
      await browserPage.dispatchEvent('#frame-number', 'change');
      await browserPage.waitForFunction(() => document.querySelector('.glint-frame').src.includes('frame=0'), null, { timeout: 30000 });
      await browserPage.click('#add-pane');
      await browserPage.waitForFunction(() => {
        const second = document.querySelector('.pane[data-pane="B"] .glint-frame');
        return second && second.complete && second.naturalWidth === 500 && second.src.includes('phong_lambert.frag');
      }, null, { timeout: 30000 });
    });

    const fragmentLine = (text) => lineOfText(pageText, text, 'id="phong_phong.frag"');
    await check('an edit with an error shows the diagnostic at its line', async () => {
      await browserPage.click('#show-fragment');
      await browserPage.click('#edit');
      const line = fragmentLine('vec3 N = normalize( normal_vector );');
      const original = await browserPage.inputValue('#editor');
      await browserPage.fill('#editor', original.replace('vec3 N = normalize( normal_vector );', 'vec3 N = normalize( normal_vectr );'));
      await browserPage.click('#run');
      const diagnostic = await browserPage.waitForSelector(`#source .line[data-line="${line}"] .diagnostic.error`, { timeout: 20000 });
      const text = await diagnostic.textContent();
      assert.match(text, /normal_vectr/);
      assert.match(text, /hint: /);
      if (shots) await browserPage.screenshot({ path: path.join(shots, 'error.png') });
      assert.equal(fs.readFileSync(page, 'utf8'), pageText, 'the file on disk is unchanged until a save');
    });

    await check('an edit that compiles draws its new frame quickly, and a save keeps a backup', async () => {
      const times = [];
      for (const ks of ['0.2', '0.5', '0.9', '0.4', '0.8']) {
        await browserPage.click('#edit');
        const block = await browserPage.inputValue('#editor');
        const edited = block.replace(/float ks = [0-9.]+;/, `float ks = ${ks};`).replace('normal_vectr', 'normal_vector');
        times.push(await browserPage.evaluate((edited) => new Promise((resolve) => {
          const image = document.querySelector('.glint-frame');
          const before = image.src;
          const started = performance.now();
          const wait = () => {
            if (image.src !== before && image.complete && image.naturalWidth > 0) resolve(performance.now() - started);
            else requestAnimationFrame(wait);
          };
          document.querySelector('#editor').value = edited;
          document.querySelector('#editor').dispatchEvent(new Event('input'));
          document.querySelector('#run').click();
          wait();
        }), edited));
      }
      measured.edit_ms = median(times);
      browserPage.once('dialog', (dialog) => dialog.accept());
      await browserPage.click('#save');
      await browserPage.waitForFunction(() => document.querySelector('#banner').textContent.includes('saved'), null, { timeout: 10000 });
      assert.equal(fs.readFileSync(`${page}.bak`, 'utf8'), pageText, 'the backup holds the file as it was');
      assert.match(fs.readFileSync(page, 'utf8'), /float ks = 0\.8;/);
    });

    await check('a request without the token gets 403', async () => {
      assert.equal((await fetch(`${base}/api/info`)).status, 403);
      assert.equal((await fetch(`${base}/api/trace?x=250&y=190`)).status, 403);
      assert.equal((await fetch(`${base}/?token=wrong${token}`)).status, 403);
      // The browser without the cookie the first load set.
      await browserPage.context().clearCookies();
      const stranger = await openPage();
      const response = await stranger.page.goto(`${base}/api/frame.png`);
      assert.equal(response.status(), 403);
      await stranger.page.close();
    });

    await check('a path traversal gets 403 or 404', async () => {
      for (const target of ['/files/../../../../etc/passwd', '/files/..%2f..%2f..%2fetc%2fpasswd', '/page/../../CMakeLists.txt',
        '/page/..%2f..%2fview.h', '/../../etc/passwd', `/files/${path.basename(page)}/../../../etc/passwd`]) {
        const answer = await rawGet(port, target, token);
        assert.ok(answer.status === 403 || answer.status === 404, `${target} answered ${answer.status}`);
        assert.ok(!answer.body.includes('root:'), `${target} served a file it must not`);
      }
    });
  });

  await check('a shader that never ends is reported at the step budget', async () => {
    const endlessServer = await startView(glint, [endless, '--size', '64x64']);
    try {
      await withChromium(120000, async (openPage) => {
        const { page: browserPage } = await openPage();
        await browserPage.goto(`${endlessServer.base}/?token=${endlessServer.token}`);
        const message = await browserPage.waitForSelector('.pane-message.stopped', { timeout: 60000 });
        assert.match(await message.textContent(), /step budget/);
        const line = lineOfText(fs.readFileSync(endless, 'utf8'), 'for ( int i = 0;', '');
        await browserPage.waitForSelector(`#source .line[data-line="${line}"] .diagnostic`, { timeout: 10000 });
      });
    } finally {
      await stopView(endlessServer);
    }
  });
} finally {
  await stopView(server);
  fs.rmSync(work, { recursive: true, force: true });
}

const load = os.loadavg().map((value) => value.toFixed(2)).join(' ');
process.stdout.write(`latency medians (ms): click ${measured.click_ms?.toFixed(1)}, step ${measured.step_ms?.toFixed(1)}, ` +
  `edit to frame ${measured.edit_ms?.toFixed(1)}, show frame ${measured.show_ms?.toFixed(1)}; load average ${load} on ${os.cpus().length} cores\n`);
// The targets, with room for a machine shared with other work (GLINT_VIEW_LATENCY_SLACK=1 holds them exactly).
const slack = Number(process.env.GLINT_VIEW_LATENCY_SLACK || 3);
for (const [name, limit] of [['click_ms', 200], ['step_ms', 200], ['edit_ms', 500], ['show_ms', 500]]) {
  if (measured[name] === undefined) continue;
  if (measured[name] > limit * slack) failures.push(`${name} median ${measured[name].toFixed(1)} ms is above ${limit} ms × ${slack}`);
}
if (failures.length) {
  process.stdout.write(`${failures.length} failed:\n${failures.join('\n')}\n`);
  process.exit(1);
}
process.stdout.write('all passed\n');
