// Values as `glint trace` prints them: numbers as C's %.6g, vectors as
// (x, y, z), matrices as [(column 0), (column 1), …], so that the page and
// the terminal show the same digits. NaN and the infinities arrive as the
// strings trace JSON spells them; null is a value not yet assigned.

function trimZeros(text) {
  if (!text.includes('.')) return text;
  return text.replace(/0+$/, '').replace(/\.$/, '');
}

// C's printf("%.6g"): six significant digits, exponent form outside 1e-4 .. 1e6.
export function formatNumber(value) {
  if (value === null || value === undefined) return '<unassigned>';
  if (typeof value === 'boolean') return value ? 'true' : 'false';
  if (typeof value === 'string') return value;
  if (value === 0) return Object.is(value, -0) ? '-0' : '0';
  const [mantissa, exponentText] = value.toExponential(5).split('e');
  const exponent = Number(exponentText);
  if (exponent < -4 || exponent >= 6) {
    const digits = String(Math.abs(exponent)).padStart(2, '0');
    return `${trimZeros(mantissa)}e${exponent < 0 ? '-' : '+'}${digits}`;
  }
  return trimZeros(value.toFixed(5 - exponent));
}

// A trace VALUE's value: number, bool, string (NaN, Infinity), null, vector or matrix.
export function formatValue(value) {
  if (value === null || value === undefined) return 'not yet assigned';
  if (!Array.isArray(value)) return formatNumber(value);
  if (value.length > 0 && Array.isArray(value[0])) {
    return `[${value.map((column) => `(${column.map(formatNumber).join(', ')})`).join(', ')}]`;
  }
  return `(${value.map(formatNumber).join(', ')})`;
}

// A component as a JavaScript number: "NaN", "Infinity" and "-Infinity" read back as Number() reads them.
export function numeric(value) {
  if (typeof value === 'number') return value;
  if (typeof value === 'string') return Number(value);
  return NaN;
}

// Whether a value is a vec3 of numbers (something to draw as an arrow).
export function isVector3(value) {
  return Array.isArray(value) && value.length === 3 && value.every((component) => !Array.isArray(component));
}

// A colour swatch's CSS for RGBA components in 0..1.
export function cssColor(rgba) {
  const channel = (component) => {
    const number = numeric(component);
    return Number.isFinite(number) ? Math.round(Math.min(1, Math.max(0, number)) * 255) : 0;
  };
  const alpha = rgba.length > 3 ? Math.min(1, Math.max(0, numeric(rgba[3]) || 0)) : 1;
  return `rgba(${channel(rgba[0])}, ${channel(rgba[1])}, ${channel(rgba[2])}, ${alpha})`;
}

// Makes an element with a class and text, the page's one way of building DOM.
export function element(tag, className, text) {
  const made = document.createElement(tag);
  if (className) made.className = className;
  if (text !== undefined) made.textContent = text;
  return made;
}
