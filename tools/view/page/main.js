// glint view's page: one or two panes of frames, the debugger on the
// fragment a click opens, the source with its values inline, the editor,
// and glint check's findings. Every number comes from glint's API.
import { getJson } from './api.js';
import { DebuggerPanel } from './debugger_panel.js';
import { Editor } from './editor.js';
import { element } from './format.js';
import { Findings } from './findings.js';
import { FramePane } from './frame_pane.js';
import { SourceView } from './source_view.js';

const byId = (id) => document.getElementById(id);
const sizes = ['250x250', '320x320', '500x500', '640x480', '800x800'];

class App {
  async start() {
    this.info = await getJson('/api/info');
    this.frame = this.info.frame;
    this.size = this.info.size;
    this.panes = [];
    this.sources = null;          // GET /api/source of the active pane
    this.currentSource = null;    // the shader on view
    this.currentMaterial = 0;
    this.lastStatus = null;
    this.busy = 0;
    byId('input-name').textContent = this.info.input || 'the lecture scene (no input given)';
    this.sourceView = new SourceView(byId('source'), {
      onToggleBreakpoint: (file, line) => this.debugger.toggleBreakpoint(file, line),
    });
    this.debugger = new DebuggerPanel(this);
    this.editor = new Editor(this);
    this.findings = new Findings(this);
    this.setUpControls();
    this.activePane = this.addPane(this.info.pair);
    await this.refreshAll();
  }

  setUpControls() {
    const frame = byId('frame-number');
    frame.value = String(this.frame);
    frame.disabled = !this.info.frame_turns_the_scene;
    frame.title = this.info.frame_turns_the_scene ? 'the frame number turns the knot, as the lecture\'s animation does'
      : 'a three.js scene file is drawn as saved';
    frame.addEventListener('change', () => {
      const value = Number(frame.value);
      if (!Number.isInteger(value) || value < 0) return;
      this.frame = value;
      this.refreshAll();
    });
    const choice = byId('size-choice');
    const custom = byId('size-custom');
    for (const size of [...new Set([...sizes, this.size]), 'other…']) {
      const option = element('option', '', size);
      option.value = size;
      option.selected = size === this.size;
      choice.append(option);
    }
    choice.addEventListener('change', () => {
      custom.classList.toggle('hidden', choice.value !== 'other…');
      if (choice.value === 'other…') return custom.focus();
      this.size = choice.value;
      this.refreshAll();
    });
    custom.addEventListener('change', () => {
      if (!/^\d+x\d+$/.test(custom.value)) return this.showBanner('a size is WIDTHxHEIGHT, e.g. 400x300', true);
      this.size = custom.value;
      this.refreshAll();
    });
    const add = byId('add-pane');
    const pairs = this.info.vertex_ids.length * this.info.fragment_ids.length;
    add.classList.toggle('hidden', this.info.kind !== 'page' || pairs < 2);
    add.addEventListener('click', () => {
      if (this.panes.length >= 2) return;
      const [vertex, fragment] = this.info.pair.split(',');
      const other = this.info.fragment_ids.find((id) => id !== fragment);
      const pair = other ? `${vertex},${other}` : `${this.info.vertex_ids.find((id) => id !== vertex)},${fragment}`;
      document.body.classList.add('two-panes');
      this.addPane(pair).refresh();
      add.classList.add('hidden');
    });
    byId('show-vertex').addEventListener('click', () => this.showStage('vertex'));
    byId('show-fragment').addEventListener('click', () => this.showStage('fragment'));
  }

  addPane(pair) {
    const pane = new FramePane(byId('panes'), this, { pair: this.info.kind === 'page' ? pair : '', name: this.panes.length ? 'B' : 'A' });
    this.panes.push(pane);
    return pane;
  }

  openPixel(pane, x, y) {
    return this.debugger.openPixel(pane, x, y);
  }

  query(pane) {
    return { pair: this.info.kind === 'page' ? pane.pair : '', frame: this.frame, size: this.size };
  }

  setBusy(on) {
    this.busy += on ? 1 : -1;
    byId('busy').classList.toggle('hidden', this.busy <= 0);
  }

  showBanner(text, problem = false) {
    const banner = byId('banner');
    banner.className = `banner${problem ? ' problem' : ''}`;
    banner.textContent = text;
    const close = element('button', 'small', '×');
    close.addEventListener('click', () => banner.classList.add('hidden'));
    banner.append(close);
  }

