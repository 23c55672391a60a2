// One pane: a pair of shaders (a page may hold several) drawn by glint, with
// llvmpipe's frame and the difference heat map overlaid or swapped in, the
// heat map's legend, and a click that opens a pixel's fragment.
import { ApiError, getJson, withQuery } from './api.js';
import { element, formatNumber } from './format.js';

export class FramePane {
  constructor(container, app, { pair, name }) {
    this.app = app;
    this.pair = pair;
    this.name = name;
    this.status = null;
    this.comparison = null;  // glint diff's JSON, once asked for
    this.marked = null;

    this.root = element('section', 'pane');
    this.root.dataset.pane = name;
    container.append(this.root);
    const header = element('div', 'pane-header');
    this.title = element('span', 'pane-title');
    header.append(this.title);
    if (app.info.kind === 'page') header.append(this.pairChooser());
    this.root.append(header);

    const toggles = element('div', 'toggles');
    this.showReference = this.checkbox(toggles, "llvmpipe's frame", 'toggle-reference');
    this.showHeatMap = this.checkbox(toggles, 'heat map', 'toggle-heatmap');
    this.mode = element('select', 'mode');
    for (const [value, label] of [['overlay', 'overlay'], ['swap', 'swap in']]) {
      const option = element('option', '', label);
      option.value = value;
      this.mode.append(option);
    }
    this.opacity = element('input', 'opacity');
    this.opacity.type = 'range';
    this.opacity.min = '0';
    this.opacity.max = '100';
    this.opacity.value = '50';
    this.opacity.title = 'opacity of the overlay';
    toggles.append(this.mode, this.opacity);
    for (const control of [this.showReference, this.showHeatMap, this.mode, this.opacity]) {
      control.addEventListener('input', () => this.showLayers());
    }
    this.root.append(toggles);

    this.stack = element('div', 'frame-stack');
    this.image = element('img', 'frame glint-frame');
    this.image.alt = "glint's frame";
    this.reference = element('img', 'frame reference-frame hidden');
    this.reference.alt = "llvmpipe's frame";
    this.heatMap = element('img', 'frame heat-map hidden');
    this.heatMap.alt = 'difference heat map';
    this.marker = element('div', 'pixel-marker hidden');
    this.placeholder = element('div', 'frame-placeholder hidden');
    this.stack.append(this.image, this.reference, this.heatMap, this.marker, this.placeholder);
    this.stack.addEventListener('click', (event) => this.picked(event));
    this.root.append(this.stack);

    this.legend = element('div', 'legend hidden');
    this.message = element('div', 'pane-message');
    this.root.append(this.legend, this.message, this.showPanel());
  }

  // glint render --show over this pane's frame: an expression at a line, or a map, with its legend.
  showPanel() {
    const panel = element('div', 'show-panel');
    const controls = element('div', 'show-controls');
    this.showExpression = element('input', 'show-expression');
    this.showExpression.placeholder = 'show a GLSL expression over the frame, e.g. dot(N, L)';
    this.showLine = element('input', 'show-line');
    this.showLine.placeholder = 'at line';
    this.showLine.size = 6;
    this.showMap = element('select', 'show-map');
    for (const [value, label] of [['', 'or a map…'], ['ub', 'ub: NaN and Inf'], ['cost', 'cost: steps'], ['overdraw', 'overdraw'],
      ['branch', 'branch: the if at line'], ['hits', 'hits: reached line']]) {
      const option = element('option', '', label);
      option.value = value;
      this.showMap.append(option);
    }
    const button = element('button', 'show-button', 'show');
    button.addEventListener('click', () => this.showFrame());
    this.showExpression.addEventListener('keydown', (event) => { if (event.key === 'Enter') this.showFrame(); });
    controls.append(this.showExpression, this.showLine, this.showMap, button);
    this.showSummary = element('div', 'show-summary muted');
    this.showImage = element('img', 'show-frame hidden');
    this.showImage.alt = 'the frame of the expression';
    panel.append(controls, this.showSummary, this.showImage);
    return panel;
  }

