// Drives `glint dap` with DebugClient from @vscode/debugadapter-testsupport,
// the client VS Code's own debug adapters are tested with, through a session
// on the lecture's Phong page; prints the protocol transcript (abbreviated)
// and each request's latency.
// Usage: node tests/dap/dap_session.mjs GLINT_BINARY SOURCE_DIR
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import path from 'node:path';
import testsupport from '@vscode/debugadapter-testsupport';

const { DebugClient } = testsupport;
const [glint, sourceDir] = process.argv.slice(2);
if (!glint || !sourceDir) {
  console.error('usage: node dap_session.mjs GLINT_BINARY SOURCE_DIR');
  process.exit(2);
}
const page = path.join(sourceDir, 'samples/w06_task2_phong.html');
const program = `${page}#phong.vert,phong_phong.frag`;
const pixel = [200, 200];

// Every message both ways, abbreviated, and the time each request took.
const transcript = [];
const latencies = new Map();
function abbreviated(message) {
  const text = JSON.stringify(message);
  return text.length > 160 ? `${text.slice(0, 157)}...` : text;
}

function client() {
  const dc = new DebugClient(glint, 'dap', 'glint');
  const send = dc.send.bind(dc);
  dc.send = async (command, args) => {
    transcript.push(`-> ${abbreviated({ command, arguments: args })}`);
    const started = process.hrtime.bigint();
    try {
      return await send(command, args);
    } finally {
      const took = Number(process.hrtime.bigint() - started) / 1e6;
      if (!latencies.has(command)) latencies.set(command, []);
      latencies.get(command).push(took);
    }
  };
  const started = dc.start.bind(dc);
  dc.start = async () => {
    await started();
    // A write after glint dap has ended (a late request) must fail that request, not the test run.
    dc._adapterProcess.stdin.on('error', () => {});
  };
  const dispatch = dc.dispatch.bind(dc);
  dc.dispatch = (body) => {
    transcript.push(`<- ${abbreviated(JSON.parse(body))}`);
    dispatch(body);
  };
  return dc;
}

// What `glint trace --json` has at the pixel: the trace, and each variable's value before step `line` first runs.
const traced = JSON.parse(execFileSync(glint, ['trace', program, '--pixel', pixel.join(','), '--json'],
                                       { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] })).traces[0];
function writtenBefore(line) {
  const values = {};
  for (const step of traced.steps) {
    if (step.line === line) break;
    for (const value of step.values) values[value.name] = value.value;
  }
  return values;
}

// The floats a DAP value shows, read back as float32 (the adapter writes the fewest digits that do).
function floats(text) {
  return (text.match(/-?[0-9.]+(e[-+]?[0-9]+)?|NaN|-?Infinity|nan|-?inf/g) || []).map((n) => Math.fround(Number(n)));
}
function sameFloats(shown, expected, what) {
  const want = [expected].flat(2).map((n) => Math.fround(n));
  assert.deepEqual(floats(shown), want, `${what}: shown ${shown}, traced ${JSON.stringify(expected)}`);
}

// disconnect ends glint dap cleanly: exit code 0.
async function disconnect(dc) {
  const exited = new Promise((resolve) => dc._adapterProcess.once('exit', (code) => resolve(code)));
  await dc.disconnectRequest({});
  assert.equal(await exited, 0, 'glint dap exits with 0 after disconnect');
}

async function scopeVariables(dc, threadId) {
  const stack = await dc.stackTraceRequest({ threadId });
  const scopes = await dc.scopesRequest({ frameId: stack.body.stackFrames[0].id });
  const byName = {};
  for (const scope of scopes.body.scopes) {
    const variables = await dc.variablesRequest({ variablesReference: scope.variablesReference });
    byName[scope.name] = Object.fromEntries(variables.body.variables.map((v) => [v.name, v]));
  }
  return { stack: stack.body.stackFrames, scopes: byName };
}

async function expectStop(dc, action, reason, line) {
  const [stopped] = await Promise.all([dc.waitForEvent('stopped'), action()]);
  assert.equal(stopped.body.reason, reason, JSON.stringify(stopped.body));
  if (line !== undefined) {
    const stack = await dc.stackTraceRequest({ threadId: stopped.body.threadId });
    assert.equal(stack.body.stackFrames[0].line, line);
    assert.equal(stack.body.stackFrames[0].source.path, page);
  }
  return stopped.body;
}

