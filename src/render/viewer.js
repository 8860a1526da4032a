// The plan viewer of render/html.hpp: reads the scene from the JSON block #ctap-data and animates
// every run in it with three.js (inlined before this script). z is up; times in seconds.
window.addEventListener("error", (e) => { document.title = "ctap viewer error: " + e.message; });
(function () {
  "use strict";
  const data = JSON.parse(document.getElementById("ctap-data").textContent);
  const S = data.scenario;
  const nA = S.n_aerial, nG = S.n_ground, nC = nA + nG;
  const palette = [0x1f77b4, 0xd62728, 0x2ca02c, 0x9467bd, 0xff7f0e, 0x17becf, 0x8c564b, 0xe377c2];
  const css = (c) => "#" + c.toString(16).padStart(6, "0");

  // --- renderer, camera, lights, ground
  const view = document.getElementById("view");
  // a browser without WebGL (none, or turned off) gets a message where the 3D view would be
  let renderer = null;
  try {
    const probe = document.createElement("canvas");
    if (probe.getContext("webgl2") || probe.getContext("webgl"))
      renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    renderer = null;
  }
  if (!renderer) {
    view.innerHTML =
      '<div style="padding:2em;font:16px sans-serif;max-width:40em">' +
      "<b>No 3D view: this browser offers no WebGL</b> (it may be turned off, or hardware " +
      "acceleration disabled). Open the page in a browser with WebGL, or draw the run with " +
      "<code>ctap plan --svg FILE</code> (top and side views) or <code>--png FILE</code>.</div>";
    document.title += " (no WebGL)";
    document.body.dataset.webgl = "none";
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf5f6f8);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 500);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 0.85));
  const sun = new THREE.DirectionalLight(0xffffff, 0.55);
  sun.position.set(3, -4, 8);
  scene.add(sun);

  // bounds of everything drawn: workspace floor, obstacles, paths
  const lo = new THREE.Vector3(Infinity, Infinity, Infinity);
  const hi = new THREE.Vector3(-Infinity, -Infinity, -Infinity);
  const grow = (p) => { lo.min(new THREE.Vector3(p[0], p[1], p[2])); hi.max(new THREE.Vector3(p[0], p[1], p[2])); };
  S.anchors.forEach(grow);
  grow(S.start);
  grow(S.target);
  data.runs.forEach((r) => r.executed.platform.forEach(grow));
  data.runs.forEach((r) => r.executed.aerial.forEach((u) => u.forEach(grow)));
  const floorZ = Math.min(0, S.workspace.min[2]);
  const span = Math.max(hi.x - lo.x, hi.y - lo.y, 1.0);
  const grid = new THREE.GridHelper(Math.ceil(span + 2), Math.ceil(span + 2) * 2, 0xb8bec6, 0xdde1e6);
  grid.rotation.x = Math.PI / 2;
  grid.position.set((lo.x + hi.x) / 2, (lo.y + hi.y) / 2, floorZ);
  scene.add(grid);

  // --- obstacles (boxes by their bottom centre and size, or convex meshes), each moving at S.velocity
  // and by its own motion: a constant velocity, or a path of offsets at times (linear between them,
  // still after the last)
  const offsetAt = (o, t) => {
    const d = [S.velocity[0] * t, S.velocity[1] * t, S.velocity[2] * t];
    if (o.velocity) for (let c = 0; c < 3; ++c) d[c] += o.velocity[c] * t;
    if (o.path && o.path.length) {
      let t0 = 0, a = [0, 0, 0], b = o.path[o.path.length - 1].offset, f = 1;
      for (const w of o.path) {
        if (t < w.t) {
          b = w.offset;
          f = (t - t0) / (w.t - t0);
          break;
        }
        t0 = w.t;
        a = w.offset;
      }
      for (let c = 0; c < 3; ++c) d[c] += a[c] + (b[c] - a[c]) * f;
    }
    return d;
  };
  const obstacles = [];
  const obstacleMaterial = new THREE.MeshStandardMaterial({ color: 0x8a97a8, roughness: 0.8, transparent: true, opacity: 0.82 });
  S.obstacles.forEach((o) => {
    let geometry;
    const base = new THREE.Vector3();
    if (o.size) {
      geometry = new THREE.BoxGeometry(o.size[0], o.size[1], o.size[2]);
      base.set(o.center[0], o.center[1], o.center[2] + o.size[2] / 2);
    } else {
      const pos = [];
      o.faces.forEach((f) => f.forEach((i) => pos.push(o.vertices[i][0], o.vertices[i][1], o.vertices[i][2])));
      geometry = new THREE.BufferGeometry();
      geometry.setAttribute("position", new THREE.Float32BufferAttribute(pos, 3));
      geometry.computeVertexNormals();
      obstacleMaterial.side = THREE.DoubleSide;
    }
    const mesh = new THREE.Mesh(geometry, obstacleMaterial);
    mesh.add(new THREE.LineSegments(new THREE.EdgesGeometry(geometry), new THREE.LineBasicMaterial({ color: 0x56606c })));
    mesh.position.copy(base);
    scene.add(mesh);
    obstacles.push({ mesh: mesh, base: base, motion: o });
    grow([base.x, base.y, base.z + (o.size ? o.size[2] / 2 : 0)]);
  });

  // --- anchors and target
  S.anchors.forEach((a) => {
    const m = new THREE.Mesh(new THREE.CylinderGeometry(0.04, 0.06, 0.08, 16), new THREE.MeshStandardMaterial({ color: 0x333333 }));
    m.rotation.x = Math.PI / 2;
    m.position.set(a[0], a[1], a[2] + 0.04);
    scene.add(m);
  });
  const target = new THREE.Mesh(new THREE.SphereGeometry(Math.max(S.reach_tolerance, 0.02), 20, 12),
    new THREE.MeshBasicMaterial({ color: 0x2ca02c, wireframe: true }));
  target.position.set(S.target[0], S.target[1], S.target[2]);
  scene.add(target);

  // --- runs: platform, UAVs, cables, paths
  const line = (points, color, dashed) => {
    const g = new THREE.BufferGeometry().setFromPoints(points.map((p) => new THREE.Vector3(p[0], p[1], p[2])));
    const m = dashed ? new THREE.LineDashedMaterial({ color: color, dashSize: 0.05, gapSize: 0.035 })
                     : new THREE.LineBasicMaterial({ color: color });
    const l = new THREE.Line(g, m);
    if (dashed) l.computeLineDistances();
    return l;
  };
  const runs = data.runs.map((r, k) => {
    const color = palette[k % palette.length];
    const group = new THREE.Group();
    const platform = new THREE.Mesh(new THREE.SphereGeometry(Math.max(S.radii.platform, 0.03), 20, 14),
      new THREE.MeshStandardMaterial({ color: color }));
    group.add(platform);
    const uavs = [];
    for (let i = 0; i < nA; ++i) {
      const u = new THREE.Mesh(new THREE.SphereGeometry(Math.max(0.5 * S.radii.uav, 0.04), 18, 12),
        new THREE.MeshStandardMaterial({ color: color, roughness: 0.4 }));
      uavs.push(u);
      group.add(u);
    }
    const cables = [];
    for (let c = 0; c < nC; ++c) {
      const g = new THREE.BufferGeometry();
      g.setAttribute("position", new THREE.Float32BufferAttribute([0, 0, 0, 0, 0, 0], 3));
      const l = new THREE.Line(g, new THREE.LineBasicMaterial({ color: 0x444444 }));
      cables.push(l);
      group.add(l);
    }
    const path = line(r.executed.platform, color, false);
    group.add(path);
    const planned = r.planned ? line(r.planned.platform, color, true) : null;
    if (planned) scene.add(planned);
    scene.add(group);
    return { data: r, color: color, group: group, platform: platform, uavs: uavs, cables: cables, planned: planned };
  });

  // --- time: linear interpolation in a run's samples
  const end = (tr) => (tr && tr.t.length ? tr.t[tr.t.length - 1] : 0);
  const duration = Math.max(0.1, ...data.runs.map((r) => Math.max(end(r.executed), end(r.planned))));
  const sampleAt = (tr, time) => {
    const t = tr.t, n = t.length;
    if (n === 0) return null;
    if (time <= t[0]) return { i: 0, j: 0, w: 0 };
    if (time >= t[n - 1]) return { i: n - 1, j: n - 1, w: 0 };
    let a = 0, b = n - 1;
    while (b - a > 1) { const m = (a + b) >> 1; if (t[m] <= time) a = m; else b = m; }
    return { i: a, j: b, w: (time - t[a]) / (t[b] - t[a]) };
  };
  const lerp3 = (p, q, w) => [p[0] + w * (q[0] - p[0]), p[1] + w * (q[1] - p[1]), p[2] + w * (q[2] - p[2])];
  // a cable's colour from its tension against its rating: grey slack, green to amber up to the
  // planning fraction, orange to the overload limit (1.1 x), red over it
  const tensionColor = (tension, c) => {
    const rating = S.ratings[c];
    if (tension < 0.5 * S.tension_min) return new THREE.Color(0xb0b0b0);
    const r = tension / rating;
    if (r > 1.1) return new THREE.Color(0xd62728);
    if (r > 0.9) return new THREE.Color(0xff7f0e);
    return new THREE.Color(0x2ca02c).lerp(new THREE.Color(0xe6b800), Math.min(1, r / 0.9));
  };

  function place(run, time) {
    // the motion shown: as executed in the simulation, or as planned (offline planners)
    const tr = animatePlan.checked && run.data.planned ? run.data.planned : run.data.executed;
    const s = sampleAt(tr, time);
    if (!s) return;
    const p = lerp3(tr.platform[s.i], tr.platform[s.j], s.w);
    run.platform.position.set(p[0], p[1], p[2]);
    const ends = [];
    for (let i = 0; i < nA; ++i) {
      const a = lerp3(tr.aerial[i][s.i], tr.aerial[i][s.j], s.w);
      run.uavs[i].position.set(a[0], a[1], a[2]);
      ends.push(a);
    }
    S.anchors.forEach((a) => ends.push(a));
    for (let c = 0; c < nC; ++c) {
      const pos = run.cables[c].geometry.attributes.position;
      pos.setXYZ(0, p[0], p[1], p[2]);
      pos.setXYZ(1, ends[c][0], ends[c][1], ends[c][2]);
      pos.needsUpdate = true;
      const T = tr.tensions.length ? tr.tensions[c][s.i] + s.w * (tr.tensions[c][s.j] - tr.tensions[c][s.i]) : 0;
      run.cables[c].material.color.copy(tensionColor(T, c));
    }
  }

  // --- the side panel: runs (shown, and which one the tension plots follow), tension plots
  let selected = 0;
  const legend = document.getElementById("runs");
  runs.forEach((run, k) => {
    const row = document.createElement("div");
    row.className = "run";
    const r = run.data;
    row.innerHTML = '<label><input type="checkbox" checked> <span class="swatch" style="background:' + css(run.color) + '"></span> ' +
      r.label + '</label> <span class="' + (r.success ? "ok" : "bad") + '">' + r.status + "</span>" +
      ' <label class="pick"><input type="radio" name="sel"' + (k === 0 ? " checked" : "") + "> tensions</label>";
    const [show, pick] = row.querySelectorAll("input");
    show.addEventListener("change", () => { run.group.visible = show.checked; if (run.planned) run.planned.visible = show.checked && showPlan.checked; });
    pick.addEventListener("change", () => { selected = k; drawPlots(); });
    legend.appendChild(row);
  });
  const showPlan = document.getElementById("plan");
  const animatePlan = document.getElementById("animate-plan");
  // page.html#plan opens moving as planned, with the planned paths shown
  if (location.hash === "#plan") animatePlan.checked = showPlan.checked = true;
  showPlan.addEventListener("change", () => runs.forEach((r) => { if (r.planned) r.planned.visible = showPlan.checked && r.group.visible; }));
  runs.forEach((r) => { if (r.planned) r.planned.visible = showPlan.checked; });

  const plots = document.getElementById("plots");
  const canvases = [];
  for (let c = 0; c < nC; ++c) {
    const div = document.createElement("div");
    div.className = "plot";
    div.innerHTML = '<div class="name">' + (c < nA ? "aerial " + c : "ground " + (c - nA)) + " [N]</div>";
    const cv = document.createElement("canvas");
    cv.width = 340;
    cv.height = 70;
    div.appendChild(cv);
    plots.appendChild(div);
    canvases.push(cv);
  }
  function drawPlots(time) {
    const run = runs[selected].data, tr = run.executed, pl = run.planned;
    for (let c = 0; c < nC; ++c) {
      const cv = canvases[c], g = cv.getContext("2d"), W = cv.width, H = cv.height, m = 4;
      g.clearRect(0, 0, W, H);
      const rating = S.ratings[c];
      let top = 1.15 * rating;
      if (tr.tensions.length) top = Math.max(top, ...tr.tensions[c]);
      const x = (t) => m + (W - 2 * m) * t / duration, y = (v) => H - m - (H - 2 * m) * v / top;
      const hline = (v, color, dash) => { g.strokeStyle = color; g.setLineDash(dash); g.beginPath(); g.moveTo(m, y(v)); g.lineTo(W - m, y(v)); g.stroke(); };
      g.lineWidth = 1;
      hline(rating, "#ff7f0e", [4, 3]);
      hline(1.1 * rating, "#d62728", [2, 2]);
      hline(0, "#999", []);
      g.setLineDash([]);
      const curve = (t, v, color, dash) => {
        if (!v || !v.length) return;
        g.strokeStyle = color; g.setLineDash(dash); g.lineWidth = 1.5; g.beginPath();
        t.forEach((ti, k) => (k ? g.lineTo(x(ti), y(v[k])) : g.moveTo(x(ti), y(v[k]))));
        g.stroke();
      };
      if (pl && pl.tensions.length) curve(pl.t, pl.tensions[c], "#aaaaaa", [3, 2]);
      if (tr.tensions.length) curve(tr.t, tr.tensions[c], css(runs[selected].color), []);
      if (time !== undefined) { g.setLineDash([]); g.strokeStyle = "#000"; g.lineWidth = 1; g.beginPath(); g.moveTo(x(time), m); g.lineTo(x(time), H - m); g.stroke(); }
    }
  }

  // --- play, pause, scrub
  const slider = document.getElementById("time");
  const label = document.getElementById("clock");
  const play = document.getElementById("play");
  const speed = document.getElementById("speed");
  slider.max = duration.toFixed(2);
  let time = 0, playing = true, last = null, frames = 0;
  play.addEventListener("click", () => { playing = !playing; play.textContent = playing ? "pause" : "play"; last = null; });
  slider.addEventListener("input", () => { time = parseFloat(slider.value); });

  // --- camera: look at the middle of everything, from the front-left and above
  const mid = lo.clone().add(hi).multiplyScalar(0.5);
  const size = hi.clone().sub(lo).length();
  camera.position.set(mid.x - 0.5 * size, mid.y - 0.7 * size, mid.z + 0.45 * size);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(mid);
  controls.update();

  function resize() {
    const w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  }
  window.addEventListener("resize", resize);
  resize();

  function frame(now) {
    if (playing) {
      if (last !== null) time += (now - last) / 1000 * parseFloat(speed.value);
      if (time > duration + 1.0) time = 0;  // a second's rest at the end, then again
      slider.value = Math.min(time, duration).toFixed(2);
    }
    last = now;
    const t = Math.min(time, duration);
    label.textContent = t.toFixed(1) + " / " + duration.toFixed(1) + " s";
    obstacles.forEach((o) => {
      const d = offsetAt(o.motion, t);
      o.mesh.position.set(o.base.x + d[0], o.base.y + d[1], o.base.z + d[2]);
    });
    runs.forEach((r) => place(r, t));
    drawPlots(t);
    renderer.render(scene, camera);
    document.body.dataset.frames = String(++frames);
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);
})();