  async showFrame() {
    const expression = this.showExpression.value.trim(), map = this.showMap.value;
    const query = { ...this.query(), generation: this.status ? this.status.generation : '' };
    const line = this.showLine.value.trim();
    // branch and hits are maps of one line: glint render --map branch:LINE, hits:LINE.
    if (map === 'branch' || map === 'hits') query.map = `${map}:${line}`;
    else if (map) query.map = map;
    else query.expr = expression;
    if (line && !query.map) query.at = line;
    this.showSummary.className = 'show-summary muted';
    this.showSummary.textContent = 'drawing…';
    try {
      const shown = await getJson('/api/show', query);
      const loaded = new Promise((resolve) => {
        this.showImage.onload = () => resolve(true);
        this.showImage.onerror = () => resolve(false);
      });
      this.showImage.src = withQuery('/api/show.png', query);
      this.showImage.classList.remove('hidden');
      await loaded;
      this.showSummary.textContent = shown.summary;
    } catch (error) {
      this.showImage.classList.add('hidden');
      this.showSummary.className = 'show-summary problem';
      this.showSummary.textContent = error.message;
    }
  }

  checkbox(container, label, className) {
    const wrapper = element('label', className);
    const box = element('input');
    box.type = 'checkbox';
    wrapper.append(box, document.createTextNode(` ${label}`));
    container.append(wrapper);
    return box;
  }

  pairChooser() {
    const chooser = element('span', 'pair-chooser');
    const [vertex, fragment] = (this.pair || this.app.info.pair).split(',');
    const select = (ids, chosen, className) => {
      const list = element('select', className);
      for (const id of ids) {
        const option = element('option', '', id);
        option.value = id;
        option.selected = id === chosen;
        list.append(option);
      }
      list.addEventListener('change', () => {
        this.pair = `${this.vertexSelect.value},${this.fragmentSelect.value}`;
        this.comparison = null;
        this.refresh();
        this.app.paneChanged(this);
      });
      return list;
    };
    this.vertexSelect = select(this.app.info.vertex_ids, vertex, 'vertex-id');
    this.fragmentSelect = select(this.app.info.fragment_ids, fragment, 'fragment-id');
    chooser.append(this.vertexSelect, this.fragmentSelect);
    return chooser;
  }

  query() { return this.app.query(this); }

  // Draws (or finds drawn) the pane's frame and shows it, or says why there is none;
  // `known` is the status an edit's answer already holds.
  async refresh(known = null) {
    const query = this.query();
    this.title.textContent = `${this.name}: ${this.pair || this.app.info.pair || this.app.info.input || 'the lecture scene'}`;
    let status = known;
    try {
      if (!status) status = await getJson('/api/render', query);
    } catch (error) {
      this.showProblem(error.message);
      return null;
    }
    this.status = status;
    this.comparison = null;
    this.width = status.width;
    this.height = status.height;
    // Shown at its size, or smaller when two panes share the width; a click is mapped back to image pixels.
    this.stack.style.maxWidth = `${status.width}px`;
    this.stack.style.aspectRatio = `${status.width} / ${status.height}`;
    const lines = [];
    if (!status.compiles) {
      const errors = status.diagnostics.filter((diagnostic) => diagnostic.severity === 'error');
      this.showProblem(`The shaders do not compile (${errors.length} error${errors.length === 1 ? '' : 's'}); see the source.`);
    } else if (status.stopped) {
      this.showProblem(`The ${status.stopped.stage} shader stopped at the step budget: ${status.stopped.text}`, true);
    } else {
      const loaded = new Promise((resolve) => {
        this.image.onload = () => resolve(true);
        this.image.onerror = () => resolve(false);
      });
      this.image.src = withQuery('/api/frame.png', { ...query, generation: status.generation });
      this.image.classList.remove('hidden');
      this.placeholder.classList.add('hidden');
      lines.push(`drawn by glint in ${formatNumber(status.draw_ms)} ms, ${status.fragments_shaded} fragments shaded`);
      this.message.className = 'pane-message';
      this.message.textContent = lines.join(' · ');
      for (const warning of status.warnings) this.message.append(element('div', 'warning', `warning: ${warning}`));
      await loaded;
    }
    this.showLayers();
    return status;
  }

