// glint check's findings for the active pane (GET /api/check, what
// `glint check --json` prints): each one that names an invocation opens its
// pixel, or its vertex, at its line.
import { getJson } from './api.js';
import { element, formatNumber } from './format.js';

const byId = (id) => document.getElementById(id);

export class Findings {
  constructor(app) {
    this.app = app;
    this.request = 0;
    byId('run-check').addEventListener('click', () => this.refresh());
  }

  async refresh() {
    const list = byId('findings');
    const request = ++this.request;
    const pane = this.app.activePane;
    list.replaceChildren(element('span', 'muted', 'checking…'));
    let result;
    try {
      result = await getJson('/api/check', pane.query());
    } catch (error) {
      if (request === this.request) list.replaceChildren(element('span', 'problem', error.message));
      return;
    }
    if (request !== this.request) return;
    list.replaceChildren();
    if (result.findings.length === 0) list.append(element('span', 'muted', 'glint check finds nothing to report.'));
    for (const finding of result.findings) {
      const item = element('button', `finding ${finding.severity}`);
      item.dataset.line = String(finding.line);
      const where = `${finding.stage} shader, line ${finding.line}`;
      const count = finding.count ? ` (${formatNumber(finding.count)} invocation${finding.count === 1 ? '' : 's'})` : '';
      item.append(element('span', 'finding-kind', `${finding.severity} · ${finding.kind}`),
        element('span', 'finding-where', where + count), element('span', 'finding-message', finding.message));
      if (finding.hint) item.append(element('span', 'hint', `hint: ${finding.hint}`));
      if (finding.example) item.append(element('span', 'finding-example', finding.example));
      item.addEventListener('click', () => this.open(pane, finding));
      list.append(item);
    }
    for (const note of result.notes ?? []) list.append(element('div', 'muted', note));
  }

  async open(pane, finding) {
    const panel = this.app.debugger;
    if (finding.pixel) {
      // The fragment of the finding's triangle, which need not be the one the image shows.
      await panel.openPixel(pane, finding.pixel.x, finding.pixel.y, null, finding.line);
      const history = panel.document?.pixel?.history ?? [];
      const layer = history.find((entry) => entry.mesh === finding.mesh && entry.triangle === finding.triangle);
      if (layer && panel.report && layer.layer !== panel.report.layer) {
        await panel.openPixel(pane, finding.pixel.x, finding.pixel.y, layer.layer, finding.line);
      }
    } else if (finding.vertex !== undefined) {
      await panel.openVertex(pane, finding.mesh, finding.vertex, finding.line);
    } else {
      this.app.showSourceAt(finding.file, finding.line);
    }
  }
}
