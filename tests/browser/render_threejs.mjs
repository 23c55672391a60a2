// Renders three.js Object Format 4 scenes with three.js r92 in headless Chromium (WebGL 1 on
// SwiftShader) and writes each frame as a PNG, the way the lecture's page draws it.
//
// Usage: node render_threejs.mjs --size WIDTHxHEIGHT SCENE.json OUT.png [SCENE.json OUT.png ...]
// Exit codes: 0 all written, 1 a scene failed (message on stderr), 2 bad usage, 3 out of time.
import fs from 'node:fs';
import zlib from 'node:zlib';
import { withChromium } from './chromium.mjs';

const timeLimitMs = 60000;

function usage(message) {
  process.stderr.write(`render_threejs: ${message}\n` +
    'usage: node render_threejs.mjs --size WIDTHxHEIGHT SCENE.json OUT.png [SCENE.json OUT.png ...]\n');
  process.exit(2);
}

function parseArguments(argv) {
  let width = 500, height = 500;
  const files = [];
  for (let i = 0; i < argv.length; ++i) {
    if (argv[i] === '--size') {
      const match = /^(\d+)x(\d+)$/.exec(argv[++i] || '');
      if (!match) usage('--size wants WIDTHxHEIGHT');
      width = Number(match[1]);
      height = Number(match[2]);
      if (width < 1 || height < 1 || width > 4096 || height > 4096) usage('--size out of range 1..4096');
    } else {
      files.push(argv[i]);
    }
  }
  if (files.length === 0 || files.length % 2 !== 0) usage('give SCENE.json OUT.png pairs');
  const jobs = [];
  for (let i = 0; i < files.length; i += 2) jobs.push({ scene: files[i], output: files[i + 1] });
  return { width, height, jobs };
}

