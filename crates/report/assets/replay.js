// gaitlab walk replay: draws a recorded walk on a 2D canvas, no library and
// no network. The report embeds the data as JSON (id "gaitlab-replays"): per
// replay the robot's geoms (boxes, spheres, capsules, cylinders, ellipsoids
// on bodies) and every body's pose (position, quaternion w x y z) per frame.
//
// Rendering: each geom is tessellated once into polygons in its own frame;
// per frame the polygons are posed, back faces culled, the rest sorted far to
// near and filled with flat Lambert shading (painter's algorithm: enough for
// a few thousand faces of convex parts). The scene is turned so that gravity
// points down, which shows a ramp (gravity rotated about the lateral axis)
// as a tilted floor. Shadows are the robot's faces projected onto the floor
// along gravity.
(function () {
  'use strict';

  const source = document.getElementById('gaitlab-replays');
  const canvas = document.getElementById('replay-canvas');
  if (!source || !canvas) return;
  const replays = JSON.parse(source.textContent);
  if (!replays.length) return;
  const ctx = canvas.getContext('2d');
  const ui = {
    select: document.getElementById('replay-select'),
    play: document.getElementById('replay-play'),
    scrub: document.getElementById('replay-scrub'),
    speed: document.getElementById('replay-speed'),
    follow: document.getElementById('replay-follow'),
    clock: document.getElementById('replay-clock'),
    outcome: document.getElementById('replay-outcome'),
  };

  // ---- vectors and quaternions ([w, x, y, z]) ----
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => Math.sqrt(dot(a, a));
  const unit = (a) => { const n = norm(a); return n > 0 ? scale(a, 1 / n) : [0, 0, 0]; };
  function qmul(a, b) {
    return [
      a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
      a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
      a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
      a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ];
  }
  function qrot(q, v) {
    // v + 2w(u × v) + 2u × (u × v), u = vector part
    const u = [q[1], q[2], q[3]];
    const t = scale(cross(u, v), 2);
    return add(add(v, scale(t, q[0])), cross(u, t));
  }
  // The rotation taking direction a onto direction b (unit vectors).
  function qbetween(a, b) {
    const c = dot(a, b);
    if (c < -0.999999) {
      const axis = unit(Math.abs(a[0]) < 0.9 ? cross(a, [1, 0, 0]) : cross(a, [0, 1, 0]));
      return [0, axis[0], axis[1], axis[2]];
    }
    const axis = cross(a, b);
    const q = [1 + c, axis[0], axis[1], axis[2]];
    const n = Math.sqrt(dot4(q, q));
    return q.map((x) => x / n);
  }
  const dot4 = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];

  // ---- tessellation: polygons in the geom's frame ----
  function ring(radius, z, n) {
    const points = [];
    for (let i = 0; i < n; i++) {
      const a = (2 * Math.PI * i) / n;
      points.push([radius * Math.cos(a), radius * Math.sin(a), z]);
    }
    return points;
  }
  function boxFaces(hx, hy, hz) {
    const v = (sx, sy, sz) => [sx * hx, sy * hy, sz * hz];
    return [
      [v(1, -1, -1), v(1, 1, -1), v(1, 1, 1), v(1, -1, 1)],
      [v(-1, -1, -1), v(-1, -1, 1), v(-1, 1, 1), v(-1, 1, -1)],
      [v(-1, 1, -1), v(-1, 1, 1), v(1, 1, 1), v(1, 1, -1)],
      [v(-1, -1, -1), v(1, -1, -1), v(1, -1, 1), v(-1, -1, 1)],
      [v(-1, -1, 1), v(1, -1, 1), v(1, 1, 1), v(-1, 1, 1)],
      [v(-1, -1, -1), v(-1, 1, -1), v(1, 1, -1), v(1, -1, -1)],
    ];
  }
  // A band of quads between consecutive rings.
  function bands(rings) {
    const faces = [];
    for (let k = 0; k + 1 < rings.length; k++) {
      const a = rings[k], b = rings[k + 1], n = a.length;
      for (let i = 0; i < n; i++) {
        const j = (i + 1) % n;
        faces.push([a[i], a[j], b[j], b[i]]);
      }
    }
    return faces;
  }
  // Latitude rings of a sphere from polar angle `from` to `to`, shifted by z0.
  function sphereRings(r, from, to, steps, n, z0) {
    const rings = [];
    for (let k = 0; k <= steps; k++) {
      const p = from + ((to - from) * k) / steps;
      rings.push(ring(Math.max(r * Math.sin(p), 1e-6), z0 + r * Math.cos(p), n));
    }
    return rings;
  }
  function segments(size) {
    return size < 0.008 ? 6 : 12;
  }
  function geomFaces(g) {
    const [a, b, c] = g.size;
    switch (g.shape) {
      case 'box':
        return boxFaces(a, b, c);
      case 'sphere':
        return bands(sphereRings(a, 0, Math.PI, segments(a) / 2, segments(a), 0));
      case 'ellipsoid':
        return bands(sphereRings(1, 0, Math.PI, 6, 12, 0)).map((f) => f.map((p) => [p[0] * a, p[1] * b, p[2] * c]));
      case 'cylinder': {
        const n = segments(a);
        return bands([ring(a, -b, n), ring(a, b, n)]).concat([ring(a, b, n), ring(a, -b, n).reverse()]);
      }
      case 'capsule': {
        const n = segments(a);
        const top = sphereRings(a, 0, Math.PI / 2, 3, n, b);
        const bottom = sphereRings(a, Math.PI / 2, Math.PI, 3, n, -b);
        return bands(top.concat(bottom));
      }
      default:
        return [];
    }
  }

  // ---- scene ----
  function prepare(replay) {
    const down = unit(replay.gravity);
    // Turn the world so gravity points to −z: a ramp becomes a tilted floor.
    const align = norm(replay.gravity) > 0 ? qbetween(down, [0, 0, -1]) : [1, 0, 0, 0];
    const parts = [];
    let floor = null;
    for (const g of replay.geoms) {
      if (g.shape === 'plane') {
        if (!floor && g.body === null) floor = { pos: g.pos, normal: qrot(g.quat, [0, 0, 1]) };
        continue;
      }
      const [r, gr, b] = g.rgba;
      if (g.rgba[3] < 0.05) continue;
      const faces = geomFaces(g);
      parts.push({ body: g.body, pos: g.pos, quat: g.quat, faces, color: [r, gr, b] });
    }
    // The robot's height above the floor at the start (its geoms' tops,
    // bounded by a sphere each): sets the camera distance and the floor's
    // tile size, so a 0.45-m and a 1-m robot both fill the view.
    const floorAt = floor || { pos: [0, 0, 0], normal: [0, 0, 1] };
    let top = 0.1;
    for (const part of parts) {
      const body = bodyPose(replay, 0, part.body);
      const centre = add(body.pos, qrot(body.quat, part.pos));
      const radius = Math.max(...part.faces.flat().map(norm));
      top = Math.max(top, dot(sub(centre, floorAt.pos), unit(floorAt.normal)) + radius);
    }
    const tile = top > 1.2 ? 0.5 : top > 0.6 ? 0.25 : 0.1;
    return { replay, align, floor: floorAt, down, parts, size: top, tile };
  }

  const scenes = replays.map(prepare);
  const state = {
    scene: scenes[0],
    time: 0,
    playing: false,
    speed: 1,
    follow: true,
    azimuth: -1.25, // radians from +x: the camera is at the robot's right (−y), a little ahead, so the walk goes left to right
    elevation: 0.32,
    distance: 2.6 * scenes[0].size,
    target: null,
    lastTick: null,
    drawnFaces: 0,
    robotBox: null,
    frame: 0,
  };

  function frameAt(replay, t) {
    const times = replay.times;
    let lo = 0, hi = times.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  // World point of a part's local point in frame `f`, in the aligned frame.
  function bodyPose(replay, f, body) {
    if (body === null) return { pos: [0, 0, 0], quat: [1, 0, 0, 0] };
    const p = replay.poses[f][body];
    return { pos: [p[0], p[1], p[2]], quat: [p[3], p[4], p[5], p[6]] };
  }

  function camera(width, height) {
    const s = state;
    const eyeOffset = [
      s.distance * Math.cos(s.elevation) * Math.cos(s.azimuth),
      s.distance * Math.cos(s.elevation) * Math.sin(s.azimuth),
      s.distance * Math.sin(s.elevation),
    ];
    const eye = add(s.target, eyeOffset);
    const forward = unit(sub(s.target, eye));
    const right = unit(cross(forward, [0, 0, 1]));
    const up = cross(right, forward);
    const focal = 0.9 * Math.min(width, height) / Math.tan(0.5);
    return {
      eye,
      forward,
      project(p) {
        const d = sub(p, eye);
        const z = dot(d, forward);
        return { x: width / 2 + (focal * dot(d, right)) / z, y: height / 2 - (focal * dot(d, up)) / z, z };
      },
    };
  }

  const LIGHT = unit([0.35, -0.45, 0.82]);
  const NEAR = 0.02;

  function shade(color, n) {
    const lambert = Math.max(0, dot(n, LIGHT));
    const k = 0.38 + 0.62 * lambert;
    const c = color.map((x) => Math.round(Math.min(1, x * k) * 255));
    return `rgb(${c[0]},${c[1]},${c[2]})`;
  }

  const shadowCanvas = document.createElement('canvas');

  function draw() {
    const scene = state.scene, replay = scene.replay;
    const width = canvas.width, height = canvas.height;
    const f = frameAt(replay, state.time);
    state.frame = f;
    const align = (p) => qrot(scene.align, p);

    // Camera target: the followed body (smoothed while playing), or where
    // it started.
    const followed = bodyPose(replay, f, replay.follow).pos;
    const goal = align(state.follow ? followed : bodyPose(replay, 0, replay.follow).pos);
    const smooth = state.follow && state.playing && state.target;
    state.target = smooth ? add(state.target, scale(sub(goal, state.target), 0.25)) : goal;
    const cam = camera(width, height);

    ctx.fillStyle = '#eef1f4';
    ctx.fillRect(0, 0, width, height);

    // Floor: checker tiles on the floor plane around the target.
    const floorPoint = scene.floor.pos, floorNormal = unit(scene.floor.normal);
    const centre = sub(followed, scale(floorNormal, dot(sub(followed, floorPoint), floorNormal)));
    const tile = scene.tile, reach = Math.ceil((3 * scene.size) / tile) + 4;
    const ex = unit(cross([0, 1, 0], floorNormal)), ey = unit(cross(floorNormal, ex));
    const tiles = [];
    const i0 = Math.floor(dot(centre, ex) / tile), j0 = Math.floor(dot(centre, ey) / tile);
    for (let i = i0 - reach; i < i0 + reach; i++) {
      for (let j = j0 - reach; j < j0 + reach; j++) {
        const corner = (a, b) => align(add(add(floorPoint, scale(ex, a * tile)), scale(ey, b * tile)));
        const quad = [corner(i, j), corner(i + 1, j), corner(i + 1, j + 1), corner(i, j + 1)].map(cam.project);
        if (quad.some((p) => p.z < NEAR)) continue;
        tiles.push({ quad, z: quad.reduce((s, p) => s + p.z, 0) / 4, dark: (i + j) & 1 });
      }
    }
    tiles.sort((a, b) => b.z - a.z);
    for (const t of tiles) {
      const fade = Math.max(0, Math.min(1, (t.z - 2.5 * scene.size) / (5 * scene.size)));
      const base = t.dark ? [196, 203, 210] : [222, 227, 232];
      const c = base.map((x) => Math.round(x + (238 - x) * fade));
      fillPolygon(ctx, t.quad, `rgb(${c[0]},${c[1]},${c[2]})`);
    }
    // The intended path: the line along +x through the start.
    const start = bodyPose(replay, 0, replay.follow).pos;
    const along = (x) => cam.project(align([x, start[1], 0]));
    ctx.strokeStyle = 'rgba(60,70,80,0.55)';
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    let first = true;
    for (let x = Math.floor(centre[0]) - 3; x <= Math.floor(centre[0]) + 3; x += 0.25) {
      const p = along(x);
      if (p.z < NEAR) { first = true; continue; }
      if (first) ctx.moveTo(p.x, p.y); else ctx.lineTo(p.x, p.y);
      first = false;
    }
    ctx.stroke();

    // Pose every part; collect visible faces and shadows.
    const faces = [];
    const shadows = [];
    const g = scene.down;
    for (const part of scene.parts) {
      const body = bodyPose(replay, f, part.body);
      const quat = qmul(body.quat, part.quat);
      const origin = add(body.pos, qrot(body.quat, part.pos));
      const centreWorld = origin;
      for (const face of part.faces) {
        const world = face.map((p) => add(origin, qrot(quat, p)));
        // Shadow: along gravity onto the floor plane.
        const along = dot(g, floorNormal);
        if (Math.abs(along) > 1e-6) {
          shadows.push(world.map((p) => cam.project(align(sub(p, scale(g, dot(sub(p, floorPoint), floorNormal) / along))))));
        }
        let n = unit(cross(sub(world[1], world[0]), sub(world[2], world[0])));
        const mid = scale(world.reduce((s, p) => add(s, p), [0, 0, 0]), 1 / world.length);
        if (dot(n, sub(mid, centreWorld)) < 0) n = scale(n, -1);
        const alignedMid = align(mid), alignedNormal = align(n);
        if (dot(alignedNormal, sub(alignedMid, cam.eye)) >= 0) continue; // back face
        const screen = world.map((p) => cam.project(align(p)));
        if (screen.some((p) => p.z < NEAR)) continue;
        faces.push({ screen, z: dot(sub(alignedMid, cam.eye), cam.forward), fill: shade(part.color, alignedNormal) });
      }
    }
    // Shadows: drawn opaque off screen (so overlaps do not darken), then blended once.
    shadowCanvas.width = width;
    shadowCanvas.height = height;
    const sctx = shadowCanvas.getContext('2d');
    for (const s of shadows) {
      if (s.some((p) => p.z < NEAR)) continue;
      fillPolygon(sctx, s, '#1e2530');
    }
    ctx.globalAlpha = 0.22;
    ctx.drawImage(shadowCanvas, 0, 0);
    ctx.globalAlpha = 1;

    faces.sort((a, b) => b.z - a.z);
    const box = [Infinity, Infinity, -Infinity, -Infinity];
    for (const face of faces) {
      fillPolygon(ctx, face.screen, face.fill, true);
      for (const p of face.screen) {
        box[0] = Math.min(box[0], p.x); box[1] = Math.min(box[1], p.y);
        box[2] = Math.max(box[2], p.x); box[3] = Math.max(box[3], p.y);
      }
    }
    state.drawnFaces = faces.length;
    state.robotBox = box;

    // Heads-up text.
    const duration = replay.times[replay.times.length - 1] || 0;
    ctx.fillStyle = '#1d2733';
    ctx.font = '15px sans-serif';
    ctx.fillText(replay.title, 12, 22);
    ctx.fillText(`t = ${replay.times[f].toFixed(2)} s of ${duration.toFixed(2)} s`, 12, 42);
    ctx.fillStyle = '#5b6672';
    ctx.fillText(`floor tiles ${scene.tile} m`, 12, height - 12);
    ui.clock.textContent = `${replay.times[f].toFixed(2)} s`;
    ui.scrub.value = String(f);
  }

  function fillPolygon(context, points, fill, edge) {
    context.beginPath();
    context.moveTo(points[0].x, points[0].y);
    for (let i = 1; i < points.length; i++) context.lineTo(points[i].x, points[i].y);
    context.closePath();
    context.fillStyle = fill;
    context.fill();
    if (edge) {
      // A hairline of the same colour closes the seams between faces.
      context.strokeStyle = fill;
      context.lineWidth = 0.6;
      context.stroke();
    }
  }

  // ---- playback and controls ----
  function duration() {
    const t = state.scene.replay.times;
    return t[t.length - 1] || 0;
  }
  function tick(now) {
    if (!state.playing) return;
    if (state.lastTick !== null) {
      state.time += ((now - state.lastTick) / 1000) * state.speed;
      if (state.time > duration()) state.time = 0; // loop
    }
    state.lastTick = now;
    draw();
    requestAnimationFrame(tick);
  }
  function setPlaying(playing) {
    state.playing = playing;
    state.lastTick = null;
    ui.play.textContent = playing ? 'Pause' : 'Play';
    if (playing) requestAnimationFrame(tick);
  }
  function choose(index) {
    state.scene = scenes[index];
    state.time = 0;
    state.target = null;
    state.distance = 2.6 * state.scene.size;
    const replay = state.scene.replay;
    // Also when called from a script: the list shows the walk drawn.
    ui.select.value = String(index);
    ui.scrub.max = String(replay.times.length - 1);
    ui.outcome.textContent = replay.outcome;
    draw();
  }

  replays.forEach((r, i) => {
    const option = document.createElement('option');
    option.value = String(i);
    option.textContent = r.title;
    ui.select.appendChild(option);
  });
  ui.select.addEventListener('change', () => choose(Number(ui.select.value)));
  ui.play.addEventListener('click', () => setPlaying(!state.playing));
  ui.scrub.addEventListener('input', () => {
    state.time = state.scene.replay.times[Number(ui.scrub.value)] || 0;
    state.target = null;
    draw();
  });
  ui.speed.addEventListener('change', () => { state.speed = Number(ui.speed.value) || 1; });
  ui.follow.addEventListener('change', () => { state.follow = ui.follow.checked; state.target = null; draw(); });

  // Drag to orbit, wheel to zoom, double click to reset the view.
  let drag = null;
  canvas.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY }; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    state.azimuth -= (e.clientX - drag.x) * 0.01;
    state.elevation = Math.max(-0.1, Math.min(1.45, state.elevation + (e.clientY - drag.y) * 0.01));
    drag = { x: e.clientX, y: e.clientY };
    if (!state.playing) draw();
  });
  canvas.addEventListener('pointerup', () => { drag = null; });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    state.distance = Math.max(0.3, Math.min(8, state.distance * Math.exp(e.deltaY * 0.001)));
    if (!state.playing) draw();
  }, { passive: false });
  canvas.addEventListener('dblclick', () => {
    Object.assign(state, { azimuth: -1.25, elevation: 0.32, distance: 2.6 * state.scene.size });
    if (!state.playing) draw();
  });

  // For tests and curious readers: what the last frame drew.
  window.gaitlabReplay = {
    stats: () => ({
      replays: replays.length,
      frame: state.frame,
      drawnFaces: state.drawnFaces,
      // Where the robot landed on the canvas, pixels: [left, top, right, bottom].
      robotBox: state.robotBox,
      canvas: [canvas.width, canvas.height],
    }),
    choose,
    seek: (t) => { state.time = t; state.target = null; draw(); },
  };
  choose(0);
})();
