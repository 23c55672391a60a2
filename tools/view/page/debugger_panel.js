// The fragment (or vertex) a click opened: its trace from /api/trace, exactly
// what `glint trace --json` prints, stepped in the browser; the pixel's
// other layers and the triangle's vertices; variables, outputs and vectors
// from the trace at the current stop; watches and the quad from the
// server's debugger at the same stop.
import { getJson, postJson } from './api.js';
import { cssColor, element, formatValue } from './format.js';
import { Stepper } from './stepper.js';
import { VectorsView } from './vectors_view.js';

const byId = (id) => document.getElementById(id);

export class DebuggerPanel {
  constructor(app) {
    this.app = app;
    this.target = null;      // {pane, kind: 'fragment', x, y, layer} or {pane, kind: 'vertex', mesh, vertex, fragment}
    this.document = null;    // the trace JSON
    this.report = null;      // its first trace
    this.stepper = new Stepper(null);
    this.breakpoints = new Set();
    this.watches = [];
    this.quadExpression = '';
    this.evaluation = 0;     // the latest request; older answers are dropped
    this.evaluationTimer = null;
    this.vectors = new VectorsView(byId('vectors'));

    const moves = {
      'step': () => this.stepper.step(),
      'next': () => this.stepper.next(this.breakpoints),
      'finish': () => this.stepper.finish(this.breakpoints),
      'continue': () => this.stepper.continueForward(this.breakpoints),
      'reverse-step': () => this.stepper.reverseStep(),
      'reverse-next': () => this.stepper.reverseNext(),
      'reverse-finish': () => this.stepper.reverseFinish(),
      'reverse-continue': () => this.stepper.reverseContinue(this.breakpoints),
    };
    for (const [id, move] of Object.entries(moves)) byId(id).addEventListener('click', () => this.moved(move()));
    byId('step-slider').addEventListener('input', (event) => this.moved(this.stepper.goTo(Number(event.target.value))));
    byId('watch-form').addEventListener('submit', (event) => {
      event.preventDefault();
      const expression = byId('watch-input').value.trim();
      if (expression && !this.watches.includes(expression)) this.watches.push(expression);
      byId('watch-input').value = '';
      this.evaluate();
    });
    byId('quad-form').addEventListener('submit', (event) => {
      event.preventDefault();
      this.quadExpression = byId('quad-input').value.trim();
      this.evaluate();
    });
    document.addEventListener('keydown', (event) => {
      if (event.target instanceof HTMLInputElement || event.target instanceof HTMLTextAreaElement) return;
      const keys = { F10: 'next', F11: event.shiftKey ? 'finish' : 'step', F5: 'continue' };
      const move = keys[event.key];
      if (move && this.report) {
        event.preventDefault();
        this.moved(moves[move]());
      }
    });
  }

  toggleBreakpoint(file, line) {
    const key = `${file}:${line}`;
    if (this.breakpoints.has(key)) this.breakpoints.delete(key); else this.breakpoints.add(key);
    this.app.sourceView.setBreakpoints(this.breakpoints);
  }

  // Opens the fragment at a pixel of a pane: the layer the image shows, or `layer`.
  async openPixel(pane, x, y, layer = null, line = null) {
    const query = { ...pane.query(), x, y };
    if (layer !== null) query.layer = layer;
    this.app.setBusy(true);
    try {
      const document = await getJson('/api/trace', query);
      this.target = { pane, kind: 'fragment', x, y, layer: document.layer ?? null };
      this.show(document, line);
      for (const other of this.app.panes) other.mark(other === pane ? { x, y } : null);
    } catch (error) {
      this.showProblem(`pixel (${x}, ${y}): ${error.message}`);
    } finally {
      this.app.setBusy(false);
    }
  }

  async openVertex(pane, mesh, vertex, line = null) {
    const fragment = this.target && this.target.kind === 'fragment' ? this.target : this.target?.fragment ?? null;
    this.app.setBusy(true);
    try {
      const document = await getJson('/api/trace', { ...pane.query(), mesh, vertex });
      this.target = { pane, kind: 'vertex', mesh, vertex, fragment };
      this.show(document, line);
    } catch (error) {
      this.showProblem(`vertex ${vertex}: ${error.message}`);
    } finally {
      this.app.setBusy(false);
    }
  }

  // Opens the same invocation again (after an edit, or another frame).
  async reopen() {
    const target = this.target;
    if (!target) return;
    if (target.kind === 'fragment') await this.openPixel(target.pane, target.x, target.y, target.layer);
    else await this.openVertex(target.pane, target.mesh, target.vertex);
  }

  showProblem(text) {
    this.document = null;
    this.report = null;
    this.stepper = new Stepper(null);
    byId('target').className = 'target problem';
    byId('target').textContent = text;
    byId('layers').replaceChildren();
    byId('corners').replaceChildren();
    this.moved('');
  }