const checks = [];
function check(name, run) {
  checks.push({ name, run });
}

check('breakpoints, a conditional one, scopes equal glint trace --json, evaluate, steps and stepBack', async () => {
  const dc = client();
  await dc.start();
  try {
    const initialized = await dc.initializeRequest({ adapterID: 'glint', linesStartAt1: true, columnsStartAt1: true });
    assert.equal(initialized.body.supportsStepBack, true);
    assert.ok(initialized.body.exceptionBreakpointFilters.some((f) => f.filter === 'nan'));
    const configured = dc.waitForEvent('initialized').then(async () => {
      // ka is 0.3: the breakpoint at 64 holds, the one at 67 never does.
      const placed = await dc.setBreakpointsRequest({
        source: { path: page },
        breakpoints: [{ line: 83 }, { line: 64, condition: 'ka > 0.2' }, { line: 67, condition: 'ka > 0.5' }],
      });
      assert.deepEqual(placed.body.breakpoints.map((b) => [b.verified, b.line]), [[true, 83], [true, 64], [true, 67]]);
      await dc.setExceptionBreakpointsRequest({ filters: [] });
      return dc.configurationDoneRequest();
    });
    const stop = await expectStop(dc, () => Promise.all([configured, dc.launch({ program, pixel })]), 'breakpoint', 83);
    const thread = stop.threadId;
    const threads = await dc.threadsRequest();
    assert.equal(threads.body.threads.length, 4);
    assert.ok(threads.body.threads.find((t) => t.id === thread).name.includes('(debugged)'));

    // Locals and Varyings at line 83 against the trace.
    let { scopes } = await scopeVariables(dc, thread);
    const written = writtenBefore(83);
    for (const [name, variable] of Object.entries(scopes.Locals)) {
      if (name in written) sameFloats(variable.value, written[name], name);
      else assert.equal(variable.value, '<not yet assigned>', name);
    }
    assert.deepEqual(Object.keys(written).sort(), ['C', 'L', 'N']);
    for (const input of traced.inputs) {
      const variable = scopes.Varyings[input.name] ?? scopes['Built-ins'][input.name];
      assert.ok(variable, `${input.name} in a scope`);
      sameFloats(variable.value, input.value, input.name);
    }
    assert.ok('light_position' in scopes.Uniforms);
    assert.ok('gl_FrontFacing' in scopes['Built-ins']);
    // A vector expands into its components, each the traced float.
    const parts = await dc.variablesRequest({ variablesReference: scopes.Locals.L.variablesReference });
    assert.deepEqual(parts.body.variables.map((v) => v.name), ['x', 'y', 'z']);
    parts.body.variables.forEach((v, k) => sameFloats(v.value, written.L[k], `L.${v.name}`));

    // evaluate: any GLSL expression in scope, and a value not assigned yet says so.
    const frame = (await dc.stackTraceRequest({ threadId: thread })).body.stackFrames[0].id;
    const evaluated = await dc.evaluateRequest({ expression: 'L.x * 2.0', frameId: frame, context: 'watch' });
    assert.equal(Math.fround(Number(evaluated.body.result)), Math.fround(Math.fround(written.L[0]) * 2));
    await assert.rejects(dc.evaluateRequest({ expression: 'V', frameId: frame, context: 'hover' }),
                         /not been assigned yet/);

    // next, stepIn into PhongReflection, whose Arguments are main's values.
    await expectStop(dc, () => dc.nextRequest({ threadId: thread }), 'step', 85);
    await expectStop(dc, () => dc.stepInRequest({ threadId: thread }), 'step', 62);
    ({ scopes } = await scopeVariables(dc, thread));
    const atCall = writtenBefore(85);
    for (const name of ['C', 'L', 'N', 'V']) sameFloats(scopes.Arguments[name].value, atCall[name], `argument ${name}`);
    // The conditional breakpoint at 64 stops; stepBack and reverseContinue go back exactly.
    await expectStop(dc, () => dc.continueRequest({ threadId: thread }), 'breakpoint', 64);
    await expectStop(dc, () => dc.stepBackRequest({ threadId: thread }), 'step', 63);
    await expectStop(dc, () => dc.reverseContinueRequest({ threadId: thread }), 'breakpoint', 83);
    await expectStop(dc, () => dc.continueRequest({ threadId: thread }), 'breakpoint', 64);
    await expectStop(dc, () => dc.stepOutRequest({ threadId: thread }), 'step', 86);
    await expectStop(dc, () => dc.continueRequest({ threadId: thread }), 'finished');
    // At the end the output is the traced one.
    const end = await dc.evaluateRequest({ expression: 'gl_FragColor', context: 'repl' });
    sameFloats(end.body.result, traced.outputs.gl_FragColor, 'gl_FragColor');
    await disconnect(dc);
  } finally {
    dc.stopAdapter();
  }
});

