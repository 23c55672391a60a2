// A shader's source as the student wrote it, in the file's own line numbers
// (a page's script block keeps the page's lines): a gutter that sets
// breakpoints, the line about to run, each line's values inline as an IDE
// shows them, and diagnostics under their lines with the hint.
import { element, formatValue } from './format.js';

export class SourceView {
  constructor(container, { onToggleBreakpoint }) {
    this.container = container;
    this.onToggleBreakpoint = onToggleBreakpoint;
    this.source = null;
    this.lines = new Map();  // line number -> {row, values, notes}
  }

  // source: {file, id, stage, first_line, text}
  show(source) {
    this.source = source;
    this.container.replaceChildren();
    this.lines.clear();
    if (!source) return;
    const texts = source.text.split('\n');
    if (texts.length > 1 && texts[texts.length - 1] === '') texts.pop();
    texts.forEach((text, i) => {
      const number = source.first_line + i;
      const row = element('div', 'line');
      row.dataset.line = String(number);
      const gutter = element('span', 'gutter', String(number));
      gutter.title = 'Set or clear a breakpoint';
      gutter.addEventListener('click', () => this.onToggleBreakpoint(source.file, number));
      const code = element('span', 'code', text.length ? text : ' ');
      const values = element('span', 'inline-values');
      const notes = element('div', 'notes');
      row.append(gutter, code, values, notes);
      this.container.append(row);
      this.lines.set(number, { row, values, notes });
    });
  }

  // Whether `line` of `file` is one of the lines shown.
  holds(file, line) {
    return this.source !== null && this.source.file === file && this.lines.has(line);
  }

  setBreakpoints(breakpoints) {
    if (!this.source) return;
    for (const [number, { row }] of this.lines) {
      row.classList.toggle('breakpoint', breakpoints.has(`${this.source.file}:${number}`));
    }
  }

  // The line about to run (null when none, e.g. at the end).
  setCurrent(file, line) {
    for (const [number, { row }] of this.lines) {
      row.classList.toggle('current', this.source !== null && file === this.source.file && number === line);
    }
    const current = this.lines.get(line);
    if (current && file === this.source?.file) current.row.scrollIntoView({ block: 'nearest' });
  }

  // inline: Map "file:line" -> [{name, value}]
  setInlineValues(inline) {
    if (!this.source) return;
    for (const [number, { values }] of this.lines) {
      const written = inline.get(`${this.source.file}:${number}`);
      values.replaceChildren();
      if (!written) continue;
      for (const { name, value } of written) {
        const shown = element('span', 'inline-value', `${name} = ${formatValue(value)}`);
        shown.dataset.name = name;
        shown.dataset.value = JSON.stringify(value);
        values.append(shown);
      }
    }
  }

  // diagnostics: [{severity, file, line, message, hint}]; those of other files or lines are the caller's to list.
  setDiagnostics(diagnostics) {
    for (const { notes, row } of this.lines.values()) {
      notes.replaceChildren();
      row.classList.remove('has-error', 'has-warning');
    }
    if (!this.source) return;
    for (const diagnostic of diagnostics) {
      if (!this.holds(diagnostic.file, diagnostic.line)) continue;
      const { notes, row } = this.lines.get(diagnostic.line);
      row.classList.add(diagnostic.severity === 'error' ? 'has-error' : 'has-warning');
      const note = element('div', `diagnostic ${diagnostic.severity}`);
      note.dataset.line = String(diagnostic.line);
      const column = diagnostic.column ? `:${diagnostic.column}` : '';
      note.append(element('span', 'message', `${diagnostic.severity} (line ${diagnostic.line}${column}): ${diagnostic.message}`));
      if (diagnostic.hint) note.append(element('span', 'hint', `hint: ${diagnostic.hint}`));
      notes.append(note);
    }
  }
}