  show(document, line) {
    this.document = document;
    this.report = document.traces && document.traces.length ? document.traces[0] : null;
    this.stepper = new Stepper(this.report);
    this.showTarget();
    this.showLayers();
    this.showCorners();
    this.app.showSourceFor(this.target.pane, this.report);
    if (line !== null) {
      // A finding opens at its line: the first stop there.
      const index = this.stepper.stops.findIndex((position) => this.stepper.steps[position]?.line === line);
      if (index >= 0) this.stepper.goTo(index);
    }
    this.moved('');
  }

  showTarget() {
    const target = byId('target');
    target.className = 'target';
    const document = this.document;
    if (this.target.kind === 'vertex') {
      target.textContent = `vertex ${this.report.vertex} of mesh ${this.report.mesh}` +
        (this.report.mesh_name ? ` '${this.report.mesh_name}'` : '') + ` · ${this.report.steps.length} steps`;
      return;
    }
    const pixel = document.pixel;
    if (!this.report) {
      target.textContent = `pixel (${pixel.x}, ${pixel.y}): no fragment covers it; the image shows the background ` +
        formatValue(pixel.framebuffer);
      return;
    }
    const report = this.report;
    target.textContent = `pixel (${pixel.x}, ${pixel.y}) · layer ${report.layer} of ${pixel.history.length}` +
      ` · mesh ${report.mesh}${report.mesh_name ? ` '${report.mesh_name}'` : ''}, ${report.primitive} ${report.triangle}` +
      ` · ${report.steps.length} steps` + (report.note ? ` · ${report.note}` : '');
  }

  showLayers() {
    const layers = byId('layers');
    layers.replaceChildren();
    if (!this.document.pixel || this.target.kind !== 'fragment') return;
    const pixel = this.document.pixel;
    pixel.history.forEach((entry) => {
      const state = !entry.depth_passed ? 'failed the depth test' : !entry.shaded ? 'not shaded'
        : entry.discarded ? 'discarded' : entry.layer === pixel.visible_layer ? 'visible' : 'covered later';
      const chip = element('button', 'chip',
        `layer ${entry.layer}: mesh ${entry.mesh}, ${entry.primitive} ${entry.triangle}, ${state}`);
      chip.dataset.layer = String(entry.layer);
      chip.classList.toggle('chosen', this.report !== null && entry.layer === this.report.layer);
      chip.addEventListener('click', () => this.openPixel(this.target.pane, pixel.x, pixel.y, entry.layer));
      layers.append(chip);
    });
  }

  showCorners() {
    const corners = byId('corners');
    corners.replaceChildren();
    if (this.target.kind === 'vertex') {
      if (this.target.fragment) {
        const back = element('button', 'chip', '← back to the fragment');
        const fragment = this.target.fragment;
        back.addEventListener('click', () => this.openPixel(fragment.pane, fragment.x, fragment.y, fragment.layer));
        corners.append(back);
      }
      return;
    }
    if (!this.report || !this.report.vertices) return;
    this.report.vertices.forEach((corner, k) => {
      const chip = element('button', 'chip vertex-chip', `vertex ${k} = #${corner.vertex}`);
      chip.title = corner.command;
      chip.addEventListener('click', () => this.openVertex(this.target.pane, this.report.mesh, corner.vertex));
      corners.append(chip);
    });
  }

  // Everything that depends on the stop: called after each move.
  moved(message) {
    const stepper = this.stepper;
    const slider = byId('step-slider');
    slider.max = String(stepper.lastIndex);
    slider.value = String(stepper.index);
    const current = stepper.current;
    const label = byId('step-label');
    if (!this.report) {
      label.textContent = '';
    } else if (current) {
      const calls = current.call_stack.map((frame) => `${frame.function} (called at line ${frame.line})`).join(' → ');
      const loops = current.loop_iterations.length ? ` · iteration ${current.loop_iterations.join('.')}` : '';
      label.textContent = `stop ${stepper.index} of ${stepper.lastIndex} · step ${stepper.position} · line ${current.line}` +
        (calls ? ` · in ${calls}` : '') + loops;
    } else {
      label.textContent = `stop ${stepper.index} of ${stepper.lastIndex} · the shader has finished`;
    }
    if (message) label.append(element('span', 'step-message', ` — ${message}`));
    const view = this.app.sourceView;
    view.setCurrent(current ? current.file : null, current ? current.line : null);
    view.setInlineValues(stepper.inlineValues());
    view.setBreakpoints(this.breakpoints);
    const variables = stepper.variables();
    this.showVariables(variables);
    this.showOutputs();
    this.vectors.update(variables);
    this.evaluate();
  }

  showVariables(variables) {
    const list = byId('variables');
    list.replaceChildren();
    if (!this.report) return;
    const add = (name, value, className, title) => {
      const row = element('div', `variable ${className}`);
      row.dataset.name = name;
      row.append(element('span', 'name', name), element('span', 'value', formatValue(value)));
      if (title) row.title = title;
      row.addEventListener('click', () => {
        byId('quad-input').value = name;
        this.quadExpression = name;
        this.evaluate();
      });
      list.append(row);
    };
    for (const input of this.report.inputs) add(input.name, input.value, 'input', 'an input: as the invocation read it');
    for (const [name, { value, line }] of variables) add(name, value, 'local', `written at line ${line}`);
  }