check('the NaN exception breakpoint', async () => {
  const nanPage = path.join(sourceDir, 'tests/data/render/nan_specular.html');
  const dc = client();
  await dc.start();
  try {
    await dc.initializeRequest({ adapterID: 'glint' });
    const configured = dc.waitForEvent('initialized').then(async () => {
      await dc.setExceptionBreakpointsRequest({ filters: ['nan'] });
      return dc.configurationDoneRequest();
    });
    const [stopped] = await Promise.all([
      dc.waitForEvent('stopped'), configured, dc.launch({ program: nanPage, pixel: [40, 12], size: '120x120' }),
    ]);
    assert.equal(stopped.body.reason, 'exception');
    assert.equal(stopped.body.description, 'NaN or Inf produced');
    assert.match(stopped.body.text, /NaN written at .*nan_specular\.html:38: /);
    await disconnect(dc);
  } finally {
    dc.stopAdapter();
  }
});

check('a compile error is an output event with its line', async () => {
  const dc = client();
  await dc.start();
  try {
    await dc.initializeRequest({ adapterID: 'glint' });
    const broken = path.join(sourceDir, 'tests/dap/broken.frag');
    const errorOutput = new Promise((resolve) => {
      dc.on('output', (event) => { if (event.body.category === 'stderr') resolve(event.body); });
    });
    const terminated = dc.waitForEvent('terminated');
    await assert.rejects(dc.launch({ program: broken, vertex: path.join(sourceDir, 'tests/data/check/base.vert'),
                                     pixel: [250, 250] }), /do not compile/);
    await terminated;
    const output = await errorOutput;
    assert.equal(output.line, 6);
    assert.equal(output.source.path, broken);
    assert.match(output.output, /shininess/);
    await disconnect(dc);
  } finally {
    dc.stopAdapter();
  }
});

check('a malformed message gets an error response and the session goes on', async () => {
  const dc = client();
  await dc.start();
  try {
    await dc.initializeRequest({ adapterID: 'glint' });
    const answered = new Promise((resolve) => {
      const original = dc.dispatch;
      dc.dispatch = (body) => {
        const message = JSON.parse(body);
        if (message.type === 'response' && message.request_seq === 0) resolve(message);
        else original(body);
      };
    });
    const text = '{"seq": 99, "type": "request", "command": ';
    transcript.push(`-> ${text} (malformed)`);
    dc.outputStream.write(`Content-Length: ${Buffer.byteLength(text)}\r\n\r\n${text}`);
    const response = await answered;
    assert.equal(response.success, false);
    assert.match(response.message, /not JSON/);
    await assert.rejects(dc.send('frobnicate', {}), /unknown request 'frobnicate'/);
    const again = await dc.send('threads').catch((error) => error);
    assert.match(String(again.message ?? again), /launch/);
    await disconnect(dc);
  } finally {
    dc.stopAdapter();
  }
});

let failed = 0;
for (const { name, run } of checks) {
  try {
    await run();
    console.log(`ok - ${name}`);
  } catch (error) {
    failed += 1;
    console.log(`not ok - ${name}\n${error.stack}`);
  }
}
console.log('\ntranscript (abbreviated):');
for (const line of transcript.slice(0, 80)) console.log(`  ${line}`);
if (transcript.length > 80) console.log(`  … ${transcript.length - 80} more messages`);
console.log('\nlatency per request (ms): count, median, max');
for (const [command, times] of [...latencies.entries()].sort()) {
  const sorted = [...times].sort((a, b) => a - b);
  const median = sorted[Math.floor(sorted.length / 2)];
  console.log(`  ${command.padEnd(24)} ${String(times.length).padStart(3)}  ${median.toFixed(2).padStart(8)}  ` +
              `${sorted[sorted.length - 1].toFixed(2).padStart(8)}`);
}
process.exit(failed === 0 ? 0 : 1);