  showProblem(text, stopped = false) {
    this.image.classList.add('hidden');
    this.placeholder.classList.remove('hidden');
    this.placeholder.textContent = stopped ? 'no frame: a shader stopped' : 'no frame';
    this.message.className = `pane-message problem${stopped ? ' stopped' : ''}`;
    this.message.textContent = text;
  }

  // llvmpipe's frame and the heat map, fetched when first shown.
  async showLayers() {
    const wanted = this.showReference.checked || this.showHeatMap.checked;
    const swap = this.mode.value === 'swap';
    if (wanted && this.comparison === null && this.status && this.status.ok) {
      this.comparison = 'pending';
      try {
        this.comparison = await getJson('/api/diff', this.query());
        const query = { ...this.query(), generation: this.status.generation };
        this.reference.src = withQuery('/api/reference.png', query);
        this.heatMap.src = withQuery('/api/heatmap.png', query);
      } catch (error) {
        this.comparison = { error: error instanceof ApiError ? error.message : String(error) };
      }
    }
    if (this.comparison === 'pending') return;
    const failed = this.comparison && this.comparison.error;
    const opacity = swap ? 1 : Number(this.opacity.value) / 100;
    const showing = (box) => box.checked && !failed && this.comparison !== null;
    this.reference.classList.toggle('hidden', !showing(this.showReference));
    this.heatMap.classList.toggle('hidden', !showing(this.showHeatMap));
    this.reference.style.opacity = String(this.showHeatMap.checked && swap ? 0 : opacity);
    this.heatMap.style.opacity = String(opacity);
    this.image.style.visibility = swap && wanted && !failed ? 'hidden' : 'visible';
    this.opacity.disabled = swap;
    this.showLegend(failed);
  }

  showLegend(failed) {
    this.legend.replaceChildren();
    const shown = (this.showHeatMap.checked || this.showReference.checked) && this.comparison && this.comparison !== 'pending';
    this.legend.classList.toggle('hidden', !shown);
    if (!shown) return;
    if (failed) {
      this.legend.append(element('span', 'problem', this.comparison.error));
      return;
    }
    const diff = this.comparison;
    const interior = diff.interior;
    const summary = element('div', 'legend-summary',
      `${diff.renderer}: ${diff.pass ? 'PASS' : 'FAIL'} · interior ${formatNumber(interior.within_fraction * 100)}% within ` +
      `${diff.tolerance}/255, max ${interior.max_difference}/255 · coverage differs on ${diff.coverage.only_glint + diff.coverage.only_reference} pixels`);
    this.legend.append(summary);
    if (this.showHeatMap.checked) {
      const swatches = element('div', 'legend-swatches');
      for (const entry of diff.legend) {
        const item = element('span', 'legend-item');
        const swatch = element('span', 'swatch');
        swatch.style.background = `rgb(${entry.color.join(',')})`;
        item.append(swatch, document.createTextNode(entry.label));
        swatches.append(item);
      }
      this.legend.append(swatches, element('div', 'muted', 'largest channel difference of the 8-bit images, per pixel'));
    }
    if (interior.worst) {
      const worst = element('button', 'link', `open the worst pixel (${interior.worst.x}, ${interior.worst.y})`);
      worst.addEventListener('click', () => this.app.openPixel(this, interior.worst.x, interior.worst.y));
      this.legend.append(worst);
    }
  }

  picked(event) {
    if (!this.width) return;
    const box = this.stack.getBoundingClientRect();
    const x = Math.floor(((event.clientX - box.left) / box.width) * this.width);
    const y = Math.floor(((event.clientY - box.top) / box.height) * this.height);
    if (x < 0 || y < 0 || x >= this.width || y >= this.height) return;
    this.app.openPixel(this, x, y);
  }

  // Marks the pixel the debugger shows; null clears the mark.
  mark(pixel) {
    this.marked = pixel;
    this.marker.classList.toggle('hidden', pixel === null);
    if (pixel === null) return;
    this.marker.style.left = `${((pixel.x + 0.5) / this.width) * 100}%`;
    this.marker.style.top = `${((pixel.y + 0.5) / this.height) * 100}%`;
  }
}