  showOutputs() {
    const outputs = byId('outputs');
    outputs.replaceChildren();
    if (!this.report) return;
    if (this.report.discarded) {
      outputs.append(element('div', 'output', `discarded${this.report.discarded_at ? ` at line ${this.report.discarded_at.line}` : ''}: no colour`));
    }
    for (const [name, value] of Object.entries(this.report.outputs)) {
      const row = element('div', 'output');
      row.dataset.name = name;
      row.dataset.value = JSON.stringify(value);
      if (name === 'gl_FragColor' && Array.isArray(value)) {
        const swatch = element('span', 'swatch');
        swatch.style.background = cssColor(value);
        row.append(swatch);
      }
      row.append(element('span', 'name', name), element('span', 'value', formatValue(value)));
      outputs.append(row);
    }
  }

  // Watches and the quad, evaluated by the server's debugger at the current stop once the
  // student pauses, so that quick clicks and steps never queue behind the debugger.
  evaluate() {
    clearTimeout(this.evaluationTimer);
    ++this.evaluation;
    this.evaluationTimer = setTimeout(() => this.evaluateNow(), 200);
  }

  async evaluateNow() {
    const watches = byId('watches');
    const quad = byId('quad');
    const request = ++this.evaluation;
    const quadExpression = this.target?.kind === 'fragment' ? this.quadExpression : '';
    // Nothing asked for: no request, so a click or a step never waits on the debugger.
    if (!this.report || (!this.watches.length && !quadExpression)) {
      this.showWatches(null);
      quad.replaceChildren(element('span', 'muted', this.target?.kind === 'vertex' ? 'A vertex has no quad.'
        : 'Click a variable, or write an expression, to see it in the four lanes.'));
      return;
    }
    const current = this.stepper.current;
    const body = { stop: this.stepper.index, expressions: this.watches };
    if (quadExpression) body.quad = quadExpression;
    if (this.target.kind === 'fragment') Object.assign(body, { x: this.target.x, y: this.target.y, layer: this.report.layer });
    else Object.assign(body, { mesh: this.target.mesh, vertex: this.target.vertex });
    let answer;
    try {
      answer = await postJson('/api/evaluate', this.target.pane.query(), body);
    } catch (error) {
      if (request !== this.evaluation) return;
      watches.replaceChildren(element('div', 'problem', error.message));
      quad.replaceChildren();
      return;
    }
    if (request !== this.evaluation) return;
    const expected = current ? current.line : undefined;
    if (answer.line !== expected) {
      // The debugger and the page disagree on where they stand: say so rather than show values of another stop.
      watches.replaceChildren(element('div', 'problem', `the debugger stands at line ${answer.line ?? 'the end'}, not ${expected ?? 'the end'}`));
    } else {
      this.showWatches(answer.values);
    }
    this.showQuad(answer.quad);
  }

  showWatches(values) {
    const watches = byId('watches');
    watches.replaceChildren();
    this.watches.forEach((expression, i) => {
      const row = element('div', 'watch');
      row.dataset.expression = expression;
      const result = values ? values[i] : null;
      row.append(element('span', 'name', expression));
      if (result) row.append(element('span', result.error ? 'value problem' : 'value', result.error ?? result.value));
      const remove = element('button', 'small remove', '×');
      remove.title = 'stop watching';
      remove.addEventListener('click', () => {
        this.watches.splice(this.watches.indexOf(expression), 1);
        this.evaluate();
      });
      row.append(remove);
      watches.append(row);
    });
  }

  showQuad(quad) {
    const box = byId('quad');
    box.replaceChildren();
    if (!quad) return;
    box.append(element('div', 'quad-expression', quad.expression));
    if (quad.error) {
      box.append(element('div', 'problem', quad.error));
      return;
    }
    const grid = element('div', 'quad-grid');
    // Image rows grow downwards; the quad's lane 2 and 3 lie one row up in GL, so above lanes 0 and 1.
    const lanes = [...quad.lanes].sort((a, b) => a.y - b.y || a.x - b.x);
    for (const lane of lanes) {
      const cell = element('div', `quad-lane${lane.traced ? ' traced' : ''}${lane.helper ? ' helper' : ''}`);
      cell.dataset.lane = String(lane.lane);
      cell.append(element('div', 'lane-name', `lane ${lane.lane} (${lane.x}, ${lane.y})${lane.helper ? ' helper' : ''}`),
        element('div', 'value', lane.value));
      grid.append(cell);
    }
    box.append(grid);
    for (const name of ['dFdx', 'dFdy']) {
      if (quad[name] !== undefined) box.append(element('div', 'derivative', `${name} = ${quad[name]}`));
    }
  }
}
