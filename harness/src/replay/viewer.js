// slung replay viewer: a small WebGL (1.0) renderer of the scene and frames embedded in
// this page by `slung replay` (harness/src/replay/). No library, no network. The world
// is drawn in the thesis frame itself (e1 north, e2 east, e3 down), with the camera's up
// vector -e3, so that down is down on the screen. Documented in docs/replay.md.
(function () {
  'use strict';

  var errors = [];
  window.addEventListener('error', function (e) { errors.push(String(e.message)); });

  // ---------------------------------------------------------------- data
  var data = JSON.parse(document.getElementById('slung-data').textContent);
  var scene = data.scene;
  var times = data.times;
  var N = times.length;
  var W = data.channels.length;
  var ch = {};
  data.channels.forEach(function (c, i) { ch[c] = i; });

  function decodeF64(s) {
    var bin = atob(s.replace(/-/g, '+').replace(/_/g, '/'));
    var bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    var view = new DataView(bytes.buffer);
    var out = new Float64Array(bin.length >> 3);
    for (var k = 0; k < out.length; k++) out[k] = view.getFloat64(8 * k, true);
    return out;
  }

  var runs = data.runs.map(function (r, i) {
    return {
      label: r.label, style: r.style, diff: r.diff, closedLoop: r.closed_loop,
      values: decodeF64(r.data), visible: true, index: i
    };
  });
  runs.forEach(function (r) {
    if (r.values.length !== N * W) throw new Error('run ' + r.label + ': ' + r.values.length + ' values for ' + N + ' frames of ' + W);
  });

  var bodies = [];
  data.position_columns.forEach(function (c) {
    var b = c.slice(0, c.lastIndexOf('.'));
    if (bodies.indexOf(b) < 0) bodies.push(b);
  });
  var followed = scene.followed;

  // ---------------------------------------------------------------- small linear algebra
  // 4×4 matrices are column-major arrays of 16, as WebGL takes them.
  function mul(a, b) {
    var o = new Array(16);
    for (var c = 0; c < 4; c++) {
      for (var r = 0; r < 4; r++) {
        var s = 0;
        for (var k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
        o[c * 4 + r] = s;
      }
    }
    return o;
  }
  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function add(a, b) { return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]; }
  function scale(a, s) { return [a[0] * s, a[1] * s, a[2] * s]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function norm(a) { return Math.sqrt(dot(a, a)); }
  function unit(a) { var n = norm(a); return n > 0 ? scale(a, 1 / n) : [0, 0, 1]; }
  function perspective(fovy, aspect, near, far) {
    var f = 1 / Math.tan(fovy / 2), nf = 1 / (near - far);
    return [f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1, 0, 0, 2 * far * near * nf, 0];
  }
  function lookAt(eye, target, up) {
    var z = unit(sub(eye, target)), x = unit(cross(up, z)), y = cross(z, x);
    return [x[0], y[0], z[0], 0, x[1], y[1], z[1], 0, x[2], y[2], z[2], 0,
      -dot(x, eye), -dot(y, eye), -dot(z, eye), 1];
  }
  // The model matrix of columns c0, c1, c2 at p.
  function frameMatrix(c0, c1, c2, p) {
    return [c0[0], c0[1], c0[2], 0, c1[0], c1[1], c1[2], 0, c2[0], c2[1], c2[2], 0, p[0], p[1], p[2], 1];
  }
  // The inverse transpose of the upper 3×3 of m (column-major 9): the normal matrix.
  function normalMatrix(m) {
    var a = m[0], b = m[4], c = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6], i = m[10];
    var A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
    var det = a * A + b * B + c * C;
    if (Math.abs(det) < 1e-300) return [1, 0, 0, 0, 1, 0, 0, 0, 1];
    var s = 1 / det;
    // Cofactor matrix / det = inverse transpose (rows of cofactors, stored column-major).
    return [A * s, B * s, C * s,
      -(b * i - c * h) * s, (a * i - c * g) * s, -(a * h - b * g) * s,
      (b * f - c * e) * s, -(a * f - c * d) * s, (a * e - b * d) * s];
  }

  // ---------------------------------------------------------------- frame values
  function val(run, k, name) { return run.values[k * W + ch[name]]; }
  function pos(run, k, body) {
    var j = k * W + ch[body + '.x'], v = run.values;
    return [v[j], v[j + 1], v[j + 2]];
  }
  // R (body → inertial) of a rigid body; rows from the row-major trace columns.
  function att(run, k, body) {
    var j = k * W + ch[body + '.R11'], v = run.values;
    return [[v[j], v[j + 1], v[j + 2]], [v[j + 3], v[j + 4], v[j + 5]], [v[j + 6], v[j + 7], v[j + 8]]];
  }
  function rigidMatrix(R, x) {
    return frameMatrix([R[0][0], R[1][0], R[2][0]], [R[0][1], R[1][1], R[2][1]], [R[0][2], R[1][2], R[2][2]], x);
  }
  function apply(R, v) { return [dot(R[0], v), dot(R[1], v), dot(R[2], v)]; }
  function frameAt(t) {
    var lo = 0, hi = N - 1;
    if (!(t > times[0])) return 0;
    if (t >= times[hi]) return hi;
    while (hi - lo > 1) {
      var mid = (lo + hi) >> 1;
      if (times[mid] <= t + 1e-12) lo = mid; else hi = mid;
    }
    return lo;
  }

  // ---------------------------------------------------------------- WebGL
  var canvas = document.getElementById('view');
  var gl = canvas.getContext('webgl', { antialias: true, alpha: false, preserveDrawingBuffer: true }) ||
    canvas.getContext('experimental-webgl', { antialias: true, alpha: false, preserveDrawingBuffer: true });
  if (!gl) {
    var fail = document.getElementById('failure');
    document.body.classList.add('bare');
    fail.hidden = false;
    fail.textContent = 'This browser gives the page no WebGL context, so the replay cannot be drawn. ' +
      'The data are in the page (script #slung-data).';
    window.slungReplay = { ready: false, errors: ['no WebGL'] };
    return;
  }

  function shader(type, src) {
    var s = gl.createShader(type);
    gl.shaderSource(s, src);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
    return s;
  }
  function program(vs, fs) {
    var p = gl.createProgram();
    gl.attachShader(p, shader(gl.VERTEX_SHADER, vs));
    gl.attachShader(p, shader(gl.FRAGMENT_SHADER, fs));
    gl.linkProgram(p);
    if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(p));
    return p;
  }
  var meshProgram = program(
    'attribute vec3 aPos; attribute vec3 aNormal; uniform mat4 uMvp; uniform mat3 uNormal;' +
    'varying vec3 vN; void main() { vN = uNormal * aNormal; gl_Position = uMvp * vec4(aPos, 1.0); }',
    'precision mediump float; varying vec3 vN; uniform vec4 uColor; uniform vec3 uLight;' +
    'void main() { vec3 n = normalize(vN); float d = abs(dot(n, uLight));' +
    ' gl_FragColor = vec4(uColor.rgb * (0.38 + 0.62 * d), uColor.a); }');
  var lineProgram = program(
    'attribute vec3 aPos; uniform mat4 uMvp; void main() { gl_Position = uMvp * vec4(aPos, 1.0); }',
    'precision mediump float; uniform vec4 uColor; void main() { gl_FragColor = uColor; }');
  var M = {
    pos: gl.getAttribLocation(meshProgram, 'aPos'), normal: gl.getAttribLocation(meshProgram, 'aNormal'),
    mvp: gl.getUniformLocation(meshProgram, 'uMvp'), nrm: gl.getUniformLocation(meshProgram, 'uNormal'),
    color: gl.getUniformLocation(meshProgram, 'uColor'), light: gl.getUniformLocation(meshProgram, 'uLight')
  };
  var L = {
    pos: gl.getAttribLocation(lineProgram, 'aPos'), mvp: gl.getUniformLocation(lineProgram, 'uMvp'),
    color: gl.getUniformLocation(lineProgram, 'uColor')
  };

  // Meshes as triangle soups with one normal per face (the sphere's normals are its
  // positions), uploaded once.
  var meshes = {};
  Object.keys(data.meshes).forEach(function (name) {
    var m = data.meshes[name], p = m.p, idx = m.i, smooth = name === 'ball';
    var buf = new Float32Array(idx.length * 6);
    for (var t = 0; t < idx.length; t += 3) {
      var a = [p[3 * idx[t]], p[3 * idx[t] + 1], p[3 * idx[t] + 2]];
      var b = [p[3 * idx[t + 1]], p[3 * idx[t + 1] + 1], p[3 * idx[t + 1] + 2]];
      var c = [p[3 * idx[t + 2]], p[3 * idx[t + 2] + 1], p[3 * idx[t + 2] + 2]];
      var n = unit(cross(sub(b, a), sub(c, a)));
      [a, b, c].forEach(function (v, j) {
        var nn = smooth ? unit(v) : n, o = (t + j) * 6;
        buf[o] = v[0]; buf[o + 1] = v[1]; buf[o + 2] = v[2];
        buf[o + 3] = nn[0]; buf[o + 4] = nn[1]; buf[o + 5] = nn[2];
      });
    }
    var vbo = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, vbo);
    gl.bufferData(gl.ARRAY_BUFFER, buf, gl.STATIC_DRAW);
    meshes[name] = { vbo: vbo, count: idx.length };
  });
  var lineBuffer = gl.createBuffer();

  // ---------------------------------------------------------------- view state
  var lo = data.bounds.min, hi = data.bounds.max;
  var centre = scale(add(lo, hi), 0.5);
  var span = Math.max(norm(sub(hi, lo)), 1.0);
  var state = {
    frame: 0, t: times[0], playing: false, speed: 1, follow: false,
    grid: true, desired: true, thrust: true, trails: true, trailSeconds: 3,
    trailBodies: {}, dirty: true,
    cam: null
  };
  state.trailBodies[followed] = true;
  function homeCamera() {
    state.cam = { target: centre.slice(), yaw: -2.35, pitch: 0.42, dist: 1.45 * span, offset: [0, 0, 0] };
  }
  homeCamera();

  var viewProj = null, viewport = { width: 1, height: 1 };
  function cameraMatrices() {
    var c = state.cam;
    var target = c.target;
    if (state.follow) target = add(pos(runs[0], state.frame, followed), c.offset);
    var dir = [Math.cos(c.pitch) * Math.cos(c.yaw), Math.cos(c.pitch) * Math.sin(c.yaw), -Math.sin(c.pitch)];
    var eye = add(target, scale(dir, c.dist));
    var view = lookAt(eye, target, [0, 0, -1]);
    var proj = perspective(45 * Math.PI / 180, viewport.width / viewport.height, c.dist * 0.01, c.dist * 50 + span * 10);
    return { view: view, viewProj: mul(proj, view), eye: eye, target: target };
  }

  // ---------------------------------------------------------------- colours
  var COLOR = {
    payload: [0.93, 0.52, 0.20], frame: [0.78, 0.81, 0.85], rotor: [0.42, 0.55, 0.72],
    front: [0.86, 0.25, 0.22], cable: [0.85, 0.78, 0.45], mass: [0.62, 0.70, 0.78],
    thrust: [0.30, 0.80, 0.42], desired: [0.90, 0.36, 0.88], grid: [0.26, 0.30, 0.37],
    e1: [0.90, 0.30, 0.30], e2: [0.35, 0.80, 0.35], e3: [0.35, 0.55, 0.95]
  };
  var GHOST = [0.45, 0.85, 1.0];
  var RUN_SWATCH = ['#ee8533', '#73d9ff', '#b58cff', '#8ee07c', '#ff7aa8', '#ffd36e'];
  function tint(c, run) {
    if (run.style === 'solid') return [c[0], c[1], c[2], 1];
    return [0.55 * c[0] + 0.45 * GHOST[0], 0.55 * c[1] + 0.45 * GHOST[1], 0.55 * c[2] + 0.45 * GHOST[2], 0.38];
  }

  // ---------------------------------------------------------------- drawing
  var current = null;
  var LIGHT = unit([0.35, 0.25, -1.0]);
  function drawMesh(name, model, color) {
    var m = meshes[name];
    if (!m) return;
    gl.bindBuffer(gl.ARRAY_BUFFER, m.vbo);
    gl.vertexAttribPointer(M.pos, 3, gl.FLOAT, false, 24, 0);
    gl.vertexAttribPointer(M.normal, 3, gl.FLOAT, false, 24, 12);
    gl.uniformMatrix4fv(M.mvp, false, new Float32Array(mul(current.viewProj, model)));
    gl.uniformMatrix3fv(M.nrm, false, new Float32Array(normalMatrix(model)));
    gl.uniform4fv(M.color, color);
    gl.drawArrays(gl.TRIANGLES, 0, m.count);
  }
  // A unit cylinder or cone stretched from a to b with radius r.
  function segment(name, a, b, r, color) {
    var d = sub(b, a), len = norm(d);
    if (!(len > 1e-9)) return;
    var y = scale(d, 1 / len);
    var helper = Math.abs(y[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
    var u = unit(cross(helper, y)), w = cross(u, y);
    drawMesh(name, frameMatrix(scale(u, r), d, scale(w, r), scale(add(a, b), 0.5)), color);
  }
  function ball(p, r, color) {
    drawMesh('ball', frameMatrix([r, 0, 0], [0, r, 0], [0, 0, r], p), color);
  }
  function lines(points, color, mode) {
    if (points.length < 2) return;
    gl.useProgram(lineProgram);
    gl.disableVertexAttribArray(M.normal);
    gl.bindBuffer(gl.ARRAY_BUFFER, lineBuffer);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(points), gl.DYNAMIC_DRAW);
    gl.enableVertexAttribArray(L.pos);
    gl.vertexAttribPointer(L.pos, 3, gl.FLOAT, false, 12, 0);
    gl.uniformMatrix4fv(L.mvp, false, new Float32Array(current.viewProj));
    gl.uniform4fv(L.color, color);
    gl.drawArrays(mode === undefined ? gl.LINES : mode, 0, points.length / 3);
    gl.useProgram(meshProgram);
    gl.enableVertexAttribArray(M.pos);
    gl.enableVertexAttribArray(M.normal);
  }

  var CABLE_RADIUS = 0.004;
  function drawRun(run, k) {
    if (scene.payload.kind === 'rigid') {
      var pn = scene.payload.name;
      drawMesh('payload', rigidMatrix(att(run, k, pn), pos(run, k, pn)), tint(COLOR.payload, run));
    }
    scene.vehicles.forEach(function (v, i) {
      var R = att(run, k, v.name), x = pos(run, k, v.name), model = rigidMatrix(R, x);
      drawMesh('vehicle' + i + '.frame', model, tint(COLOR.frame, run));
      drawMesh('vehicle' + i + '.rotors', model, tint(COLOR.rotor, run));
      drawMesh('vehicle' + i + '.front', model, tint(COLOR.front, run));
      var prev = add(x, apply(R, v.cable_attachment));
      v.links.forEach(function (l, j) {
        var p = pos(run, k, l.name);
        segment('cylinder', prev, p, CABLE_RADIUS, tint(COLOR.cable, run));
        var isPayload = scene.payload.kind === 'point' && l.name === scene.payload.name;
        ball(p, isPayload ? scene.payload.radius : l.radius, tint(isPayload ? COLOR.payload : COLOR.mass, run));
        prev = p;
      });
      if (state.thrust) {
        var f = val(run, k, v.name + '.f');
        var len = 0.4 * f / v.hover_thrust;
        if (len > 1e-4) {
          var dir = [-R[0][2], -R[1][2], -R[2][2]];
          var head = Math.min(0.08, 0.4 * len);
          var base = add(x, scale(dir, len - head));
          segment('cylinder', x, base, 0.006, tint(COLOR.thrust, run));
          segment('cone', base, add(x, scale(dir, len)), 0.022, tint(COLOR.thrust, run));
        }
      }
    });
    if (state.desired) {
      var xd = [val(run, k, 'x_d.1'), val(run, k, 'x_d.2'), val(run, k, 'x_d.3')];
      if (isFinite(xd[0]) && isFinite(xd[1]) && isFinite(xd[2])) {
        var s = 0.08, c = tint(COLOR.desired, run);
        lines([xd[0] - s, xd[1], xd[2], xd[0] + s, xd[1], xd[2], xd[0], xd[1] - s, xd[2], xd[0], xd[1] + s, xd[2],
          xd[0], xd[1], xd[2] - s, xd[0], xd[1], xd[2] + s], c);
        ball(xd, 0.025, [c[0], c[1], c[2], Math.min(c[3], 0.55)]);
      }
    }
  }

  function gridLines() {
    var z = data.ground_z;
    var size = Math.max(hi[0] - lo[0], hi[1] - lo[1], 1) + 2;
    var step = Math.pow(10, Math.floor(Math.log(size / 4) / Math.LN10));
    if (size / step > 40) step *= 5; else if (size / step > 16) step *= 2;
    var x0 = Math.floor((centre[0] - size / 2) / step) * step, x1 = Math.ceil((centre[0] + size / 2) / step) * step;
    var y0 = Math.floor((centre[1] - size / 2) / step) * step, y1 = Math.ceil((centre[1] + size / 2) / step) * step;
    var pts = [];
    for (var x = x0; x <= x1 + 1e-9; x += step) pts.push(x, y0, z, x, y1, z);
    for (var y = y0; y <= y1 + 1e-9; y += step) pts.push(x0, y, z, x1, y, z);
    return { points: pts, step: step };
  }
  var grid = gridLines();
  var AXIS = Math.max(0.3, Math.min(1.0, span * 0.15));

  function trailPoints(run, body, k) {
    var from = times[k] - state.trailSeconds, pts = [];
    for (var j = k; j >= 0 && times[j] >= from - 1e-12; j--) {
      var p = pos(run, j, body);
      pts.push(p[0], p[1], p[2]);
    }
    return pts;
  }

  function resize() {
    var dpr = window.devicePixelRatio || 1;
    var w = Math.max(1, Math.round(canvas.clientWidth * dpr)), h = Math.max(1, Math.round(canvas.clientHeight * dpr));
    if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
    viewport = { width: w, height: h };
  }

  function render() {
    resize();
    current = cameraMatrices();
    viewProj = current.viewProj;
    gl.viewport(0, 0, viewport.width, viewport.height);
    gl.clearColor(0.11, 0.125, 0.157, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.disable(gl.CULL_FACE);
    gl.useProgram(meshProgram);
    gl.enableVertexAttribArray(M.pos);
    gl.enableVertexAttribArray(M.normal);
    gl.uniform3fv(M.light, LIGHT);
    var k = state.frame;
    if (state.grid) {
      lines(grid.points, [COLOR.grid[0], COLOR.grid[1], COLOR.grid[2], 1]);
      lines([0, 0, 0, AXIS, 0, 0], [COLOR.e1[0], COLOR.e1[1], COLOR.e1[2], 1]);
      lines([0, 0, 0, 0, AXIS, 0], [COLOR.e2[0], COLOR.e2[1], COLOR.e2[2], 1]);
      lines([0, 0, 0, 0, 0, AXIS], [COLOR.e3[0], COLOR.e3[1], COLOR.e3[2], 1]);
      segment('cone', [AXIS, 0, 0], [AXIS * 1.12, 0, 0], AXIS * 0.03, [COLOR.e1[0], COLOR.e1[1], COLOR.e1[2], 1]);
      segment('cone', [0, AXIS, 0], [0, AXIS * 1.12, 0], AXIS * 0.03, [COLOR.e2[0], COLOR.e2[1], COLOR.e2[2], 1]);
      segment('cone', [0, 0, AXIS], [0, 0, AXIS * 1.12], AXIS * 0.03, [COLOR.e3[0], COLOR.e3[1], COLOR.e3[2], 1]);
    }
    gl.disable(gl.BLEND);
    gl.depthMask(true);
    runs.forEach(function (r) { if (r.visible && r.style === 'solid') drawRun(r, k); });
    if (state.trails) {
      runs.forEach(function (r, i) {
        if (!r.visible) return;
        var c = i === 0 ? [1.0, 0.78, 0.45, 1] : [GHOST[0], GHOST[1], GHOST[2], 0.8];
        Object.keys(state.trailBodies).forEach(function (b) {
          if (state.trailBodies[b]) lines(trailPoints(r, b, k), c, gl.LINE_STRIP);
        });
      });
    }
    gl.enable(gl.BLEND);
    gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
    gl.depthMask(false);
    runs.forEach(function (r) { if (r.visible && r.style !== 'solid') drawRun(r, k); });
    gl.depthMask(true);
    gl.disable(gl.BLEND);
    placeLabels();
    state.dirty = false;
  }

  // ---------------------------------------------------------------- projection, labels
  // Page (CSS pixel) coordinates of world point p under the last drawn camera.
  function project(p) {
    var m = viewProj;
    var x = m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12];
    var y = m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13];
    var w = m[3] * p[0] + m[7] * p[1] + m[11] * p[2] + m[15];
    var rect = canvas.getBoundingClientRect();
    return [rect.left + (x / w + 1) / 2 * rect.width, rect.top + (1 - y / w) / 2 * rect.height, w];
  }
  var labelBox = document.getElementById('labels');
  var axisLabels = [
    { p: function () { return [AXIS * 1.25, 0, 0]; }, text: 'e\u2081 x north' },
    { p: function () { return [0, AXIS * 1.25, 0]; }, text: 'e\u2082 y east' },
    { p: function () { return [0, 0, AXIS * 1.25]; }, text: 'e\u2083 z down' }
  ].map(function (l) {
    var s = document.createElement('span');
    s.textContent = l.text;
    labelBox.appendChild(s);
    l.el = s;
    return l;
  });
  function placeLabels() {
    axisLabels.forEach(function (l) {
      var q = project(l.p());
      l.el.style.display = state.grid && q[2] > 0 ? '' : 'none';
      l.el.style.left = q[0] + 'px';
      l.el.style.top = q[1] + 'px';
    });
  }

  // ---------------------------------------------------------------- the panels
  function $(id) { return document.getElementById(id); }
  $('title').textContent = data.title === scene.model ? data.title : data.title + ' \u00b7 model ' + scene.model;
  $('description').textContent = data.description;
  var runBox = $('runs');
  runs.forEach(function (r, i) {
    var label = document.createElement('label');
    var box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = true;
    box.id = 'run-' + i;
    box.addEventListener('change', function () { r.visible = box.checked; state.dirty = true; });
    var sw = document.createElement('span');
    sw.className = 'swatch';
    sw.style.background = RUN_SWATCH[i % RUN_SWATCH.length];
    label.appendChild(box);
    label.appendChild(sw);
    label.appendChild(document.createTextNode((i + 1) + ' ' + r.label + (i === 0 ? ' (solid)' : ' (translucent)')));
    runBox.appendChild(label);
  });
  var diffBox = $('diff');
  var diffRows = runs.slice(1).map(function (r, i) {
    var row = document.createElement('div');
    row.className = 'd';
    var head = document.createTextNode('largest position difference, ' + r.label + ' vs ' + runs[0].label + ': ');
    var now = document.createElement('span');
    now.className = 'v';
    now.id = 'diff-now-' + (i + 1);
    var col = document.createElement('span');
    col.id = 'diff-col-' + (i + 1);
    row.appendChild(head);
    row.appendChild(now);
    row.appendChild(document.createTextNode(' m now '));
    row.appendChild(col);
    var whole = document.createElement('div');
    var mx = r.diff && r.diff.max;
    whole.textContent = mx ? 'over the run (every trace row, as slung diff): ' + mx.value.toExponential(6) +
      ' m in ' + mx.column + ' at t = ' + Number(mx.t.toPrecision(9)) + ' s' : '';
    row.appendChild(whole);
    diffBox.appendChild(row);
    return { now: now, col: col, run: r };
  });
  var note = [];
  note.push(N + ' frames: every ' + data.stride + ' trace row' + (data.stride > 1 ? 's' : '') +
    ' (output step ' + data.output_step.toPrecision(3) + ' s, at most ' + data.fps + ' frames per simulated second).');
  var defaulted = scene.vehicles.filter(function (v) { return v.arm_source !== 'model'; });
  if (defaulted.length) {
    note.push('Arms of ' + defaulted.map(function (v) { return v.name; }).join(', ') + ': ' + defaulted[0].arm_source + '.');
  }
  if (data.runs.some(function (r) { return r.interpolated; })) note.push('Translucent runs interpolated onto the first run\u2019s times.');
  note.push('Thrust arrows: 0.4 m at the hover thrust. Ground grid at z = ' + data.ground_z.toPrecision(3) +
    ' m (the lowest point reached), lines every ' + grid.step + ' m.');
  $('note').textContent = note.join(' ');

  var trailBox = $('trail-bodies');
  bodies.forEach(function (b) {
    var l = document.createElement('label');
    var c = document.createElement('input');
    c.type = 'checkbox';
    c.checked = !!state.trailBodies[b];
    c.addEventListener('change', function () { state.trailBodies[b] = c.checked; state.dirty = true; });
    l.appendChild(c);
    l.appendChild(document.createTextNode(' ' + b + (b === followed ? ' (payload)' : '')));
    trailBox.appendChild(l);
  });

  var slider = $('slider');
  slider.max = String(N - 1);
  var clock = $('clock');
  function showFrame() {
    var k = state.frame;
    slider.value = String(k);
    clock.textContent = 't = ' + times[k].toFixed(3) + ' s \u00b7 ' + (k + 1) + '/' + N;
    diffRows.forEach(function (d) {
      var v = d.run.diff.now[k];
      d.now.textContent = v.toExponential(6);
      d.now.dataset.value = String(v);
      d.col.textContent = '(' + data.position_columns[d.run.diff.column[k]] + ')';
    });
    $('play').innerHTML = state.playing ? '&#10074;&#10074;' : '&#9654;';
    state.dirty = true;
  }
  function setFrame(k) {
    state.frame = Math.max(0, Math.min(N - 1, k));
    state.t = times[state.frame];
    showFrame();
  }
  function setTime(t) {
    state.t = Math.max(times[0], Math.min(times[N - 1], t));
    state.frame = frameAt(state.t);
    showFrame();
  }
  function toggle(id, key) {
    var box = $(id);
    box.checked = !box.checked;
    state[key] = box.checked;
    if (key === 'follow') state.cam.offset = [0, 0, 0];
    state.dirty = true;
  }
  [['follow', 'follow'], ['grid', 'grid'], ['desired', 'desired'], ['thrust', 'thrust'], ['trails', 'trails']].forEach(function (p) {
    var box = $(p[0]);
    box.checked = state[p[1]];
    box.addEventListener('change', function () {
      state[p[1]] = box.checked;
      if (p[1] === 'follow') state.cam.offset = [0, 0, 0];
      state.dirty = true;
    });
  });
  $('trail-length').addEventListener('change', function (e) { state.trailSeconds = Number(e.target.value); state.dirty = true; });
  var speedBox = $('speed');
  speedBox.addEventListener('change', function () { state.speed = Number(speedBox.value); });
  function stepSpeed(dir) {
    var i = speedBox.selectedIndex + dir;
    if (i >= 0 && i < speedBox.options.length) { speedBox.selectedIndex = i; state.speed = Number(speedBox.value); }
  }
  function play(on) {
    if (on && state.frame >= N - 1) setFrame(0);
    state.playing = on;
    showFrame();
  }
  $('play').addEventListener('click', function () { play(!state.playing); });
  $('back').addEventListener('click', function () { play(false); setFrame(state.frame - 1); });
  $('fwd').addEventListener('click', function () { play(false); setFrame(state.frame + 1); });
  slider.addEventListener('input', function () { setFrame(Number(slider.value)); });

  // A clicked button or switch gives the focus back, so that Space and the arrows stay
  // the page's keys and do not press it again.
  document.addEventListener('click', function (e) {
    var t = e.target;
    if (t && (t.tagName === 'BUTTON' || (t.tagName === 'INPUT' && t.type === 'checkbox'))) t.blur();
  });
  window.addEventListener('keydown', function (e) {
    if (e.target && e.target.tagName === 'SELECT') return;
    var n = e.shiftKey ? 10 : 1, used = true;
    switch (e.key) {
      case ' ': play(!state.playing); break;
      case 'ArrowRight': play(false); setFrame(state.frame + n); break;
      case 'ArrowLeft': play(false); setFrame(state.frame - n); break;
      case 'Home': setFrame(0); break;
      case 'End': setFrame(N - 1); break;
      case 'ArrowUp': case '+': stepSpeed(1); break;
      case 'ArrowDown': case '-': stepSpeed(-1); break;
      case 'f': case 'F': toggle('follow', 'follow'); break;
      case 'g': case 'G': toggle('grid', 'grid'); break;
      case 'x': case 'X': toggle('desired', 'desired'); break;
      case 'u': case 'U': toggle('thrust', 'thrust'); break;
      case 't': case 'T': toggle('trails', 'trails'); break;
      case 'r': case 'R': homeCamera(); state.dirty = true; break;
      case 'h': case 'H': document.body.classList.toggle('bare'); break;
      default:
        if (e.key >= '1' && e.key <= '9' && runs[e.key - 1]) {
          var box = $('run-' + (e.key - 1));
          box.checked = !box.checked;
          runs[e.key - 1].visible = box.checked;
          state.dirty = true;
        } else {
          used = false;
        }
    }
    if (used) e.preventDefault();
  });

  // Mouse: drag orbits, Shift+drag or the right button pans, the wheel zooms.
  var drag = null;
  canvas.addEventListener('contextmenu', function (e) { e.preventDefault(); });
  canvas.addEventListener('pointerdown', function (e) {
    drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 || e.button === 1 };
    if (canvas.setPointerCapture) canvas.setPointerCapture(e.pointerId);
    canvas.focus();
  });
  canvas.addEventListener('pointermove', function (e) {
    if (!drag) return;
    var dx = e.clientX - drag.x, dy = e.clientY - drag.y, c = state.cam;
    drag.x = e.clientX;
    drag.y = e.clientY;
    if (drag.pan) {
      var v = current ? current.view : lookAt([1, 0, 0], [0, 0, 0], [0, 0, -1]);
      var right = [v[0], v[4], v[8]], up = [v[1], v[5], v[9]];
      var s = c.dist * 0.0016;
      var move = add(scale(right, -dx * s), scale(up, dy * s));
      if (state.follow) c.offset = add(c.offset, move); else c.target = add(c.target, move);
    } else {
      c.yaw -= dx * 0.008;
      c.pitch = Math.max(-1.5, Math.min(1.5, c.pitch + dy * 0.008));
    }
    state.dirty = true;
  });
  function endDrag() { drag = null; }
  canvas.addEventListener('pointerup', endDrag);
  canvas.addEventListener('pointercancel', endDrag);
  canvas.addEventListener('wheel', function (e) {
    e.preventDefault();
    state.cam.dist = Math.max(0.05, Math.min(1e4, state.cam.dist * Math.exp(e.deltaY * 0.0012)));
    state.dirty = true;
  }, { passive: false });
  window.addEventListener('resize', function () { state.dirty = true; });

  // ---------------------------------------------------------------- playback
  var last = null;
  function tick(now) {
    if (state.playing) {
      if (last !== null) {
        var t = state.t + (now - last) / 1000 * state.speed;
        if (t >= times[N - 1]) { t = times[N - 1]; state.playing = false; }
        state.t = t;
        var k = frameAt(t);
        if (k !== state.frame || !state.playing) { state.frame = k; showFrame(); state.t = t; }
      }
      last = now;
    } else {
      last = null;
    }
    if (state.dirty) render();
    window.requestAnimationFrame(tick);
  }

  // ---------------------------------------------------------------- query and API
  var q = {};
  location.search.replace(/^\?/, '').split('&').forEach(function (kv) {
    if (!kv) return;
    var i = kv.indexOf('=');
    q[decodeURIComponent(i < 0 ? kv : kv.slice(0, i))] = i < 0 ? '' : decodeURIComponent(kv.slice(i + 1));
  });
  if (q.follow === '1') { state.follow = true; $('follow').checked = true; }
  if (q.yaw) state.cam.yaw = Number(q.yaw);
  if (q.pitch) state.cam.pitch = Number(q.pitch);
  if (q.dist) state.cam.dist = Number(q.dist);
  if (q.zoom) state.cam.dist /= Number(q.zoom);
  if (q.ui === '0') document.body.classList.add('bare');
  if (q.speed) state.speed = Number(q.speed);
  setTime(q.t ? Number(q.t) : times[0]);
  if (q.play === '1') play(true);
  render();

  function bodyPositions(run, k) {
    var out = {};
    bodies.forEach(function (b) { out[b] = pos(run, k, b); });
    return out;
  }
  window.slungReplay = {
    ready: true,
    errors: errors,
    format: data.format,
    frameCount: function () { return N; },
    frameTimes: function () { return times.slice(); },
    bodies: function () { return bodies.slice(); },
    followed: function () { return followed; },
    runs: function () { return runs.map(function (r) { return r.label; }); },
    setTime: function (t) { setTime(t); render(); return times[state.frame]; },
    setFrame: function (k) { setFrame(k); render(); return times[state.frame]; },
    time: function () { return times[state.frame]; },
    frame: function () { return state.frame; },
    // The positions drawn at time t (the frame at or before t), per run and body.
    positionsAt: function (t) {
      var k = frameAt(t);
      return { t: times[k], frame: k, runs: runs.map(function (r) { return { label: r.label, bodies: bodyPositions(r, k) }; }) };
    },
    // The difference readout at time t, per run after the first.
    differenceAt: function (t) {
      var k = frameAt(t);
      return runs.slice(1).map(function (r) {
        return { label: r.label, value: r.diff.now[k], column: data.position_columns[r.diff.column[k]] };
      });
    },
    readout: function () { return diffBox.textContent; },
    setFollow: function (on) { state.follow = !!on; $('follow').checked = state.follow; state.cam.offset = [0, 0, 0]; render(); },
    setCamera: function (c) { Object.keys(c).forEach(function (k) { state.cam[k] = c[k]; }); render(); },
    setRunVisible: function (i, on) { runs[i].visible = !!on; $('run-' + i).checked = !!on; render(); },
    setPanels: function (on) { document.body.classList.toggle('bare', !on); },
    play: function () { play(true); },
    pause: function () { play(false); },
    playing: function () { return state.playing; },
    render: function () { render(); },
    viewProjection: function () { return viewProj.slice(); },
    canvasRect: function () { var r = canvas.getBoundingClientRect(); return { x: r.left, y: r.top, width: r.width, height: r.height }; },
    project: function (p) { return project(p).slice(0, 2); }
  };
  document.documentElement.setAttribute('data-replay', 'ready');
  window.requestAnimationFrame(tick);
})();