  // Draws every pane again (frame, size or shaders changed), then what depends on the drawing.
  async refreshAll() {
    this.setBusy(true);
    try {
      const statuses = await Promise.all(this.panes.map((pane) => pane.refresh()));
      this.lastStatus = statuses[this.panes.indexOf(this.activePane)];
      await this.loadSources();
      if (this.debugger.target) await this.debugger.reopen();
      else this.showSourceFor(this.activePane, null);
      this.findings.refresh();
    } finally {
      this.setBusy(false);
    }
  }

  async loadSources() {
    this.sources = await getJson('/api/source', this.query(this.activePane));
  }

  paneChanged(pane) {
    if (pane !== this.activePane) return;
    this.loadSources().then(() => this.showSourceFor(pane, this.debugger.report));
    this.findings.refresh();
  }

  // Shows the shader a trace ran (its material and stage), or the active pane's fragment shader.
  showSourceFor(pane, report) {
    if (pane !== this.activePane) {
      this.activePane = pane;
      this.loadSources().then(() => this.showSourceFor(pane, report));
      this.findings.refresh();
      return;
    }
    if (!this.sources) return;
    const materials = this.sources.materials;
    if (report) {
      const found = materials.findIndex((material) => material.meshes.includes(report.mesh));
      if (found >= 0) this.currentMaterial = found;
    }
    this.showStage(report ? report.stage : this.currentSource?.stage ?? 'fragment');
  }

  showStage(stage) {
    const material = this.sources?.materials[this.currentMaterial];
    if (!material) return;
    const source = material[stage];
    const same = this.currentSource && this.currentSource.file === source.file && this.currentSource.id === source.id &&
      this.currentSource.text === source.text;
    this.currentSource = source;
    byId('source-name').textContent = `${source.stage} shader: ${source.file}${source.id ? `#${source.id}` : ''}` +
      (source.edited ? ' (edited, not saved)' : '');
    byId('show-vertex').classList.toggle('chosen', stage === 'vertex');
    byId('show-fragment').classList.toggle('chosen', stage === 'fragment');
    if (!same || !this.sourceView.source) this.sourceView.show(source);
    this.editor.stop();
    this.editor.showDiagnostics(this.diagnostics());
    this.debugger.moved('');
  }

  // Compile diagnostics, and the place a shader stopped at its step budget.
  diagnostics() {
    const status = this.lastStatus;
    if (!status) return [];
    const list = [...status.diagnostics];
    if (status.stopped) {
      list.push({ severity: 'error', file: status.stopped.file, line: status.stopped.line, column: status.stopped.column,
        message: `${status.stopped.stage} shader stopped: ${status.stopped.message}`,
        hint: 'make sure every loop ends; raise --step-budget if this much work is intended' });
    }
    return list;
  }

  showSourceAt(file, line) {
    const material = this.sources?.materials[this.currentMaterial];
    if (!material) return;
    for (const stage of ['vertex', 'fragment']) {
      const source = material[stage];
      const lines = source.text.split('\n').length;
      if (source.file === file && line >= source.first_line && line < source.first_line + lines) this.showStage(stage);
    }
  }

  // After a run of edited shaders (status: POST /api/source's answer) or a save.
  async afterEdit(status) {
    // The edited pane's frame first: the other pane's drawing would hold the server up.
    this.lastStatus = (await this.activePane.refresh(status)) ?? status;
    await Promise.all(this.panes.filter((pane) => pane !== this.activePane).map((pane) => pane.refresh()));
    await this.loadSources();
    this.findings.refresh();
    if (!this.lastStatus) return;
    if (this.lastStatus.ok && this.debugger.target) {
      await this.debugger.reopen();
    } else {
      this.showSourceFor(this.activePane, this.debugger.report);
      if (!this.lastStatus.ok) this.debugger.showProblem(this.lastStatus.compiles
        ? 'a shader stopped at its step budget; the source shows where'
        : 'the shaders do not compile; the source shows the errors at their lines');
    }
  }
}

const app = new App();
window.glintView = app;
app.start().catch((error) => {
  const banner = byId('banner');
  banner.className = 'banner problem';
  banner.textContent = `glint view could not start: ${error.message}`;
});
