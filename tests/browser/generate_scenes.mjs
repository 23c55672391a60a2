// Builds the browser cross-check's scenes with three.js r92 itself, in headless Chromium, and
// writes each as JSON.stringify(scene.toJSON()) to tests/data/browser/NAME.json, so the files are
// exactly what r92 writes. Run it again after changing a scene here, and commit the JSON files.
//
// Usage: node tests/browser/generate_scenes.mjs [OUTPUT_FOLDER]
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { withChromium } from './chromium.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const source = path.resolve(here, '..', '..');
const outputFolder = process.argv[2] || path.join(source, 'tests', 'data', 'browser');

// The lecture's task 2 shaders, as the sample page holds them.
function pageShader(page, id) {
  const text = fs.readFileSync(path.join(source, 'samples', page), 'utf8');
  const match = new RegExp(`<script type="x-shader/x-[a-z]+" id="${id.replace('.', '\\.')}">([\\s\\S]*?)</script>`).exec(text);
  if (!match) throw new Error(`${page} has no shader ${id}`);
  return match[1];
}

const shaders = {
  phongVertex: pageShader('w06_task2_phong.html', 'phong.vert'),
  phongFragment: pageShader('w06_task2_phong.html', 'phong_phong.frag'),
};

// Each builder runs in the page with THREE (r92) loaded and returns scene.toJSON().
const builders = {
  phong_torus_knot: ({ phongVertex, phongFragment }) => {
    const scene = new THREE.Scene();
    const camera = new THREE.PerspectiveCamera(45, 1, 1, 1000);
    camera.position.set(0, 0, 5);
    scene.add(camera);
    const light = new THREE.PointLight();
    light.position.set(5, 5, 5);
    scene.add(light);
    const material = new THREE.ShaderMaterial({
      vertexColors: THREE.VertexColors,
      vertexShader: phongVertex,
      fragmentShader: phongFragment,
      uniforms: { light_position: { type: 'v3', value: light.position } },
    });
    const knot = new THREE.Mesh(new THREE.TorusKnotGeometry(1, 0.3, 100, 20), material);
    // Frame 30 of the lecture's animation.
    knot.rotation.x = 0.3;
    knot.rotation.y = 0.3;
    scene.add(knot);
    return sceneJson(scene);
  },

  ortho_sphere_box: () => {
    const scene = new THREE.Scene();
    const camera = new THREE.OrthographicCamera(-2, 2, 2, -2, 1, 20);
    camera.position.set(0, 0, 10);
    scene.add(camera);
    const vertexShader = [
      'varying vec3 normal_vector;',
      'void main()',
      '{',
      '    normal_vector = normalMatrix * normal;',
      '    gl_Position = projectionMatrix * modelViewMatrix * vec4( position, 1.0 );',
      '}',
    ].join('\n');
    const fragmentShader = [
      'uniform vec3 surface_color;',
      'uniform vec3 light_direction;',
      'varying vec3 normal_vector;',
      'void main()',
      '{',
      '    vec3 N = normalize( normal_vector );',
      '    float diffuse = max( dot( N, normalize( light_direction ) ), 0.0 );',
      '    gl_FragColor = vec4( surface_color * ( 0.25 + 0.75 * diffuse ), 1.0 );',
      '}',
    ].join('\n');
    const shaded = (color) => new THREE.ShaderMaterial({
      vertexShader, fragmentShader,
      uniforms: {
        surface_color: { value: new THREE.Color(color) },
        light_direction: { value: new THREE.Vector3(1, 2, 3) },
      },
    });
    const sphere = new THREE.Mesh(new THREE.SphereGeometry(1, 32, 16), shaded(0xdd4422));
    sphere.position.set(-0.9, 0.3, 0);
    scene.add(sphere);
    const box = new THREE.Mesh(new THREE.BoxBufferGeometry(1.2, 1.2, 1.2), shaded(0x33aa55));
    box.position.set(1.0, -0.4, 0.5);
    box.rotation.set(0.5, 0.7, 0);
    scene.add(box);
    return sceneJson(scene);
  },

  struct_loop_discard: () => {
    const scene = new THREE.Scene();
    const camera = new THREE.PerspectiveCamera(45, 1, 1, 100);
    camera.position.set(0, 0, 5);
    scene.add(camera);
    const vertexShader = [
      'varying vec3 point_position;',
      'varying vec3 normal_vector;',
      'varying vec2 surface_uv;',
      'void main()',
      '{',
      '    vec4 view_position = modelViewMatrix * vec4( position, 1.0 );',
      '    point_position = view_position.xyz;',
      '    normal_vector = normalMatrix * normal;',
      '    surface_uv = uv;',
      '    gl_Position = projectionMatrix * view_position;',
      '}',
    ].join('\n');
    const fragmentShader = [
      'struct Surface',
      '{',
      '    vec3 color;',
      '    float ambient;',
      '    float shininess;',
      '};',
      'uniform Surface surface;',
      'uniform vec3 light_positions[ 3 ];',
      'uniform float light_strengths[ 3 ];',
      'varying vec3 point_position;',
      'varying vec3 normal_vector;',
      'varying vec2 surface_uv;',
      'void main()',
      '{',
      '    if ( fract( surface_uv.x * 6.0 ) < 0.25 ) discard;',
      '    vec3 N = normalize( normal_vector );',
      '    vec3 V = normalize( -point_position );',
      '    vec3 total = surface.ambient * surface.color;',
      '    for ( int i = 0; i < 3; ++i )',
      '    {',
      '        vec3 L = normalize( light_positions[ i ] - point_position );',
      '        float diffuse = max( dot( N, L ), 0.0 );',
      '        vec3 H = normalize( L + V );',
      '        float specular = diffuse > 0.0 ? pow( max( dot( N, H ), 0.0 ), surface.shininess ) : 0.0;',
      '        total += light_strengths[ i ] * ( diffuse * surface.color + vec3( specular ) );',
      '    }',
      '    gl_FragColor = vec4( total, 1.0 );',
      '}',
    ].join('\n');
    const material = new THREE.ShaderMaterial({
      vertexShader, fragmentShader,
      uniforms: {
        surface: { value: { color: new THREE.Color(0x4477cc), ambient: 0.15, shininess: 24 } },
        // r92 reloads arrays of vectors only as flat numbers (flatten() calls toArray otherwise).
        light_positions: { value: [4, 4, 3, -4, 1, 2, 0, -5, 1] },
        light_strengths: { value: [0.6, 0.3, 0.25] },
      },
    });
    const sphere = new THREE.Mesh(new THREE.SphereGeometry(1.4, 48, 24), material);
    sphere.rotation.set(0.4, 0.3, 0.2);
    scene.add(sphere);
    return sceneJson(scene);
  },

  double_side_facing: () => {
    const scene = new THREE.Scene();
    const camera = new THREE.PerspectiveCamera(45, 1, 1, 100);
    camera.position.set(0, 0, 6);
    scene.add(camera);
    const vertexShader = [
      'varying vec2 surface_uv;',
      'void main()',
      '{',
      '    surface_uv = uv;',
      '    gl_Position = projectionMatrix * modelViewMatrix * vec4( position, 1.0 );',
      '}',
    ].join('\n');
    const fragmentShader = [
      'varying vec2 surface_uv;',
      'void main()',
      '{',
      '    vec3 front = vec3( 1.0, 0.6, 0.1 );',
      '    vec3 back = vec3( 0.1, 0.4, 1.0 );',
      '    vec3 base = gl_FrontFacing ? front : back;',
      '    gl_FragColor = vec4( base * ( 0.4 + 0.6 * surface_uv.x * surface_uv.y ), 1.0 );',
      '}',
    ].join('\n');
    const material = new THREE.ShaderMaterial({ vertexShader, fragmentShader, side: THREE.DoubleSide });
    const geometry = new THREE.PlaneGeometry(1.4, 1.4, 2, 2);
    const facing = new THREE.Mesh(geometry, material);
    facing.position.set(-1.7, 0, 0);
    facing.rotation.y = 0.6;
    scene.add(facing);
    const turned = new THREE.Mesh(geometry, material);
    turned.rotation.y = Math.PI - 0.6;
    scene.add(turned);
    // A mirrored world matrix flips the winding of front faces (three.js sets frontFace CW).
    const mirrored = new THREE.Mesh(geometry, material);
    mirrored.position.set(1.7, 0, 0);
    mirrored.rotation.y = 0.6;
    mirrored.scale.set(-1, 1, 1);
    scene.add(mirrored);
    return sceneJson(scene);
  },

  near_plane_crossing: () => {
    const scene = new THREE.Scene();
    const camera = new THREE.PerspectiveCamera(60, 1, 1, 100);
    camera.position.set(0, 0, 3);
    scene.add(camera);
    const vertexShader = [
      'varying vec3 point_position;',
      'void main()',
      '{',
      '    vec4 view_position = modelViewMatrix * vec4( position, 1.0 );',
      '    point_position = view_position.xyz;',
      '    gl_Position = projectionMatrix * view_position;',
      '}',
    ].join('\n');
    const fragmentShader = [
      'varying vec3 point_position;',
      'void main()',
      '{',
      '    gl_FragColor = vec4( 0.5 + 0.5 * sin( point_position * 1.3 ), 1.0 );',
      '}',
    ].join('\n');
    const material = new THREE.ShaderMaterial({ vertexShader, fragmentShader });
    // The box's nearest corner lies between the near plane (z = 2) and the camera (z = 3).
    const box = new THREE.Mesh(new THREE.BoxBufferGeometry(2.5, 2.5, 2.5), material);
    box.position.set(0.2, 0, 0.6);
    box.rotation.set(0.6, 0.8, 0);
    scene.add(box);
    // The floor runs far behind the camera, so some of its vertices have w < 0.
    const floor = new THREE.Mesh(new THREE.PlaneGeometry(40, 40, 1, 1), material);
    floor.rotation.x = -Math.PI / 2;
    floor.position.y = -1.5;
    scene.add(floor);
    return sceneJson(scene);
  },

  raw_shader_buffer: () => {
    const scene = new THREE.Scene();
    const camera = new THREE.PerspectiveCamera(45, 1, 1, 100);
    camera.position.set(0, 0.5, 4);
    scene.add(camera);
    // An indexed wavy grid with attributes of its own names and sizes.
    const cells = 8;
    const positions = [], tints = [], weights = [], indices = [];
    for (let row = 0; row <= cells; ++row) {
      for (let column = 0; column <= cells; ++column) {
        const u = column / cells, v = row / cells;
        positions.push(3 * u - 1.5, 3 * v - 1.5, 0.4 * Math.sin(6 * u) * Math.cos(5 * v));
        tints.push(u, v, 1 - u);
        weights.push(0.5 + 0.5 * Math.cos(7 * u * v));
      }
    }
    for (let row = 0; row < cells; ++row) {
      for (let column = 0; column < cells; ++column) {
        const corner = row * (cells + 1) + column;
        indices.push(corner, corner + 1, corner + cells + 2, corner, corner + cells + 2, corner + cells + 1);
      }
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setIndex(indices);
    geometry.addAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
    geometry.addAttribute('tint', new THREE.Float32BufferAttribute(tints, 3));
    geometry.addAttribute('weight', new THREE.Float32BufferAttribute(weights, 1));
    const material = new THREE.RawShaderMaterial({
      vertexShader: [
        'precision highp float;',
        'uniform mat4 modelViewMatrix;',
        'uniform mat4 projectionMatrix;',
        'attribute vec3 position;',
        'attribute vec3 tint;',
        'attribute float weight;',
        'varying vec3 v_tint;',
        'varying float v_weight;',
        'void main()',
        '{',
        '    v_tint = tint;',
        '    v_weight = weight;',
        '    gl_Position = projectionMatrix * modelViewMatrix * vec4( position, 1.0 );',
        '}',
      ].join('\n'),
      fragmentShader: [
        'precision mediump float;',
        'uniform float brightness;',
        'varying vec3 v_tint;',
        'varying float v_weight;',
        'void main()',
        '{',
        '    gl_FragColor = vec4( brightness * v_tint * ( 0.3 + 0.7 * v_weight ), 1.0 );',
        '}',
      ].join('\n'),
      uniforms: { brightness: { value: 0.9 } },
    });
    const grid = new THREE.Mesh(geometry, material);
    grid.rotation.set(-0.7, 0.2, 0.1);
    scene.add(grid);
    return sceneJson(scene);
  },
};

// Runs in the page. toJSON writes each object's local matrix as it stands, and only rendering
// composes it from position, rotation and scale, so compose first as a page's render would.
function sceneJson(scene) {
  scene.updateMatrixWorld(true);
  return scene.toJSON();
}

// Numbered UUIDs keep the generated files the same from one run to the next.
function useNumberedUuids() {
  let next = 0;
  THREE.Math.generateUUID = () => {
    next += 1;
    const hex = next.toString(16).toUpperCase().padStart(12, '0');
    return `00000000-0000-4000-8000-${hex}`;
  };
}

await withChromium(60000, async (openPage) => {
  fs.mkdirSync(outputFolder, { recursive: true });
  const { page, problems } = await openPage();
  for (const [name, build] of Object.entries(builders)) {
    await page.evaluate(useNumberedUuids);
    await page.evaluate(`window.sceneJson = ${sceneJson.toString()}`);
    // JSON.stringify runs in the page, so r92's own toJSON methods (Color.toJSON among them) apply.
    const json = await page.evaluate(`JSON.stringify((${build.toString()})(${JSON.stringify(shaders)}))`);
    if (problems.length > 0) throw new Error(`${name}: ${problems.join('\n')}`);
    const file = path.join(outputFolder, `${name}.json`);
    fs.writeFileSync(file, json + '\n');
    process.stdout.write(`wrote ${file}\n`);
  }
});
