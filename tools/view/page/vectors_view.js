// The vectors at the current stop drawn as arrows in a small 3D view, in the
// space the shader computes them in, named as the shader names them. The
// student picks which; drag to turn the view. Arrows are drawn at their
// lengths, scaled so the longest fits; each label gives the length too.
import { element, formatNumber, isVector3, numeric } from './format.js';

// The names the lecture uses for the vectors of a reflection model.
const usualNames = /^(n|l|v|r|h)$|normal|light|view|eye|reflect|half/i;
const palette = ['#e4572e', '#17bebb', '#ffc914', '#76b041', '#a06cd5', '#f28fad', '#5fa8d3', '#c0c0c0'];

export class VectorsView {
  constructor(container) {
    this.container = container;
    this.canvas = element('canvas', 'vectors-canvas');
    this.canvas.width = 260;
    this.canvas.height = 220;
    this.choices = element('div', 'vector-choices');
    container.append(this.canvas, this.choices);
    this.chosen = new Set();  // the names drawn
    this.studentChose = false;  // until then, the usual names are drawn as they appear
    this.vectors = [];
    this.yaw = -0.6;
    this.pitch = 0.35;
    let dragging = null;
    this.canvas.addEventListener('pointerdown', (event) => {
      dragging = { x: event.clientX, y: event.clientY };
      this.canvas.setPointerCapture(event.pointerId);
    });
    this.canvas.addEventListener('pointermove', (event) => {
      if (!dragging) return;
      this.yaw += (event.clientX - dragging.x) * 0.01;
      this.pitch = Math.max(-1.5, Math.min(1.5, this.pitch + (event.clientY - dragging.y) * 0.01));
      dragging = { x: event.clientX, y: event.clientY };
      this.draw();
    });
    this.canvas.addEventListener('pointerup', () => { dragging = null; });
  }

  // variables: Map name -> {value}; only finite vec3 values can be drawn.
  update(variables) {
    this.vectors = [];
    for (const [name, { value }] of variables) {
      if (!isVector3(value)) continue;
      const components = value.map(numeric);
      this.vectors.push({ name, components, drawable: components.every(Number.isFinite) });
    }
    if (!this.studentChose) {
      this.chosen = new Set(this.vectors.filter((vector) => usualNames.test(vector.name)).map((vector) => vector.name));
    }
    this.showChoices();
    this.draw();
  }

  showChoices() {
    this.choices.replaceChildren();
    if (this.vectors.length === 0) {
      this.choices.append(element('span', 'muted', 'No vec3 has a value yet.'));
      return;
    }
    this.vectors.forEach((vector, i) => {
      const label = element('label', 'vector-choice');
      const box = element('input');
      box.type = 'checkbox';
      box.checked = this.chosen.has(vector.name);
      box.dataset.name = vector.name;
      box.addEventListener('change', () => {
        this.studentChose = true;
        if (box.checked) this.chosen.add(vector.name); else this.chosen.delete(vector.name);
        this.draw();
      });
      const swatch = element('span', 'swatch');
      swatch.style.background = palette[i % palette.length];
      label.append(box, swatch, element('span', '', vector.drawable ? vector.name : `${vector.name} (not finite)`));
      this.choices.append(label);
    });
  }

  // View space as the shader holds it: x right, y up, z towards the viewer.
  project(x, y, z, scale) {
    const cosYaw = Math.cos(this.yaw), sinYaw = Math.sin(this.yaw);
    const cosPitch = Math.cos(this.pitch), sinPitch = Math.sin(this.pitch);
    const x1 = x * cosYaw + z * sinYaw;
    const z1 = -x * sinYaw + z * cosYaw;
    const y2 = y * cosPitch - z1 * sinPitch;
    const centre = { x: this.canvas.width / 2, y: this.canvas.height / 2 };
    return { x: centre.x + x1 * scale, y: centre.y - y2 * scale };
  }

  draw() {
    const context = this.canvas.getContext('2d');
    context.clearRect(0, 0, this.canvas.width, this.canvas.height);
    const shown = this.vectors.filter((vector) => vector.drawable && this.chosen.has(vector.name));
    const longest = Math.max(1e-30, ...shown.map((vector) => Math.hypot(...vector.components)));
    const scale = (Math.min(this.canvas.width, this.canvas.height) / 2 - 24) / (shown.length ? longest : 1);
    const origin = this.project(0, 0, 0, scale);
    const axisLength = shown.length ? longest : 1;
    [['x', [1, 0, 0], '#844'], ['y', [0, 1, 0], '#484'], ['z', [0, 0, 1], '#448']].forEach(([name, axis, colour]) => {
      const end = this.project(axis[0] * axisLength, axis[1] * axisLength, axis[2] * axisLength, scale);
      context.strokeStyle = colour;
      context.lineWidth = 1;
      context.setLineDash([3, 3]);
      context.beginPath();
      context.moveTo(origin.x, origin.y);
      context.lineTo(end.x, end.y);
      context.stroke();
      context.setLineDash([]);
      context.fillStyle = colour;
      context.fillText(name, end.x + 2, end.y - 2);
    });
    this.vectors.forEach((vector, i) => {
      if (!shown.includes(vector)) return;
      const [x, y, z] = vector.components;
      const end = this.project(x, y, z, scale);
      const colour = palette[i % palette.length];
      context.strokeStyle = colour;
      context.fillStyle = colour;
      context.lineWidth = 2;
      context.beginPath();
      context.moveTo(origin.x, origin.y);
      context.lineTo(end.x, end.y);
      context.stroke();
      const angle = Math.atan2(end.y - origin.y, end.x - origin.x);
      context.beginPath();
      context.moveTo(end.x, end.y);
      context.lineTo(end.x - 9 * Math.cos(angle - 0.4), end.y - 9 * Math.sin(angle - 0.4));
      context.lineTo(end.x - 9 * Math.cos(angle + 0.4), end.y - 9 * Math.sin(angle + 0.4));
      context.closePath();
      context.fill();
      context.fillText(`${vector.name} |${formatNumber(Math.hypot(x, y, z))}|`, end.x + 4, end.y + 12);
    });
  }
}
