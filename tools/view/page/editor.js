// Editing a shader in the page: the text is run again by glint with every
// tool seeing the edit (POST /api/source), diagnostics appear at their lines
// with the hint, and the file on disk changes only on "save to the file",
// which keeps the file as it was in FILE.bak.
import { postJson } from './api.js';
import { element } from './format.js';

const byId = (id) => document.getElementById(id);

export class Editor {
  constructor(app) {
    this.app = app;
    this.editing = false;
    this.drafts = new Map();  // "file#id" -> text not yet run
    this.textarea = byId('editor');
    byId('edit').addEventListener('click', () => this.start());
    byId('cancel-edit').addEventListener('click', () => this.stop());
    byId('run').addEventListener('click', () => this.run());
    byId('revert').addEventListener('click', () => this.revert());
    byId('save').addEventListener('click', () => this.save());
    this.textarea.addEventListener('keydown', (event) => {
      if (event.key === 'Enter' && (event.ctrlKey || event.metaKey)) {
        event.preventDefault();
        this.run();
      }
    });
    this.textarea.addEventListener('input', () => {
      const source = this.app.currentSource;
      if (source) this.drafts.set(key(source), this.textarea.value);
    });
  }

  // Shows the buttons that fit the source on view.
  update() {
    const source = this.app.currentSource;
    byId('edit').classList.toggle('hidden', this.editing || !source);
    byId('run').classList.toggle('hidden', !this.editing);
    byId('cancel-edit').classList.toggle('hidden', !this.editing);
    byId('revert').classList.toggle('hidden', !source || !source.edited);
    byId('save').classList.toggle('hidden', !source || !source.edited || !source.can_save);
    this.textarea.classList.toggle('hidden', !this.editing);
    byId('source').classList.toggle('hidden', this.editing);
  }

  start() {
    const source = this.app.currentSource;
    if (!source) return;
    this.editing = true;
    this.textarea.value = this.drafts.get(key(source)) ?? source.text;
    this.update();
    this.textarea.focus();
  }

  stop() {
    this.editing = false;
    this.update();
  }

  async run() {
    const source = this.app.currentSource;
    if (!source) return;
    const text = this.editing ? this.textarea.value : (this.drafts.get(key(source)) ?? source.text);
    await this.send([{ file: source.file, id: source.id, text }]);
    this.drafts.delete(key(source));
    this.editing = false;
    this.update();
  }

  async revert() {
    const source = this.app.currentSource;
    if (!source) return;
    this.drafts.delete(key(source));
    this.editing = false;
    await this.send([{ file: source.file, id: source.id, revert: true }]);
    this.update();
  }

  async send(sources) {
    const pane = this.app.activePane;
    this.app.setBusy(true);
    try {
      const status = await postJson('/api/source', pane.query(), { sources });
      await this.app.afterEdit(status);
    } catch (error) {
      this.app.showBanner(error.message, true);
    } finally {
      this.app.setBusy(false);
    }
  }

  async save() {
    const source = this.app.currentSource;
    if (!source) return;
    if (!window.confirm(`Write the edited ${source.stage} shader to ${source.file}? The file as it is now is kept as ${source.file}.bak.`)) return;
    try {
      const saved = await postJson('/api/save', {}, { file: source.file, id: source.id });
      this.app.showBanner(`saved ${saved.saved}; the file as it was is ${saved.backup}`);
      await this.app.afterEdit(null);
    } catch (error) {
      this.app.showBanner(error.message, true);
    }
  }

  // The diagnostics glint gave for the last run: all of them listed, and those of the source on view at their lines.
  showDiagnostics(diagnostics) {
    const list = byId('diagnostics');
    list.replaceChildren();
    const view = this.app.sourceView;
    for (const diagnostic of diagnostics) {
      if (view.holds(diagnostic.file, diagnostic.line)) continue;
      const item = element('button', `diagnostic-link ${diagnostic.severity}`,
        `${diagnostic.severity}: ${diagnostic.file}:${diagnostic.line}: ${diagnostic.message}`);
      item.addEventListener('click', () => this.app.showSourceAt(diagnostic.file, diagnostic.line));
      list.append(item);
    }
    view.setDiagnostics(diagnostics);
  }
}

function key(source) {
  return `${source.file}#${source.id}`;
}
