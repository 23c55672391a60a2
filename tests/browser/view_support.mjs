// What the glint view browser tests share: starting `glint view` and reading
// the URL it prints, stopping it, and what the page should show inline at a
// step of a trace, worked out here from trace's steps on their own.
import { spawn } from 'node:child_process';

// Starts glint view with `args`; resolves to {child, base, token, port} once it prints its URL.
export function startView(glint, args) {
  return new Promise((resolve, reject) => {
    const child = spawn(glint, ['view', ...args], { stdio: ['ignore', 'pipe', 'pipe'] });
    // A test that gives up (exit code 3 from the browser's time limit) still ends the server it started.
    process.once('exit', () => { if (child.exitCode === null) child.kill('SIGTERM'); });
    let printed = '', errors = '';
    const timer = setTimeout(() => reject(new Error(`glint view printed no URL: ${printed}${errors}`)), 30000);
    child.stderr.on('data', (chunk) => { errors += chunk; });
    child.stdout.on('data', (chunk) => {
      printed += chunk;
      const found = printed.match(/http:\/\/127\.0\.0\.1:(\d+)\/\?token=([0-9a-f]+)/);
      if (!found) return;
      clearTimeout(timer);
      resolve({ child, base: `http://127.0.0.1:${found[1]}`, port: Number(found[1]), token: found[2] });
    });
    child.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`glint view exited with ${code}: ${errors}`));
    });
  });
}

// Ends the server this test started (by its own process), waiting for it to exit.
export function stopView(server) {
  return new Promise((resolve) => {
    if (server.child.exitCode !== null) return resolve();
    server.child.once('exit', () => resolve());
    server.child.kill('SIGTERM');
  });
}

function sameCall(a, b) {
  return JSON.stringify(a.call_stack) === JSON.stringify(b.call_stack);
}

// {line: [{name, value}]}: for each line, what its latest visit before step `position` wrote.
// A visit is a run of consecutive steps on one line in one call.
export function expectedInlineValues(steps, position) {
  const lines = {};
  for (let i = 0; i < position; ++i) {
    const step = steps[i];
    const newVisit = i === 0 || steps[i - 1].line !== step.line || steps[i - 1].file !== step.file || !sameCall(steps[i - 1], step);
    if (newVisit || !lines[step.line]) lines[step.line] = [];
    for (const written of step.values) {
      lines[step.line] = lines[step.line].filter((entry) => entry.name !== written.name);
      lines[step.line].push({ name: written.name, value: written.value });
    }
  }
  for (const line of Object.keys(lines)) if (lines[line].length === 0) delete lines[line];
  return lines;
}

// {name: value}: each variable's latest value written before step `position`.
export function expectedVariables(steps, position) {
  const variables = {};
  for (let i = 0; i < position; ++i) {
    for (const written of steps[i].values) variables[written.name] = written.value;
  }
  return variables;
}

// The 1-based line of the first line of `text` that holds `needle`, after the first line that holds `after`.
export function lineOfText(text, needle, after) {
  const lines = text.split('\n');
  const start = lines.findIndex((line) => line.includes(after));
  const index = lines.findIndex((line, i) => i >= start && line.includes(needle));
  if (start < 0 || index < 0) throw new Error(`no line holds '${needle}' after '${after}'`);
  return index + 1;
}

export function median(values) {
  const sorted = [...values].sort((a, b) => a - b);
  const middle = Math.floor(sorted.length / 2);
  return sorted.length % 2 ? sorted[middle] : (sorted[middle - 1] + sorted[middle]) / 2;
}
