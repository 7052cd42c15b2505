// humdyn's report viewer: the scene embedded in the page (JSON in
// <script id="humdyn-scene">) drawn with WebGL2 and nothing else. The
// segment shapes are one unit-sphere (or unit-cube) mesh placed and scaled
// per shape, lit by one sun and a sky; the ground is a checker plane that
// fades into the sky, with the body's shadow projected on it; ground
// reactions are arrows (1 m per body weight) from their centres of
// pressure; the whole-body mass centre is a dark ball on its path (a tube),
// with a plumb line to the ground. What the body hides of the path and the
// ball shows through, faint.
//
// window.humdynViewer = { ready, frame(), frames(), time(), play(), pause(),
// seek(i), playing() } is there for tests and for the curious.
(function () {
  'use strict';

  const api = {
    ready: false,
    frame: () => 0,
    frames: () => 0,
    time: () => 0,
    playing: () => false,
    play() {},
    pause() {},
    seek() {},
  };
  window.humdynViewer = api;

  const $ = (id) => document.getElementById(id);
  const SKY = [0.875, 0.902, 0.933];
  const FOV = (35 * Math.PI) / 180;

  function fail(text) {
    const m = $('hd-message');
    if (m) {
      m.hidden = false;
      m.textContent = text;
    }
    console.warn('humdyn viewer: ' + text);
  }

  // ---------------------------------------------------------------- math
  const v3 = {
    add: (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]],
    sub: (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]],
    scale: (a, s) => [a[0] * s, a[1] * s, a[2] * s],
    dot: (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2],
    cross: (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]],
    len: (a) => Math.hypot(a[0], a[1], a[2]),
    norm: (a) => {
      const l = Math.hypot(a[0], a[1], a[2]);
      return l > 0 ? [a[0] / l, a[1] / l, a[2] / l] : [0, 0, 1];
    },
    lerp: (a, b, t) => [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t],
  };
  const finite3 = (a) => a && a[0] !== null && a[1] !== null && a[2] !== null &&
    isFinite(a[0]) && isFinite(a[1]) && isFinite(a[2]);

  // quaternion [w, x, y, z] → the columns of its rotation matrix
  function quatCols(q) {
    const [w, x, y, z] = q;
    return [
      [1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)],
      [2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)],
      [2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)],
    ];
  }
  // R · v for R given by columns
  const rotate = (c, v) => [
    c[0][0] * v[0] + c[1][0] * v[1] + c[2][0] * v[2],
    c[0][1] * v[0] + c[1][1] * v[1] + c[2][1] * v[2],
    c[0][2] * v[0] + c[1][2] * v[1] + c[2][2] * v[2],
  ];
  function nlerp(a, b, t) {
    const s = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0 ? -1 : 1;
    const q = [0, 1, 2, 3].map((i) => a[i] + (s * b[i] - a[i]) * t);
    const l = Math.hypot(q[0], q[1], q[2], q[3]) || 1;
    return q.map((x) => x / l);
  }
  // a 4×4 column-major matrix from three column vectors and a translation
  function mat(c0, c1, c2, t) {
    return new Float32Array([
      c0[0], c0[1], c0[2], 0, c1[0], c1[1], c1[2], 0, c2[0], c2[1], c2[2], 0, t[0], t[1], t[2], 1,
    ]);
  }
  // normal matrix (3×3, column-major) for columns c_i = R_i s_i: R_i / s_i
  function normalMat(c0, c1, c2) {
    const f = (c) => {
      const l2 = v3.dot(c, c) || 1;
      return v3.scale(c, 1 / l2);
    };
    const a = f(c0), b = f(c1), c = f(c2);
    return new Float32Array([a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]]);
  }
  function mul4(a, b) {
    const o = new Float32Array(16);
    for (let c = 0; c < 4; c++) {
      for (let r = 0; r < 4; r++) {
        let s = 0;
        for (let k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
        o[c * 4 + r] = s;
      }
    }
    return o;
  }
  function perspective(fovy, aspect, near, far) {
    const f = 1 / Math.tan(fovy / 2), nf = 1 / (near - far);
    return new Float32Array([f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1, 0, 0, 2 * far * near * nf, 0]);
  }
  function lookAt(eye, target, up) {
    const z = v3.norm(v3.sub(eye, target));
    const x = v3.norm(v3.cross(up, z));
    const y = v3.cross(z, x);
    return new Float32Array([
      x[0], y[0], z[0], 0, x[1], y[1], z[1], 0, x[2], y[2], z[2], 0,
      -v3.dot(x, eye), -v3.dot(y, eye), -v3.dot(z, eye), 1,
    ]);
  }
  // a unit vector orthogonal to n
  function orthogonal(n) {
    const a = Math.abs(n[0]) < 0.8 ? [1, 0, 0] : [0, 1, 0];
    return v3.norm(v3.cross(n, a));
  }
  // columns placing the unit +z segment from a to b with radius r
  function segment(a, b, r) {
    const d = v3.sub(b, a);
    const l = v3.len(d);
    const w = l > 0 ? v3.scale(d, 1 / l) : [0, 0, 1];
    const u = orthogonal(w);
    const v = v3.cross(w, u);
    const c0 = v3.scale(u, r), c1 = v3.scale(v, r), c2 = v3.scale(w, Math.max(l, 1e-9));
    return { m: mat(c0, c1, c2, a), n: normalMat(c0, c1, c2), len: l, dir: w };
  }

  // -------------------------------------------------------------- meshes
  function sphereMesh(lat, lon) {
    const p = [], n = [], idx = [];
    for (let i = 0; i <= lat; i++) {
      const th = (i / lat) * Math.PI;
      for (let j = 0; j <= lon; j++) {
        const ph = (j / lon) * 2 * Math.PI;
        const x = Math.sin(th) * Math.cos(ph), y = Math.sin(th) * Math.sin(ph), z = Math.cos(th);
        p.push(x, y, z);
        n.push(x, y, z);
      }
    }
    for (let i = 0; i < lat; i++) {
      for (let j = 0; j < lon; j++) {
        const a = i * (lon + 1) + j, b = a + lon + 1;
        idx.push(a, b, a + 1, a + 1, b, b + 1);
      }
    }
    return { p, n, idx };
  }
  function boxMesh() {
    const p = [], n = [], idx = [];
    const faces = [
      [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
      [[-1, 0, 0], [0, 0, 1], [0, 1, 0]],
      [[0, 1, 0], [0, 0, 1], [1, 0, 0]],
      [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
      [[0, 0, 1], [1, 0, 0], [0, 1, 0]],
      [[0, 0, -1], [0, 1, 0], [1, 0, 0]],
    ];
    for (const [f, u, v] of faces) {
      const base = p.length / 3;
      for (const [a, b] of [[-1, -1], [1, -1], [1, 1], [-1, 1]]) {
        p.push(f[0] + a * u[0] + b * v[0], f[1] + a * u[1] + b * v[1], f[2] + a * u[2] + b * v[2]);
        n.push(f[0], f[1], f[2]);
      }
      idx.push(base, base + 1, base + 2, base, base + 2, base + 3);
    }
    return { p, n, idx };
  }
  // along +z from 0 to 1, radius 1 (cylinder: r0 = r1 = 1; cone: r1 = 0)
  function tubeMesh(seg, r0, r1, caps) {
    const p = [], n = [], idx = [];
    const slope = r0 - r1;
    for (let j = 0; j <= seg; j++) {
      const a = (j / seg) * 2 * Math.PI, c = Math.cos(a), s = Math.sin(a);
      const nn = v3.norm([c, s, slope]);
      p.push(r0 * c, r0 * s, 0, r1 * c, r1 * s, 1);
      n.push(nn[0], nn[1], nn[2], nn[0], nn[1], nn[2]);
    }
    for (let j = 0; j < seg; j++) {
      const a = 2 * j;
      idx.push(a, a + 2, a + 1, a + 1, a + 2, a + 3);
    }
    if (caps) {
      const base = p.length / 3;
      p.push(0, 0, 0);
      n.push(0, 0, -1);
      for (let j = 0; j <= seg; j++) {
        const a = (j / seg) * 2 * Math.PI;
        p.push(r0 * Math.cos(a), r0 * Math.sin(a), 0);
        n.push(0, 0, -1);
      }
      for (let j = 0; j < seg; j++) idx.push(base, base + 2 + j, base + 1 + j);
    }
    return { p, n, idx };
  }
  // a tube of radius r along a polyline
  function pathMesh(points, r, seg) {
    const pts = [];
    for (const q of points) {
      if (!finite3(q)) continue;
      if (pts.length === 0 || v3.len(v3.sub(q, pts[pts.length - 1])) > 1e-4) pts.push(q);
    }
    if (pts.length < 2) return null;
    const p = [], n = [], idx = [];
    let u = null;
    for (let i = 0; i < pts.length; i++) {
      const t = v3.norm(v3.sub(pts[Math.min(i + 1, pts.length - 1)], pts[Math.max(i - 1, 0)]));
      // carry the ring's frame along the path (no twist)
      u = u ? v3.norm(v3.sub(u, v3.scale(t, v3.dot(u, t)))) : orthogonal(t);
      if (!isFinite(u[0]) || v3.len(u) < 0.5) u = orthogonal(t);
      const v = v3.cross(t, u);
      for (let j = 0; j < seg; j++) {
        const a = (j / seg) * 2 * Math.PI;
        const d = v3.add(v3.scale(u, Math.cos(a)), v3.scale(v, Math.sin(a)));
        const x = v3.add(pts[i], v3.scale(d, r));
        p.push(x[0], x[1], x[2]);
        n.push(d[0], d[1], d[2]);
      }
    }
    for (let i = 0; i + 1 < pts.length; i++) {
      for (let j = 0; j < seg; j++) {
        const a = i * seg + j, b = i * seg + ((j + 1) % seg);
        idx.push(a, b, a + seg, b, b + seg, a + seg);
      }
    }
    return { p, n, idx };
  }

  // ------------------------------------------------------------- shaders
  const LIT_VS = `#version 300 es
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
uniform mat4 uModel, uViewProj;
uniform mat3 uNormalMat;
out vec3 vN; out vec3 vW;
void main() {
  vec4 w = uModel * vec4(aPos, 1.0);
  vW = w.xyz;
  vN = uNormalMat * aNormal;
  gl_Position = uViewProj * w;
}`;
  const LIT_FS = `#version 300 es
precision highp float;
in vec3 vN; in vec3 vW;
uniform vec3 uColor, uLight, uUp, uEye;
uniform float uAlpha;
out vec4 o;
void main() {
  vec3 n = normalize(vN);
  vec3 v = normalize(uEye - vW);
  if (dot(n, v) < 0.0) n = -n;
  float sun = max(dot(n, uLight), 0.0);
  float sky = 0.5 + 0.5 * dot(n, uUp);
  vec3 ambient = mix(vec3(0.30, 0.29, 0.28), vec3(0.56, 0.60, 0.66), sky);
  vec3 h = normalize(uLight + v);
  float spec = pow(max(dot(n, h), 0.0), 48.0) * 0.22;
  float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0) * 0.12;
  vec3 c = uColor * (ambient + 0.72 * sun) + vec3(spec + rim);
  o = vec4(min(c, vec3(1.0)), uAlpha);
}`;
  const FLAT_VS = `#version 300 es
layout(location = 0) in vec3 aPos;
uniform mat4 uModel, uViewProj;
void main() { gl_Position = uViewProj * (uModel * vec4(aPos, 1.0)); }`;
  const FLAT_FS = `#version 300 es
precision highp float;
uniform vec4 uColor;
out vec4 o;
void main() { o = uColor; }`;
  const GROUND_VS = `#version 300 es
layout(location = 0) in vec3 aPos;
uniform mat4 uModel, uViewProj;
out vec3 vW;
void main() {
  vec4 w = uModel * vec4(aPos, 1.0);
  vW = w.xyz;
  gl_Position = uViewProj * w;
}`;
  const GROUND_FS = `#version 300 es
precision highp float;
in vec3 vW;
uniform vec3 uPoint, uE1, uE2, uCenter, uSky;
uniform float uRadius;
out vec4 o;
void main() {
  vec3 d = vW - uPoint;
  vec2 g = vec2(dot(d, uE1), dot(d, uE2));
  vec2 cell = floor(g / 0.5);
  float checker = mod(cell.x + cell.y, 2.0);
  vec3 c = mix(vec3(0.845, 0.855, 0.865), vec3(0.795, 0.805, 0.82), checker);
  vec2 f = abs(fract(g + 0.5) - 0.5) / max(fwidth(g), vec2(1e-6));
  float line = 1.0 - min(min(f.x, f.y), 1.0);
  c = mix(c, vec3(0.60, 0.62, 0.66), 0.55 * line);
  float r = length(vW - uCenter) / uRadius;
  c = mix(c, uSky, smoothstep(0.25, 0.9, r));
  o = vec4(c, 1.0);
}`;

  // ---------------------------------------------------------------- init
  let scene;
  try {
    scene = JSON.parse($('humdyn-scene').textContent);
  } catch (e) {
    fail('the scene data in this page cannot be read: ' + e.message);
    return;
  }
  const canvas = $('hd-canvas');
  const gl = canvas.getContext('webgl2', { antialias: true, stencil: true, preserveDrawingBuffer: true });
  if (!gl) {
    fail('This browser offers no WebGL2: the 3D view cannot be drawn (the figures below still show the run).');
    return;
  }

  function compile(vs, fs) {
    const prog = gl.createProgram();
    for (const [type, src] of [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fs]]) {
      const s = gl.createShader(type);
      gl.shaderSource(s, src);
      gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error('shader: ' + gl.getShaderInfoLog(s));
      gl.attachShader(prog, s);
    }
    gl.linkProgram(prog);
    if (!gl.getProgramParameter(prog, gl.LINK_STATUS)) throw new Error('program: ' + gl.getProgramInfoLog(prog));
    const u = {};
    const n = gl.getProgramParameter(prog, gl.ACTIVE_UNIFORMS);
    for (let i = 0; i < n; i++) {
      const name = gl.getActiveUniform(prog, i).name;
      u[name] = gl.getUniformLocation(prog, name);
    }
    return { prog, u };
  }
  function upload(mesh) {
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    const pb = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, pb);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(mesh.p), gl.STATIC_DRAW);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
    if (mesh.n) {
      const nb = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, nb);
      gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(mesh.n), gl.STATIC_DRAW);
      gl.enableVertexAttribArray(1);
      gl.vertexAttribPointer(1, 3, gl.FLOAT, false, 0, 0);
    }
    const ib = gl.createBuffer();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ib);
    const big = mesh.p.length / 3 > 65535;
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, big ? new Uint32Array(mesh.idx) : new Uint16Array(mesh.idx), gl.STATIC_DRAW);
    gl.bindVertexArray(null);
    return { vao, count: mesh.idx.length, type: big ? gl.UNSIGNED_INT : gl.UNSIGNED_SHORT };
  }

  let lit, flat, groundProg, meshes;
  try {
    lit = compile(LIT_VS, LIT_FS);
    flat = compile(FLAT_VS, FLAT_FS);
    groundProg = compile(GROUND_VS, GROUND_FS);
    meshes = {
      sphere: upload(sphereMesh(20, 32)),
      box: upload(boxMesh()),
      cylinder: upload(tubeMesh(20, 1, 1, true)),
      cone: upload(tubeMesh(20, 1, 0, true)),
      quad: upload({ p: [-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0], n: null, idx: [0, 1, 2, 0, 2, 3] }),
    };
  } catch (e) {
    fail('the 3D view cannot be set up: ' + e.message);
    return;
  }

  // ----------------------------------------------------------- the scene
  const times = scene.times;
  const nFrames = times.length;
  const bodies = scene.bodies;
  const up = v3.norm(scene.up || [0, 0, 1]);
  // the horizontal reference: the world x axis (where the human faces)
  // or y, flattened onto the ground
  let e1 = v3.sub([1, 0, 0], v3.scale(up, up[0]));
  if (v3.len(e1) < 0.3) e1 = v3.sub([0, 1, 0], v3.scale(up, up[1]));
  e1 = v3.norm(e1);
  const e2 = v3.cross(up, e1);
  const gN = v3.norm(scene.ground.normal);
  const gP = scene.ground.point;
  let g1 = v3.sub(e1, v3.scale(gN, v3.dot(e1, gN)));
  g1 = v3.len(g1) > 0.3 ? v3.norm(g1) : orthogonal(gN);
  const g2 = v3.cross(gN, g1);
  const weight = scene.total_mass * (v3.len(scene.gravity) || 9.81);
  const light = v3.norm(v3.add(v3.add(v3.scale(up, 1.0), v3.scale(e1, 0.35)), v3.scale(e2, -0.45)));
  const anyShapes = bodies.some((b) => b.shapes.length > 0);

  // the reach of each body about its origin (for the camera's fit)
  const reach = bodies.map((b) =>
    b.shapes.reduce((r, s) => {
      const e = geometryExtents(s.geometry);
      return Math.max(r, v3.len(s.position) + Math.max(e[0], e[1], e[2]));
    }, 0.03));
  function geometryExtents(g) {
    if (g.type === 'sphere') return [g.radius, g.radius, g.radius];
    if (g.type === 'box') return g.half_extents;
    return g.semi_axes;
  }
  // the bounds of the whole motion, and of one frame at most
  let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  let frameSize = 0;
  const frameHalf = [0, 0, 0];
  for (let k = 0; k < nFrames; k++) {
    let flo = [Infinity, Infinity, Infinity], fhi = [-Infinity, -Infinity, -Infinity];
    scene.frames[k].forEach((x, b) => {
      for (let i = 0; i < 3; i++) {
        flo[i] = Math.min(flo[i], x[i] - reach[b]);
        fhi[i] = Math.max(fhi[i], x[i] + reach[b]);
      }
    });
    for (let i = 0; i < 3; i++) {
      lo[i] = Math.min(lo[i], flo[i]);
      hi[i] = Math.max(hi[i], fhi[i]);
    }
    frameSize = Math.max(frameSize, v3.len(v3.sub(fhi, flo)));
    for (let i = 0; i < 3; i++) frameHalf[i] = Math.max(frameHalf[i], (fhi[i] - flo[i]) / 2);
  }
  if (!isFinite(frameSize) || frameSize <= 0) {
    lo = [-1, -1, -1];
    hi = [1, 1, 1];
    frameSize = 2;
    frameHalf.splice(0, 3, 1, 1, 1);
  }
  const centre = v3.scale(v3.add(lo, hi), 0.5);
  const span = v3.len(v3.sub(hi, lo));
  const horizontalTravel = (() => {
    const d = v3.sub(hi, lo);
    return Math.hypot(v3.dot(d, e1), v3.dot(d, e2)) - frameSize * 0.5;
  })();
  const GHOSTS = 6;
  const onGround = (p) => v3.sub(p, v3.scale(gN, v3.dot(v3.sub(p, gP), gN)));

  const comPath = upload(pathMesh(scene.com, Math.max(0.004, frameSize * 0.0035), 8) || { p: [0, 0, 0], n: [0, 0, 1], idx: [] });

  // ---------------------------------------------------------------- state
  const state = {
    t: times[0],
    playing: false,
    speed: 1,
    loop: true,
    forces: true,
    com: true,
    follow: horizontalTravel > 2.5,
    ghosts: false,
    az: (-55 * Math.PI) / 180,
    el: (14 * Math.PI) / 180,
    dist: 1,
    target: centre,
    pan: [0, 0, 0],
    dirty: true,
  };
  // the camera's axes for an azimuth and elevation: towards the eye, right, up
  function cameraAxes(az, el) {
    const z = v3.add(
      v3.scale(v3.add(v3.scale(e1, Math.cos(az)), v3.scale(e2, Math.sin(az))), Math.cos(el)),
      v3.scale(up, Math.sin(el)),
    );
    const x = v3.norm(v3.cross(up, z));
    return { x, y: v3.cross(z, x), z };
  }
  // the distance at which the box [lo, hi] (seen from its centre or, when
  // following, one frame's worth around the target) fills the view
  function fitDistance() {
    resize();
    const { x, y, z } = cameraAxes(state.az, state.el);
    const ty = Math.tan(FOV / 2) * 0.92, tx = ty * (canvas.width / canvas.height);
    const half = state.follow ? frameHalf : v3.scale(v3.sub(hi, lo), 0.5);
    let d = 0.5;
    for (const sx of [-1, 1]) for (const sy of [-1, 1]) for (const sz of [-1, 1]) {
      const c = [sx * half[0], sy * half[1], sz * half[2]];
      const cz = v3.dot(c, z);
      d = Math.max(d, cz + Math.abs(v3.dot(c, y)) / ty, cz + Math.abs(v3.dot(c, x)) / tx);
    }
    return d;
  }
  function resetView() {
    state.az = (-42 * Math.PI) / 180;
    state.el = (10 * Math.PI) / 180;
    state.pan = [0, 0, 0];
    state.dist = fitDistance();
    state.dirty = true;
  }
  resetView();

  function frameAt(t) {
    let a = 0, b = nFrames - 1;
    if (t <= times[0]) return 0;
    if (t >= times[b]) return b;
    while (b - a > 1) {
      const m = (a + b) >> 1;
      if (times[m] <= t) a = m;
      else b = m;
    }
    return a;
  }
  // every body's placement at time t (interpolated between frames)
  function placements(t) {
    const k = frameAt(t);
    const k1 = Math.min(k + 1, nFrames - 1);
    const s = k1 > k ? Math.min(Math.max((t - times[k]) / (times[k1] - times[k]), 0), 1) : 0;
    const A = scene.frames[k], B = scene.frames[k1];
    return {
      k, s, k1,
      bodies: A.map((a, b) => {
        const bb = B[b];
        return { p: v3.lerp(a, bb, s), q: nlerp([a[3], a[4], a[5], a[6]], [bb[3], bb[4], bb[5], bb[6]], s) };
      }),
      com: finite3(scene.com[k]) && finite3(scene.com[k1]) ? v3.lerp(scene.com[k], scene.com[k1], s) : null,
    };
  }

  // --------------------------------------------------------------- drawing
  let viewProj, eye;
  function setLit(color, alpha) {
    gl.uniform3fv(lit.u.uColor, color);
    gl.uniform1f(lit.u.uAlpha, alpha);
  }
  function drawLit(mesh, m, n) {
    gl.uniformMatrix4fv(lit.u.uModel, false, m);
    gl.uniformMatrix3fv(lit.u.uNormalMat, false, n);
    gl.bindVertexArray(mesh.vao);
    gl.drawElements(gl.TRIANGLES, mesh.count, mesh.type, 0);
  }
  function drawFlat(mesh, m) {
    gl.uniformMatrix4fv(flat.u.uModel, false, m);
    gl.bindVertexArray(mesh.vao);
    gl.drawElements(gl.TRIANGLES, mesh.count, mesh.type, 0);
  }
  // projection onto the ground along the light (a little above it)
  const shadowMatrix = (() => {
    const d = v3.dot(gN, gP) + 0.002;
    const nl = v3.dot(gN, light);
    const m = new Float32Array(16);
    for (let c = 0; c < 3; c++) for (let r = 0; r < 3; r++) m[c * 4 + r] = (c === r ? 1 : 0) - (light[r] * gN[c]) / nl;
    for (let r = 0; r < 3; r++) m[12 + r] = (light[r] * d) / nl;
    m[15] = 1;
    return m;
  })();

  // the shapes of every body at one instant: [mesh, model, normal, colour]
  function shapeDraws(pl) {
    const out = [];
    bodies.forEach((body, b) => {
      const { p, q } = pl.bodies[b];
      const R = quatCols(q);
      if (body.shapes.length === 0) {
        const r = frameSize * 0.018;
        out.push([meshes.sphere, mat([r, 0, 0], [0, r, 0], [0, 0, r], p), normalMat([r, 0, 0], [0, r, 0], [0, 0, r]), body.color]);
        if (body.parent !== null && body.parent !== undefined && !anyShapes) {
          const sg = segment(pl.bodies[body.parent].p, p, frameSize * 0.009);
          if (sg.len > 1e-6) out.push([meshes.cylinder, sg.m, sg.n, body.color]);
        }
        return;
      }
      for (const s of body.shapes) {
        const S = quatCols(s.rotation);
        const e = geometryExtents(s.geometry);
        const cols = [0, 1, 2].map((i) => v3.scale(rotate(R, S[i]), e[i]));
        const t = v3.add(p, rotate(R, s.position));
        out.push([s.geometry.type === 'box' ? meshes.box : meshes.sphere, mat(cols[0], cols[1], cols[2], t), normalMat(cols[0], cols[1], cols[2]), body.color]);
      }
    });
    return out;
  }
  // arrows of the forces at frame k: [cylinder, cone] draws
  function arrowDraws(pl) {
    const out = [];
    for (const f of scene.forces || []) {
      const a = f.point[pl.k], b = f.point[pl.k1], fa = f.force[pl.k], fb = f.force[pl.k1];
      let p, F;
      if (finite3(a) && finite3(b) && finite3(fa) && finite3(fb)) {
        p = v3.lerp(a, b, pl.s);
        F = v3.lerp(fa, fb, pl.s);
      } else if (finite3(a) && finite3(fa)) {
        p = a;
        F = fa;
      } else continue;
      const len = v3.len(F) / weight; // 1 m per body weight
      if (len < 0.005) continue;
      const head = Math.min(0.08, len * 0.45);
      const dir = v3.scale(F, 1 / v3.len(F));
      const tip = v3.add(p, v3.scale(dir, len));
      const neck = v3.sub(tip, v3.scale(dir, head));
      const shaft = segment(p, neck, 0.011);
      const cone = segment(neck, tip, 0.028);
      if (shaft.len > 1e-6) out.push([meshes.cylinder, shaft.m, shaft.n]);
      out.push([meshes.cone, cone.m, cone.n]);
    }
    return out;
  }

  const ARROW = [0.10, 0.62, 0.42];
  const PATH = [0.42, 0.22, 0.62];
  const BALL = [0.13, 0.13, 0.15];

  function resize() {
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    const w = Math.max(1, Math.round(canvas.clientWidth * dpr));
    const h = Math.max(1, Math.round(canvas.clientHeight * dpr));
    if (canvas.width !== w || canvas.height !== h) {
      canvas.width = w;
      canvas.height = h;
      state.dirty = true;
    }
  }

  function render() {
    resize();
    const pl = placements(state.t);
    if (state.follow && pl.com) {
      // follow the mass centre along the ground, keep the height
      const c = pl.com;
      const h = v3.dot(v3.sub(centre, c), up);
      state.target = v3.add(c, v3.scale(up, h));
    } else {
      state.target = centre;
    }
    const target = v3.add(state.target, state.pan);
    eye = v3.add(target, v3.scale(cameraAxes(state.az, state.el).z, state.dist));
    const aspect = canvas.width / canvas.height;
    const reachAll = span + state.dist;
    viewProj = mul4(perspective(FOV, aspect, Math.max(0.01, state.dist * 0.02), reachAll * 8 + 50), lookAt(eye, target, up));

    gl.viewport(0, 0, canvas.width, canvas.height);
    gl.clearColor(SKY[0], SKY[1], SKY[2], 1);
    gl.clearStencil(0);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LEQUAL);
    gl.disable(gl.BLEND);
    gl.enable(gl.CULL_FACE);
    gl.cullFace(gl.BACK);
    gl.frontFace(gl.CCW);

    // the ground, centred under what is looked at
    const gc = onGround(target);
    const radius = Math.max(6, state.dist * 3, span * 2);
    gl.useProgram(groundProg.prog);
    gl.uniformMatrix4fv(groundProg.u.uViewProj, false, viewProj);
    gl.uniformMatrix4fv(groundProg.u.uModel, false, mat(v3.scale(g1, radius), v3.scale(g2, radius), gN, gc));
    gl.uniform3fv(groundProg.u.uPoint, gP);
    gl.uniform3fv(groundProg.u.uE1, g1);
    gl.uniform3fv(groundProg.u.uE2, g2);
    gl.uniform3fv(groundProg.u.uCenter, gc);
    gl.uniform3fv(groundProg.u.uSky, SKY);
    gl.uniform1f(groundProg.u.uRadius, radius);
    gl.disable(gl.CULL_FACE);
    gl.bindVertexArray(meshes.quad.vao);
    gl.drawElements(gl.TRIANGLES, meshes.quad.count, meshes.quad.type, 0);

    const shapes = shapeDraws(pl);
    // the shadow: every shape flattened onto the ground, each pixel once
    const above = v3.dot(v3.sub(eye, gP), gN) > 0;
    if (above) {
      gl.useProgram(flat.prog);
      gl.uniformMatrix4fv(flat.u.uViewProj, false, viewProj);
      gl.uniform4fv(flat.u.uColor, [0.16, 0.18, 0.24, 0.3]);
      gl.enable(gl.BLEND);
      gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
      gl.depthMask(false);
      gl.enable(gl.STENCIL_TEST);
      gl.stencilFunc(gl.EQUAL, 0, 0xff);
      gl.stencilOp(gl.KEEP, gl.KEEP, gl.INCR);
      for (const [mesh, m] of shapes) drawFlat(mesh, mul4(shadowMatrix, m));
      gl.disable(gl.STENCIL_TEST);
      gl.depthMask(true);
      gl.disable(gl.BLEND);
    }

    // the bodies
    gl.enable(gl.CULL_FACE);
    gl.useProgram(lit.prog);
    gl.uniformMatrix4fv(lit.u.uViewProj, false, viewProj);
    gl.uniform3fv(lit.u.uLight, light);
    gl.uniform3fv(lit.u.uUp, up);
    gl.uniform3fv(lit.u.uEye, eye);
    for (const [mesh, m, n, color] of shapes) {
      setLit(color, 1);
      drawLit(mesh, m, n);
    }
    // snapshots of the whole motion, pale, as on a stroboscopic photograph
    if (state.ghosts && nFrames > 1) {
      const t0 = times[0], t1 = times[nFrames - 1];
      for (let g = 0; g < GHOSTS; g++) {
        const tg = t0 + ((t1 - t0) * g) / (GHOSTS - 1);
        if (Math.abs(tg - state.t) < (t1 - t0) / (3 * GHOSTS)) continue;
        for (const [mesh, m, n, color] of shapeDraws(placements(tg))) {
          setLit(v3.lerp(color, SKY, 0.6), 1);
          drawLit(mesh, m, n);
        }
      }
    }
    // the forces, the mass centre, its path and its plumb line; then what
    // the body hides of them, faint
    const ball = pl.com ? frameSize * 0.016 : 0;
    const comDraws = [];
    if (state.forces) for (const [mesh, m, n] of arrowDraws(pl)) comDraws.push([mesh, m, n, ARROW, 0.55]);
    if (state.com && comPath.count > 0) comDraws.push([comPath, mat([1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]), normalMat([1, 0, 0], [0, 1, 0], [0, 0, 1]), PATH]);
    if (pl.com) {
      const c = pl.com;
      comDraws.push([meshes.sphere, mat([ball, 0, 0], [0, ball, 0], [0, 0, ball], c), normalMat([ball, 0, 0], [0, ball, 0], [0, 0, ball]), BALL, 0.7]);
      const foot = v3.sub(c, v3.scale(gN, v3.dot(v3.sub(c, gP), gN)));
      const plumb = segment(foot, c, frameSize * 0.0022);
      if (plumb.len > 1e-4) comDraws.push([meshes.cylinder, plumb.m, plumb.n, BALL]);
    }
    for (const [mesh, m, n, color] of comDraws) {
      setLit(color, 1);
      drawLit(mesh, m, n);
    }
    gl.enable(gl.BLEND);
    gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
    gl.depthMask(false);
    gl.depthFunc(gl.GREATER);
    for (const [mesh, m, n, color, faint] of comDraws) {
      setLit(color, faint || 0.38);
      drawLit(mesh, m, n);
    }
    gl.depthFunc(gl.LEQUAL);
    gl.depthMask(true);
    gl.disable(gl.BLEND);
    gl.bindVertexArray(null);

    ui.scrub.value = String(pl.k);
    ui.time.textContent = 't = ' + state.t.toFixed(3) + ' s / ' + times[nFrames - 1].toFixed(3) + ' s · frame ' + (pl.k + 1) + ' / ' + nFrames;
    state.frame = pl.k;
    state.dirty = false;
  }

  // ------------------------------------------------------------- controls
  const ui = {
    play: $('hd-play'),
    scrub: $('hd-scrub'),
    time: $('hd-time'),
    speed: $('hd-speed'),
    loop: $('hd-loop'),
    forces: $('hd-forces'),
    com: $('hd-com'),
    follow: $('hd-follow'),
    ghosts: $('hd-ghosts'),
    reset: $('hd-reset'),
  };
  ui.scrub.max = String(nFrames - 1);
  ui.follow.checked = state.follow;
  ui.ghosts.checked = state.ghosts;
  if (!(scene.forces && scene.forces.length)) ui.forces.parentElement.hidden = true;

  function setPlaying(p) {
    if (p && state.t >= times[nFrames - 1]) state.t = times[0];
    state.playing = p && nFrames > 1;
    ui.play.textContent = state.playing ? '❚❚ Pause' : '▶ Play';
    last = null;
    state.dirty = true;
  }
  function seek(k) {
    state.t = times[Math.max(0, Math.min(nFrames - 1, k | 0))];
    state.dirty = true;
  }
  ui.play.addEventListener('click', () => setPlaying(!state.playing));
  ui.scrub.addEventListener('input', () => {
    setPlaying(false);
    seek(Number(ui.scrub.value));
  });
  ui.speed.addEventListener('change', () => {
    state.speed = Number(ui.speed.value) || 1;
  });
  ui.loop.addEventListener('change', () => (state.loop = ui.loop.checked));
  ui.forces.addEventListener('change', () => {
    state.forces = ui.forces.checked;
    state.dirty = true;
  });
  ui.com.addEventListener('change', () => {
    state.com = ui.com.checked;
    state.dirty = true;
  });
  ui.ghosts.addEventListener('change', () => {
    state.ghosts = ui.ghosts.checked;
    state.dirty = true;
  });
  ui.follow.addEventListener('change', () => {
    state.follow = ui.follow.checked;
    resetView();
  });
  ui.reset.addEventListener('click', resetView);
  canvas.addEventListener('dblclick', resetView);
  document.addEventListener('keydown', (e) => {
    const tag = (e.target && e.target.tagName) || '';
    if (tag === 'INPUT' || tag === 'SELECT' || tag === 'TEXTAREA' || tag === 'BUTTON') return;
    if (e.code === 'Space') {
      e.preventDefault();
      setPlaying(!state.playing);
    } else if (e.code === 'ArrowRight' || e.code === 'ArrowLeft') {
      setPlaying(false);
      seek(frameAt(state.t) + (e.code === 'ArrowRight' ? 1 : -1));
    }
  });

  // orbit (drag), pan (shift- or right-drag), zoom (wheel, pinch)
  const pointers = new Map();
  let pinch = null;
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    canvas.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 });
    if (pointers.size === 2) {
      const [a, b] = [...pointers.values()];
      pinch = { d: Math.hypot(a.x - b.x, a.y - b.y), dist: state.dist };
    }
  });
  canvas.addEventListener('pointermove', (e) => {
    const p = pointers.get(e.pointerId);
    if (!p) return;
    const dx = e.clientX - p.x, dy = e.clientY - p.y;
    p.x = e.clientX;
    p.y = e.clientY;
    if (pointers.size === 2 && pinch) {
      const [a, b] = [...pointers.values()];
      const d = Math.hypot(a.x - b.x, a.y - b.y);
      if (d > 0) state.dist = Math.max(0.2, (pinch.dist * pinch.d) / d);
    } else if (p.pan) {
      const k = (state.dist * 0.9) / Math.max(canvas.clientHeight, 1);
      const right = v3.norm(v3.cross(v3.sub(eye, v3.add(state.target, state.pan)), up));
      const camUp = v3.norm(v3.cross(right, v3.sub(v3.add(state.target, state.pan), eye)));
      state.pan = v3.add(state.pan, v3.add(v3.scale(right, dx * k), v3.scale(camUp, dy * k)));
    } else {
      state.az -= dx * 0.008;
      state.el = Math.max(-0.15, Math.min(1.5, state.el + dy * 0.006));
    }
    state.dirty = true;
  });
  const release = (e) => {
    pointers.delete(e.pointerId);
    if (pointers.size < 2) pinch = null;
  };
  canvas.addEventListener('pointerup', release);
  canvas.addEventListener('pointercancel', release);
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    const dy = e.deltaMode === 1 ? e.deltaY * 16 : e.deltaY;
    state.dist = Math.max(0.2, state.dist * Math.exp(dy * 0.0012));
    state.dirty = true;
  }, { passive: false });
  window.addEventListener('resize', () => (state.dirty = true));

  // the legend
  (function legend() {
    const sw = (c) => '<span class="sw" style="background:rgb(' + c.map((x) => Math.round(x * 255)).join(',') + ')"></span>';
    const parts = [];
    const side = (re) => {
      const seen = new Set();
      return bodies.filter((b) => re.test(b.name)).map((b) => b.color).filter((c) => {
        const k = c.join(',');
        return !seen.has(k) && seen.add(k);
      }).filter((_, i) => i % 2 === 0).slice(0, 3).map(sw).join('');
    };
    const r = side(/(_r|right)$/i), l = side(/(_l|left)$/i);
    if (r) parts.push(r + 'right side');
    if (l) parts.push(l + 'left side');
    if (scene.forces && scene.forces.length) {
      parts.push(sw(ARROW) + 'ground reaction, 1 m = body weight (' + weight.toFixed(0) + ' N)');
    }
    parts.push(sw(PATH) + 'mass-centre path, ' + sw(BALL) + 'mass centre');
    const el = $('hd-legend');
    if (el) {
      el.textContent = '';
      el.insertAdjacentHTML('beforeend', parts.join('<br>'));
    }
  })();

  // ------------------------------------------------------------- the loop
  let last = null;
  function tick(now) {
    if (state.playing) {
      if (last !== null) {
        state.t += (Math.min(now - last, 250) / 1000) * state.speed;
        const end = times[nFrames - 1];
        if (state.t > end) {
          if (state.loop) state.t = times[0] + ((state.t - times[0]) % Math.max(end - times[0], 1e-9));
          else {
            state.t = end;
            setPlaying(false);
          }
        }
      }
      last = now;
      state.dirty = true;
    }
    if (state.dirty) render();
    requestAnimationFrame(tick);
  }

  try {
    render();
  } catch (e) {
    fail('the 3D view failed to draw: ' + e.message);
    return;
  }
  api.frame = () => state.frame;
  api.frames = () => nFrames;
  api.time = () => state.t;
  api.playing = () => state.playing;
  api.play = () => setPlaying(true);
  api.pause = () => setPlaying(false);
  api.seek = (k) => {
    seek(k);
    render();
  };
  api.render = () => render();
  api.ready = true;
  requestAnimationFrame(tick);
  setPlaying(true);
})();