const crcTable = (() => {
  const table = new Uint32Array(256);
  for (let n = 0; n < 256; ++n) {
    let c = n;
    for (let k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    table[n] = c >>> 0;
  }
  return table;
})();

function crc32(bytes) {
  let c = 0xffffffff;
  for (const byte of bytes) c = crcTable[(c ^ byte) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

function pngChunk(type, data) {
  const typeAndData = Buffer.concat([Buffer.from(type, 'ascii'), data]);
  const length = Buffer.alloc(4);
  length.writeUInt32BE(data.length);
  const crc = Buffer.alloc(4);
  crc.writeUInt32BE(crc32(typeAndData));
  return Buffer.concat([length, typeAndData, crc]);
}

// rgba is top row first, 8-bit RGBA.
function encodePng(width, height, rgba) {
  const header = Buffer.alloc(13);
  header.writeUInt32BE(width, 0);
  header.writeUInt32BE(height, 4);
  header[8] = 8;  // bit depth
  header[9] = 6;  // colour type RGBA
  const rows = Buffer.alloc((width * 4 + 1) * height);
  for (let y = 0; y < height; ++y) {
    rows[y * (width * 4 + 1)] = 0;  // filter: none
    rgba.copy(rows, y * (width * 4 + 1) + 1, y * width * 4, (y + 1) * width * 4);
  }
  return Buffer.concat([
    Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
    pngChunk('IHDR', header), pngChunk('IDAT', zlib.deflateSync(rows)), pngChunk('IEND', Buffer.alloc(0)),
  ]);
}

// Runs inside the page: what the lecture's page does, with the scene from the JSON file.
function drawInPage({ sceneJson, width, height }) {
  const scene = new THREE.ObjectLoader().parse(sceneJson);
  // r92 writes a THREE.Color uniform as a bare number (Color.toJSON is getHex) but its
  // MaterialLoader hands the number back as it is, and uniform3fv then throws. Give such numbers
  // back the r, g, b a Color had; they still read as the number where the shader wants a float or int.
  const reviveColor = (value) => {
    if (typeof value !== 'number') return value;
    const revived = new Number(value);
    const color = new THREE.Color(value);
    Object.assign(revived, { r: color.r, g: color.g, b: color.b });
    return revived;
  };
  scene.traverse((object) => {
    const materials = Array.isArray(object.material) ? object.material : object.material ? [object.material] : [];
    for (const material of materials) {
      for (const uniform of Object.values(material.uniforms || {})) {
        if (uniform === null || typeof uniform !== 'object') continue;
        uniform.value = reviveColor(uniform.value);
        // A struct's members are a plain object too, unlike a vector ({x, ...}), colour or matrix.
        const members = uniform.value;
        const isStruct = members !== null && typeof members === 'object' && !Array.isArray(members) &&
          !(members instanceof Number) && !['x', 'r', 'elements'].some((key) => key in members);
        if (isStruct) {
          for (const name of Object.keys(members)) members[name] = reviveColor(members[name]);
        }
      }
    }
  });
  let camera = null;
  scene.traverse((object) => { if (camera === null && object.isCamera) camera = object; });
  if (camera === null) throw new Error('the scene has no camera');
  const renderer = new THREE.WebGLRenderer({ preserveDrawingBuffer: true, antialias: false });
  renderer.setPixelRatio(1);
  renderer.setSize(width, height);
  renderer.setClearColor(0x000000, 1);
  document.body.appendChild(renderer.domElement);
  const gl = renderer.getContext();
  const debugInfo = gl.getExtension('WEBGL_debug_renderer_info');
  const rendererName = debugInfo ? gl.getParameter(debugInfo.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
  const pixels = new Uint8Array(width * height * 4);
  try {
    renderer.render(scene, camera);
    gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    const glError = gl.getError();
    if (glError !== gl.NO_ERROR) throw new Error(`WebGL error 0x${glError.toString(16)} after drawing`);
  } finally {
    renderer.dispose();
    renderer.forceContextLoss();
    renderer.domElement.remove();
  }
  // GL rows run bottom to top; the PNG wants top to bottom.
  const flipped = new Uint8Array(pixels.length);
  const stride = width * 4;
  for (let y = 0; y < height; ++y) flipped.set(pixels.subarray((height - 1 - y) * stride, (height - y) * stride), y * stride);
  let text = '';
  for (let i = 0; i < flipped.length; i += 0x8000) text += String.fromCharCode.apply(null, flipped.subarray(i, i + 0x8000));
  return { pixels: btoa(text), renderer: rendererName };
}

async function renderJob(session, job, width, height) {
  let sceneJson;
  try {
    sceneJson = JSON.parse(fs.readFileSync(job.scene, 'utf8'));
  } catch (error) {
    throw new Error(`${job.scene}: ${error.message}`);
  }
  session.problems.length = 0;
  let result = null, failure = null;
  try {
    result = await session.page.evaluate(drawInPage, { sceneJson, width, height });
  } catch (error) {
    failure = error.message.split('\n').slice(0, 4).join('\n');
  }
  // three.js's own complaint names the cause; a failed draw that follows only shows the effect.
  const reasons = [...session.problems.map((text) => text.split('\n').slice(0, 4).join('\n')), ...(failure ? [failure] : [])];
  if (reasons.length > 0) throw new Error(`${job.scene}: ${reasons.join('\n')}`);
  fs.writeFileSync(job.output, encodePng(width, height, Buffer.from(result.pixels, 'base64')));
  return result;
}

async function main() {
  const { width, height, jobs } = parseArguments(process.argv.slice(2));
  let failed = false;
  await withChromium(timeLimitMs, async (openPage) => {
    // One page serves every scene: loading three.js costs seconds, and each scene gets its own
    // renderer and WebGL context, released before the next.
    const session = await openPage();
    for (const job of jobs) {
      try {
        const started = Date.now();
        const result = await renderJob(session, job, width, height);
        process.stdout.write(`wrote ${job.output} (${width}x${height}, ${Date.now() - started} ms, ${result.renderer})\n`);
      } catch (error) {
        failed = true;
        process.stderr.write(`render_threejs: ${error.message}\n`);
      }
    }
  });
  process.exit(failed ? 1 : 0);
}

main().catch((error) => {
  process.stderr.write(`render_threejs: ${error.message.split('\n')[0]}\n`);
  process.exit(1);
});
