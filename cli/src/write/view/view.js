// The islets 3-D view: reads the mesh embedded in the page and draws it with WebGL
// (WebGL2, or WebGL1 with OES_element_index_uint and OES_standard_derivatives). One draw
// call for the triangles, two for the lines; a frame is drawn only when something
// changed (requestAnimationFrame on input), and a frame allocates nothing. Above
// LOD_THRESHOLD triangles a coarse mesh (lod.js) is drawn while the view moves, and the
// full mesh once input has been idle for IDLE_MS.
"use strict";
(function () {
  const start = performance.now();
  const state = { ready: false, frames: 0, timing: { scriptStartMs: start }, webgl: 0 };
  window.isletsView = state;

  const BACKGROUND = [0.129, 0.149, 0.180];
  const WATER = [0.25, 0.5, 0.8];
  const FLAT_LAND = [0.56, 0.72, 0.36];
  const RING = [0.04, 0.16, 0.42];
  const BREAKLINE = [0.78, 0.16, 0.12];
  // Hypsometric colours: low green, light green, tan, brown, near white.
  const STOPS = [
    [0.0, [0.2, 0.48, 0.25]],
    [0.25, [0.56, 0.72, 0.36]],
    [0.5, [0.9, 0.84, 0.5]],
    [0.75, [0.64, 0.45, 0.28]],
    [1.0, [0.94, 0.93, 0.91]],
  ];
  const FOV_Y = (40 * Math.PI) / 180;
  const LIGHT = normalize3([-0.5, 0.6, 0.75]);
  const LOD_THRESHOLD = 150000;
  const LOD_TARGET = 50000;
  const IDLE_MS = 200;

  const meta = JSON.parse(document.getElementById("meta").textContent);
  const canvas = document.getElementById("view");

  function fail(message) {
    const box = document.getElementById("failure");
    box.textContent = message;
    box.hidden = false;
    console.error("islets view: " + message);
  }

  function normalize3(v) {
    const l = Math.hypot(v[0], v[1], v[2]) || 1;
    return [v[0] / l, v[1] / l, v[2] / l];
  }

  function bytes(id) {
    const el = document.getElementById(id);
    const text = el.textContent.trim();
    el.textContent = "";
    if (typeof Uint8Array.fromBase64 === "function") {
      return Uint8Array.fromBase64(text);
    }
    const s = atob(text);
    const out = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
    return out;
  }

  // The data.
  const positions = new Float32Array(bytes("positions").buffer);
  const triangles = new Uint32Array(bytes("triangles").buffer);
  const segments = new Uint32Array(bytes("segments").buffer);
  const nVertices = positions.length / 3;
  const kinds = new Uint8Array(nVertices);
  kinds.fill(1, meta.landVertices);
  state.timing.decodeMs = performance.now() - start;

  // The context.
  // Multisampling costs much on a software rasteriser and little is gained where
  // triangles are smaller than pixels: only below 250,000 triangles.
  const antialias = triangles.length / 3 < 250000;
  const attributes = { antialias, depth: true, alpha: false, preserveDrawingBuffer: false };
  let gl = canvas.getContext("webgl2", attributes);
  if (gl) {
    state.webgl = 2;
  } else {
    gl = canvas.getContext("webgl", attributes);
    if (!gl) return fail("this browser has no WebGL");
    if (!gl.getExtension("OES_element_index_uint") || !gl.getExtension("OES_standard_derivatives")) {
      return fail("WebGL lacks 32-bit indices or derivatives");
    }
    state.webgl = 1;
  }

  function glslVec(c) {
    return "vec3(" + c.map((x) => x.toFixed(4)).join(", ") + ")";
  }

  function rampSource() {
    let s = "vec3 ramp(float h) {\n  vec3 c = " + glslVec(STOPS[0][1]) + ";\n";
    for (let i = 1; i < STOPS.length; i++) {
      const [h0] = STOPS[i - 1];
      const [h1, c1] = STOPS[i];
      s += "  c = mix(c, " + glslVec(c1) + ", clamp((h - " + h0.toFixed(4) + ") / " +
        (h1 - h0).toFixed(4) + ", 0.0, 1.0));\n";
    }
    return s + "  return c;\n}\n";
  }

  const V2 = state.webgl === 2;
  const vsHead = V2
    ? "#version 300 es\n#define ATTR in\n#define VARY out\n"
    : "#define ATTR attribute\n#define VARY varying\n";
  const fsHead = V2
    ? "#version 300 es\nprecision highp float;\n#define VARY in\nout vec4 fragColor;\n#define FRAG fragColor\n"
    : "#extension GL_OES_standard_derivatives : enable\nprecision highp float;\n#define VARY varying\n#define FRAG gl_FragColor\n";
  const vsBody = `
ATTR vec3 aPos;
ATTR float aKind;
uniform mat4 uMvp;
uniform float uExag;
uniform vec2 uZRange;
VARY vec3 vPos;
VARY float vHeight;
VARY float vKind;
void main() {
  vec3 p = vec3(aPos.xy, aPos.z * uExag);
  vPos = p;
  vHeight = (aPos.z - uZRange.x) / max(uZRange.y - uZRange.x, 1e-30);
  vKind = aKind;
  gl_Position = uMvp * vec4(p, 1.0);
}
`;
  const fsBody = `
VARY vec3 vPos;
VARY float vHeight;
VARY float vKind;
uniform vec4 uLine;
uniform float uFlat;
uniform vec3 uLight;
${rampSource()}
void main() {
  vec3 n = cross(dFdx(vPos), dFdy(vPos));
  float len = length(n);
  n = len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0);
  if (n.z < 0.0) n = -n;
  if (uLine.a > 0.5) {
    FRAG = vec4(uLine.rgb, 1.0);
    return;
  }
  float lit = 0.45 + 0.55 * max(dot(n, uLight), 0.0);
  vec3 land = uFlat > 0.5 ? ${glslVec(FLAT_LAND)} : ramp(clamp(vHeight, 0.0, 1.0));
  vec3 c = vKind > 0.5 ? ${glslVec(WATER)} : land;
  FRAG = vec4(c * lit, 1.0);
}
`;

  function shader(type, source) {
    const s = gl.createShader(type);
    gl.shaderSource(s, source);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) {
      throw new Error("shader: " + gl.getShaderInfoLog(s));
    }
    return s;
  }

  const program = gl.createProgram();
  try {
    gl.attachShader(program, shader(gl.VERTEX_SHADER, vsHead + vsBody));
    gl.attachShader(program, shader(gl.FRAGMENT_SHADER, fsHead + fsBody));
  } catch (e) {
    return fail(e.message);
  }
  gl.bindAttribLocation(program, 0, "aPos");
  gl.bindAttribLocation(program, 1, "aKind");
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
    return fail("program: " + gl.getProgramInfoLog(program));
  }
  gl.useProgram(program);
  const u = {};
  for (const name of ["uMvp", "uExag", "uZRange", "uLine", "uFlat", "uLight"]) {
    u[name] = gl.getUniformLocation(program, name);
  }

  function buffer(target, data) {
    const b = gl.createBuffer();
    gl.bindBuffer(target, b);
    gl.bufferData(target, data, gl.STATIC_DRAW);
    return b;
  }
  buffer(gl.ARRAY_BUFFER, positions);
  gl.enableVertexAttribArray(0);
  gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
  buffer(gl.ARRAY_BUFFER, kinds);
  gl.enableVertexAttribArray(1);
  gl.vertexAttribPointer(1, 1, gl.UNSIGNED_BYTE, false, 0, 0);
  const triangleBuffer = buffer(gl.ELEMENT_ARRAY_BUFFER, triangles);
  const segmentBuffer = buffer(gl.ELEMENT_ARRAY_BUFFER, segments);
  const nTriangleIndices = triangles.length;
  state.timing.uploadMs = performance.now() - start - state.timing.decodeMs;

  // The coarse mesh, when the full one is big.
  let coarseBuffer = null;
  let nCoarseIndices = 0;
  state.lod = null;
  if (nTriangleIndices / 3 > LOD_THRESHOLD) {
    const c = isletsLod.coarseMesh(positions, triangles, meta.landVertices,
      segments, meta.min, meta.max, LOD_TARGET);
    // Not worth it when the clustering could not halve the mesh.
    if (c.triangles.length * 2 <= nTriangleIndices) {
      coarseBuffer = buffer(gl.ELEMENT_ARRAY_BUFFER, c.triangles);
      nCoarseIndices = c.triangles.length;
    }
    state.lod = {
      threshold: LOD_THRESHOLD,
      target: LOD_TARGET,
      idleMs: IDLE_MS,
      used: coarseBuffer !== null,
      fullTriangles: nTriangleIndices / 3,
      coarseTriangles: c.triangles.length / 3,
      cell: c.cell,
      clusters: c.clusters,
      pinned: c.pinned,
      trials: c.trials,
      scratchBytes: c.scratchBytes,
      bufferBytes: coarseBuffer ? c.triangles.byteLength : 0,
    };
    state.timing.lodMs = c.ms;
  }
  const nRingIndices = meta.ringSegments * 2;
  const nBreaklineIndices = segments.length - nRingIndices;
  const hasRelief = meta.hasZ && meta.max[2] > meta.min[2];
  gl.uniform2f(u.uZRange, meta.min[2], meta.max[2]);
  gl.uniform1f(u.uFlat, hasRelief ? 0 : 1);
  gl.uniform3f(u.uLight, LIGHT[0], LIGHT[1], LIGHT[2]);
  gl.enable(gl.DEPTH_TEST);
  gl.polygonOffset(1, 1);
  gl.clearColor(BACKGROUND[0], BACKGROUND[1], BACKGROUND[2], 1);

  // The vertical exaggeration: by default relief shows as 10% to 50% of the extent.
  const extent = Math.max(meta.max[0] - meta.min[0], meta.max[1] - meta.min[1]) || 1;
  const relief = meta.max[2] - meta.min[2];
  let autoExag = 1;
  if (hasRelief) {
    const ratio = relief / extent;
    if (ratio < 0.1) autoExag = 0.1 / ratio;
    else if (ratio > 0.5) autoExag = 0.5 / ratio;
  }
  const slider = document.getElementById("exag");
  const exagLabel = document.getElementById("exag-value");
  let exag = autoExag;

  function sliderExag() {
    return autoExag * Math.pow(10, (Number(slider.value) - 100) / 100);
  }

  function showExag() {
    const e = exag;
    exagLabel.textContent = hasRelief
      ? "\u00d7" + (e >= 10 ? e.toFixed(0) : e >= 1 ? e.toFixed(1) : e.toPrecision(2))
      : "(no relief)";
  }

  // The camera: an orbit around `target`, z up.
  const cam = { yaw: -Math.PI / 2, pitch: (45 * Math.PI) / 180, dist: 1, target: [0, 0, 0] };
  state.camera = cam;
  state.background = BACKGROUND;
  const mvp = new Float32Array(16);
  const pixel = new Uint8Array(4);

  function tangents() {
    const aspect = canvas.width / Math.max(canvas.height, 1);
    const ty = Math.tan(FOV_Y / 2);
    return [ty * aspect, ty];
  }

  // Samples of the terrain's vertices (every vertex up to 20,000) for fitting the view.
  const samples = [];
  {
    const step = Math.max(1, Math.floor(nVertices / 20000));
    for (let i = 0; i < nVertices; i += step) {
      samples.push([positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]]);
    }
    for (let k = 0; k < 8 && nVertices === 0; k++) {
      samples.push([
        k & 1 ? meta.max[0] : meta.min[0],
        k & 2 ? meta.max[1] : meta.min[1],
        k & 4 ? meta.max[2] : meta.min[2],
      ]);
    }
  }

  // Puts the whole terrain in view from the current direction, centred.
  function fit() {
    const [tx, ty] = tangents();
    const m = 0.97;
    const cp = Math.cos(cam.pitch), sp = Math.sin(cam.pitch);
    const cy = Math.cos(cam.yaw), sy = Math.sin(cam.yaw);
    const e = [cp * cy, cp * sy, sp];
    const r = [-sy, cy, 0];
    const up = [-sp * cy, -sp * sy, cp];
    cam.target = [0, 0, 0];
    for (let pass = 0; pass < 3; pass++) {
      let dist = 0;
      const rel = (p) => [p[0] - cam.target[0], p[1] - cam.target[1], p[2] * exag - cam.target[2]];
      for (const s of samples) {
        const q = rel(s);
        const along = q[0] * e[0] + q[1] * e[1] + q[2] * e[2];
        const x = Math.abs(q[0] * r[0] + q[1] * r[1]);
        const y = Math.abs(q[0] * up[0] + q[1] * up[1] + q[2] * up[2]);
        dist = Math.max(dist, along + x / (tx * m), along + y / (ty * m));
      }
      cam.dist = Math.max(dist, 1e-9);
      if (pass === 2) break;
      let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
      for (const s of samples) {
        const q = rel(s);
        const depth = cam.dist - (q[0] * e[0] + q[1] * e[1] + q[2] * e[2]);
        const x = (q[0] * r[0] + q[1] * r[1]) / (tx * depth);
        const y = (q[0] * up[0] + q[1] * up[1] + q[2] * up[2]) / (ty * depth);
        x0 = Math.min(x0, x); x1 = Math.max(x1, x);
        y0 = Math.min(y0, y); y1 = Math.max(y1, y);
      }
      const dx = ((x0 + x1) / 2) * tx * cam.dist;
      const dy = ((y0 + y1) / 2) * ty * cam.dist / Math.max(sp, 0.1);
      cam.target[0] += dx * r[0] - dy * cy;
      cam.target[1] += dx * r[1] - dy * sy;
    }
    cam.fitDist = cam.dist;
  }

  // mvp = perspective * lookAt, into the preallocated array.
  function matrices() {
    const [tx, ty] = tangents();
    const cp = Math.cos(cam.pitch), sp = Math.sin(cam.pitch);
    const cy = Math.cos(cam.yaw), sy = Math.sin(cam.yaw);
    const t = cam.target, d = cam.dist;
    const ex = t[0] + d * cp * cy, ey = t[1] + d * cp * sy, ez = t[2] + d * sp;
    // Camera axes: right r, up q, backwards b.
    const rx = -sy, ry = cy, rz = 0;
    const qx = -sp * cy, qy = -sp * sy, qz = cp;
    const bx = cp * cy, by = cp * sy, bz = sp;
    const reach = Math.hypot(meta.max[0] - meta.min[0], meta.max[1] - meta.min[1],
      (meta.max[2] - meta.min[2]) * exag) + Math.hypot(t[0], t[1], t[2]);
    const near = Math.max(d * 0.01, d - reach * 2);
    const far = d + reach * 2;
    const a = (far + near) / (near - far), c = (2 * far * near) / (near - far);
    const px = 1 / tx, py = 1 / ty;
    const tr = -(rx * ex + ry * ey + rz * ez);
    const tq = -(qx * ex + qy * ey + qz * ez);
    const tb = -(bx * ex + by * ey + bz * ez);
    // Column-major: column j holds the image of axis j.
    mvp[0] = px * rx; mvp[1] = py * qx; mvp[2] = a * bx; mvp[3] = -bx;
    mvp[4] = px * ry; mvp[5] = py * qy; mvp[6] = a * by; mvp[7] = -by;
    mvp[8] = px * rz; mvp[9] = py * qz; mvp[10] = a * bz; mvp[11] = -bz;
    mvp[12] = px * tr; mvp[13] = py * tq; mvp[14] = a * tb + c; mvp[15] = -tb;
  }

  // Frames drawn by mesh, and what the last one drew.
  state.coarseFrames = 0;
  state.fullFrames = 0;
  state.drawn = 0;
  state.drewCoarse = false;
  canvas.dataset.lod = "full";

  // Draws a frame: the coarse mesh when `coarse` and there is one, else the full one.
  function draw(coarse) {
    const t0 = performance.now();
    const useCoarse = coarse === true && coarseBuffer !== null;
    matrices();
    gl.viewport(0, 0, canvas.width, canvas.height);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.uniformMatrix4fv(u.uMvp, false, mvp);
    gl.uniform1f(u.uExag, exag);
    gl.uniform4f(u.uLine, 0, 0, 0, 0);
    gl.enable(gl.POLYGON_OFFSET_FILL);
    const n = useCoarse ? nCoarseIndices : nTriangleIndices;
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, useCoarse ? coarseBuffer : triangleBuffer);
    gl.drawElements(gl.TRIANGLES, n, gl.UNSIGNED_INT, 0);
    gl.disable(gl.POLYGON_OFFSET_FILL);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, segmentBuffer);
    if (nRingIndices > 0) {
      gl.uniform4f(u.uLine, RING[0], RING[1], RING[2], 1);
      gl.drawElements(gl.LINES, nRingIndices, gl.UNSIGNED_INT, 0);
    }
    if (nBreaklineIndices > 0) {
      gl.uniform4f(u.uLine, BREAKLINE[0], BREAKLINE[1], BREAKLINE[2], 1);
      gl.drawElements(gl.LINES, nBreaklineIndices, gl.UNSIGNED_INT, nRingIndices * 4);
    }
    state.frames++;
    if (useCoarse) state.coarseFrames++;
    else state.fullFrames++;
    state.drawn = n / 3;
    if (useCoarse !== state.drewCoarse) {
      state.drewCoarse = useCoarse;
      canvas.dataset.lod = useCoarse ? "coarse" : "full";
    }
    state.timing.lastDrawMs = performance.now() - t0;
  }

  // While the view moves (`moving`) frames draw the coarse mesh; `idle` ends that once
  // no input came for IDLE_MS and no frame is waiting, and asks for a full frame.
  let pending = false;
  let moving = false;
  let lastInput = 0;
  let idleTimer = 0;
  state.moving = false;
  function frame() {
    pending = false;
    draw(moving);
  }
  function redraw() {
    if (!pending) {
      pending = true;
      requestAnimationFrame(frame);
    }
  }
  function idle() {
    idleTimer = 0;
    const wait = lastInput + IDLE_MS - performance.now();
    if (wait > 0 || pending) {
      idleTimer = setTimeout(idle, Math.max(wait, 20));
      return;
    }
    moving = false;
    state.moving = false;
    redraw();
  }
  // A redraw for input that moves the view.
  function moved() {
    if (coarseBuffer !== null) {
      lastInput = performance.now();
      moving = true;
      state.moving = true;
      if (!idleTimer) idleTimer = setTimeout(idle, IDLE_MS);
    }
    redraw();
  }

  function resize() {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(canvas.clientWidth * dpr));
    const h = Math.max(1, Math.round(canvas.clientHeight * dpr));
    if (canvas.width !== w || canvas.height !== h) {
      canvas.width = w;
      canvas.height = h;
      return true;
    }
    return false;
  }

  // Input.
  let drag = null;
  let untouched = true;
  canvas.addEventListener("pointerdown", (ev) => {
    drag = { x: ev.clientX, y: ev.clientY, pan: ev.shiftKey || ev.button === 2 };
    canvas.setPointerCapture(ev.pointerId);
    canvas.classList.add("dragging");
  });
  canvas.addEventListener("pointermove", (ev) => {
    if (!drag) return;
    const dx = ev.clientX - drag.x, dy = ev.clientY - drag.y;
    drag.x = ev.clientX;
    drag.y = ev.clientY;
    untouched = false;
    if (drag.pan) {
      const scale = (2 * cam.dist * Math.tan(FOV_Y / 2)) / Math.max(canvas.clientHeight, 1);
      const cy = Math.cos(cam.yaw), sy = Math.sin(cam.yaw);
      const sp = Math.max(Math.sin(cam.pitch), 0.2);
      cam.target[0] += (dx * sy - (dy * cy) / sp) * scale;
      cam.target[1] += (-dx * cy - (dy * sy) / sp) * scale;
    } else {
      cam.yaw -= dx * 0.006;
      cam.pitch = Math.min(Math.max(cam.pitch + dy * 0.006, 0.05), 1.5607);
    }
    moved();
  });
  const endDrag = () => {
    drag = null;
    canvas.classList.remove("dragging");
  };
  canvas.addEventListener("pointerup", endDrag);
  canvas.addEventListener("pointercancel", endDrag);
  canvas.addEventListener("contextmenu", (ev) => ev.preventDefault());
  canvas.addEventListener("wheel", (ev) => {
    ev.preventDefault();
    const lines = ev.deltaMode === 1 ? 16 : ev.deltaMode === 2 ? 400 : 1;
    const f = Math.exp(ev.deltaY * lines * 0.0015);
    cam.dist = Math.min(Math.max(cam.dist * f, cam.fitDist * 0.01), cam.fitDist * 20);
    untouched = false;
    moved();
  }, { passive: false });
  canvas.addEventListener("dblclick", () => {
    untouched = true;
    fit();
    moved();
  });
  slider.addEventListener("input", () => {
    exag = sliderExag();
    state.exaggeration = exag;
    showExag();
    moved();
  });
  window.addEventListener("resize", () => {
    if (resize()) {
      if (untouched) fit();
      moved();
    }
  });

  // The legend.
  function count(n) {
    return String(n).replace(/\B(?=(\d{3})+(?!\d))/g, ",");
  }
  function swatch(colour, label, line) {
    const row = document.createElement("div");
    row.className = "row";
    const s = document.createElement("span");
    s.className = line ? "swatch line" : "swatch";
    s.style.background = css(colour);
    const t = document.createElement("span");
    t.textContent = label;
    row.append(s, t);
    return row;
  }
  function css(c) {
    return "rgb(" + c.map((x) => Math.round(x * 255)).join(",") + ")";
  }
  function legend() {
    document.getElementById("title").textContent = meta.name;
    const water = meta.triangles - meta.landTriangles;
    let text = count(meta.points) + " points, " + count(meta.landTriangles) + " triangles";
    if (water > 0) text += " (+ " + count(water) + " water)";
    if (meta.rings > 0) text += ", " + count(meta.rings) + " rings";
    if (meta.breaklines > 0) text += ", " + count(meta.breaklines) + " breaklines";
    if (meta.added > 0) text += ", " + count(meta.added) + " added points";
    if (meta.crs) text += "; " + meta.crs;
    document.getElementById("counts").textContent = text;
    const box = document.getElementById("legend");
    if (hasRelief) {
      const row = document.createElement("div");
      row.className = "row";
      const bar = document.createElement("span");
      bar.className = "bar";
      bar.style.background = "linear-gradient(to right, " +
        STOPS.map(([h, c]) => css(c) + " " + h * 100 + "%").join(", ") + ")";
      const t = document.createElement("span");
      t.textContent = "height";
      row.append(bar, t);
      const ends = document.createElement("div");
      ends.className = "ends";
      for (const z of [meta.zMin, meta.zMax]) {
        const e = document.createElement("span");
        e.textContent = String(Number(z.toPrecision(5)));
        ends.append(e);
      }
      box.append(row, ends);
    } else {
      box.append(swatch(FLAT_LAND, meta.hasZ ? "land (flat)" : "land (no z)"));
    }
    if (water > 0) box.append(swatch(WATER, "water (islets)"));
    if (nRingIndices > 0) box.append(swatch(RING, "rings", true));
    if (nBreaklineIndices > 0) box.append(swatch(BREAKLINE, "breaklines", true));
    document.getElementById("note").textContent = meta.note || "";
    slider.disabled = !hasRelief;
    showExag();
  }

  // Times n frames turning once around, each waited for (a one-pixel read); of the
  // coarse mesh when `coarse`.
  state.bench = function (n, coarse) {
    const yaw = cam.yaw;
    const t0 = performance.now();
    for (let i = 0; i < n; i++) {
      cam.yaw = yaw + (2 * Math.PI * (i + 1)) / n;
      draw(coarse);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    }
    cam.yaw = yaw;
    redraw();
    return (performance.now() - t0) / n;
  };

  state.redraw = redraw;
  // Draws one frame now, of the coarse mesh when `coarse` (for tests); waits for the
  // frames drawn so far to be finished (a one-pixel read).
  state.draw = (coarse) => draw(coarse);
  state.finish = () => gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
  legend();
  resize();
  fit();
  draw(false);
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
  state.exaggeration = exag;
  state.timing.firstFrameMs = performance.now();
  state.ready = true;
})();
