// hexa-pin's design explorer: the front (plotly), the robot (meshcat's viewer), the scores,
// the margins and the plane maps of one design, linked. Data come from the page (static) or
// from the explorer's server (live: sliders re-score on the compiled kernel).
(function () {
  "use strict";
  const DATA = JSON.parse(document.getElementById("explorer-data").textContent);
  const FRONT = DATA.front;
  const LIVE = DATA.mode === "live";
  const DEG = Math.PI / 180;
  const UNITS = {universal_joint: "deg", spherical_joint: "deg", rod_clearance: "m",
                 arm_clearance: "m"};
  const state = {
    rank: null, panel: null, gamma: null, pose: FRONT.pose_centre.slice(), dims: null,
    sweepTimer: null, inflight: false, queued: false,
    latencies: [], lastServerMs: null, updates: 0, followed: 0, shown: null, last: null,
  };
  window.hexaExplorer = state;  // read by the browser tests

  const $ = (id) => document.getElementById(id);
  $("title").textContent = "hexa-pin explore";
  $("subtitle").textContent = FRONT.run + " · " + FRONT.points.length + " designs · " +
    FRONT.layout + " arms, mode " + FRONT.mode + (LIVE ? " · live" : " · static page");

  if (FRONT.points.length === 0) {
    $("main").innerHTML = '<div id="empty">The front of <code>' + escapeHtml(FRONT.run) +
      "</code> holds no designs: the run found no feasible design. Nothing to explore.</div>";
    state.empty = true;
    return;
  }

  // ---- meshcat -------------------------------------------------------------------------
  const viewer = new MeshCat.Viewer($("scene"));
  state.viewer = viewer;
  // meshcat sizes its canvas to the window's height by default; this pane is shorter
  const pane = $("scene");
  const ownSize = viewer.set_3d_pane_size.bind(viewer);
  viewer.set_3d_pane_size = (w, h) => ownSize(w === undefined ? pane.offsetWidth : w,
                                             h === undefined ? pane.offsetHeight : h);
  new ResizeObserver(() => viewer.set_3d_pane_size()).observe(pane);
  function bytes(b64) {
    const bin = atob(b64);
    const out = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
    return out;
  }
  // one scene for the run, links 1 m long and plates 1 m in radius: each design scales them
  for (const c of DATA.scene) viewer.handle_command_bytearray(bytes(c));
  function setVisible(on) {
    viewer.handle_command({type: "set_property", path: "/meshcat/hexa", property: "visible",
                           value: on});
  }
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                           a[0] * b[1] - a[1] * b[0]];
  const unit = (a) => { const n = Math.hypot(a[0], a[1], a[2]); return [a[0] / n, a[1] / n, a[2] / n]; };
  // 4x4 column-major (three.js) from axes and origin
  const frame = (x, y, z, t) => [x[0], x[1], x[2], 0, y[0], y[1], y[2], 0, z[0], z[1], z[2], 0,
                                 t[0], t[1], t[2], 1];
  // meshcat's cylinder runs along its y axis, centred, 1 m long: put it on a -> b
  function segment(a, b) {
    const d = sub(b, a);
    const y = unit(d);
    const ref = Math.abs(y[2]) < 0.9 ? [0, 0, 1] : [1, 0, 0];
    const x = unit(cross(y, ref));
    return frame(x, d, cross(x, y), [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2]);
  }
  const translation = (p) => frame([1, 0, 0], [0, 1, 0], [0, 0, 1], p);
  // a plate (a cylinder along y, radius 1 m) of radius r in the plane normal to R's z axis:
  // R Rx(90°), its radial axes scaled by r
  function disc(x, R, r) {
    const col = (j, s) => [s * R[0][j], s * R[1][j], s * R[2][j]];
    return frame(col(0, r), col(2, 1), col(1, -r), x);
  }
  const IDENTITY = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
  function showPose(joints) {
    if (!joints) { setVisible(false); return; }
    setVisible(true);
    const set = (name, m) => viewer.handle_command({type: "set_transform",
                                                    path: "/meshcat/hexa/" + name, matrix: m});
    const dims = state.dims;
    set("base", disc([0, 0, -dims.t / 2], IDENTITY, dims.r_B));
    for (let i = 0; i < 6; i++) {
      const k = i + 1;
      set("hinge_" + k, translation(dims.B[i]));
      set("arm_" + k, segment(dims.B[i], joints.U[i]));
      set("rod_" + k, segment(joints.U[i], joints.P[i]));
      set("ujoint_" + k, translation(joints.U[i]));
      set("sjoint_" + k, translation(joints.P[i]));
    }
    set("platform", disc(joints.x, joints.R, dims.r_P));
    state.shown = joints;
  }
  function stopSweep() {
    if (state.sweepTimer !== null) clearInterval(state.sweepTimer);
    state.sweepTimer = null;
    $("sweep-button").textContent = FRONT.motion;
  }
  function startSweep() {
    const frames = (state.panel && state.panel.sweep || []).filter((f) => f !== null);
    if (!frames.length || state.gamma === null) return;
    let k = 0;
    state.sweepTimer = setInterval(() => { showPose(frames[k]); k = (k + 1) % frames.length; },
                                   1000 / 30);
    $("sweep-button").textContent = "stop";
  }
  $("sweep-button").textContent = FRONT.motion;
  $("sweep-button").onclick = () => (state.sweepTimer === null ? startSweep() : stopSweep());

  // ---- front ---------------------------------------------------------------------------
  const frontDiv = $("front");
  const frontFig = DATA.front_figure;
  Plotly.newPlot(frontDiv, frontFig.data, Object.assign({}, frontFig.layout, {autosize: true}),
                 {responsive: true, displaylogo: false});
  const trace = (meta) => frontFig.data.findIndex((t) => t.meta === meta);
  frontDiv.on("plotly_click", (ev) => {
    const p = ev.points[0];
    if (p.data.meta === "front") choose(p.customdata[0]);
  });
  function mark(meta, x, y) {
    Plotly.restyle(frontDiv, {x: [x === null ? [] : [x]], y: [y === null ? [] : [y]]},
                   [trace(meta)]);
  }

  // ---- maps ----------------------------------------------------------------------------
  const mapsDiv = $("maps");
  const mapsFig = DATA.maps_figure;
  Plotly.newPlot(mapsDiv, mapsFig.data, mapsFig.layout, {responsive: true, displaylogo: false});
  function showMaps(maps) {
    const z = [0, 1, 2].map((k) => maps.inv_kJ[k]).concat([0, 1, 2].map((k) => maps.inv_kM[k]));
    Plotly.restyle(mapsDiv, {z: z}, [0, 1, 2, 3, 4, 5]);  // the same planes: x, y stay
    $("maps-title").textContent = "Plane maps of 1/k_J and 1/k_M" + (maps.note || "");
  }

  // ---- numbers -------------------------------------------------------------------------
  function escapeHtml(s) {
    return String(s).replace(/[&<>"]/g, (c) => ({"&": "&amp;", "<": "&lt;", ">": "&gt;",
                                                  '"': "&quot;"}[c]));
  }
  // the value in full in data-value (what the tests compare), rounded in the text
  function cell(key, value, shown) {
    return '<td class="num" data-key="' + key + '" data-value="' + value + '">' +
      escapeHtml(shown) + "</td>";
  }
  function showScores(s, where) {
    const rows = [["η_J (mean 1/k_J)", "eta_J", s.eta_J], ["η_M (mean 1/k_M)", "eta_M", s.eta_M]];
    if (s.min_inv_kJ !== undefined) {
      rows.push(["min 1/k_J", "min_inv_kJ", s.min_inv_kJ], ["max 1/k_J", "max_inv_kJ", s.max_inv_kJ],
                ["min 1/k_M", "min_inv_kM", s.min_inv_kM], ["max 1/k_M", "max_inv_kM", s.max_inv_kM]);
    }
    if (s.local && s.local.inv_kJ !== undefined) {
      rows.push(["1/k_J at the pose", "pose_inv_kJ", s.local.inv_kJ],
                ["1/k_M at the pose", "pose_inv_kM", s.local.inv_kM]);
    }
    for (const [k, v] of Object.entries(s.extras || {})) rows.push([k, k, v]);
    $("scores").innerHTML = rows.map((r) => "<tr><td>" + r[0] + "</td>" +
      cell(r[1], r[2], typeof r[2] === "number" ? r[2].toPrecision(5) : r[2]) + "</tr>").join("");
    $("scores-title").textContent = "Scores of " + where;
  }
  function showMargins(margins, failing, binding) {
    const rows = Object.entries(margins).map(([k, v]) => {
      const unit = UNITS[k] || "";
      const shown = unit === "deg" ? v / DEG : v;
      const cls = failing.includes(k) ? "fails" : (k === binding ? "binding" : "");
      const tag = failing.includes(k) ? "fails" : (k === binding ? "binding" : "holds");
      return '<tr class="' + cls + '"><td>' + k + "</td>" +
        cell("margin:" + k, v, shown.toPrecision(5) + " " + unit) + "<td>" + tag + "</td></tr>";
    });
    $("margins").innerHTML = rows.join("");
  }
  function status(ok, text) {
    $("status").className = ok ? "ok" : "bad";
    $("status").textContent = text;
  }
  function verdict(failing, binding) {
    return failing.length ? "infeasible: " + failing.join(", ") + " fail" + (failing.length > 1 ? "" : "s")
      : "feasible; binding constraint: " + binding;
  }

  // ---- a design of the front -----------------------------------------------------------
  async function panelOf(rank) {
    if (!LIVE) return DATA.panels[String(rank)];
    const r = await fetch("api/design?rank=" + rank, {headers: {"X-Hexa-Token": DATA.token}});
    return r.json();
  }
  async function choose(rank) {
    stopSweep();
    const panel = await panelOf(rank);
    if (!panel) return;
    state.rank = rank;
    state.panel = panel;
    state.gamma = panel.gamma.slice();
    state.pose = FRONT.pose_centre.slice();
    state.dims = panel.dims;
    showPose(panel.sweep[0]);
    const s = panel.summary;
    showScores(Object.assign({extras: panel.extras}, s), "design " + rank + " of the front");
    showMargins(s.margins, s.failing, panel.binding);
    status(s.feasible, verdict(s.failing, panel.binding));
    showMaps(panel.maps);
    const point = FRONT.points.find((q) => q.rank === rank);
    if (FRONT.eta_axes) mark("selected", s.eta_J, s.eta_M);
    else mark("selected", point.xy[0], point.xy[1]);  // the run's objectives, as recorded
    mark("live", null, null);
    syncSliders();
    showExport();
    $("scene-title").textContent = "The robot: design " + rank;
    $("scene-note").textContent = "γ = [" + state.gamma.map((v) => v.toPrecision(5)).join(", ") + "]";
    state.updates += 1;
  }

  // ---- sliders (live) ------------------------------------------------------------------
  const STEPS = 1000;
  function slider(parent, name, unit, lo, hi, onInput) {
    const row = document.createElement("div");
    row.className = "slider";
    row.innerHTML = "<label>" + name + "</label><input type=range min=0 max=" + STEPS +
      " step=1><span class=num></span>";
    parent.appendChild(row);
    const input = row.querySelector("input");
    const out = row.querySelector("span");
    input.dataset.name = name;
    input.disabled = !LIVE;
    const value = () => lo + (hi - lo) * Number(input.value) / STEPS;
    input.addEventListener("input", () => { out.textContent = value().toPrecision(5) + " " + unit;
                                            onInput(value()); });
    return {set: (v) => { input.value = String(Math.round((v - lo) / (hi - lo) * STEPS));
                          out.textContent = v.toPrecision(5) + " " + unit; }};
  }
  const gammaSliders = FRONT.gamma_names.map((n, i) => slider(
    $("gamma-sliders"), n, FRONT.gamma_units[i], FRONT.gamma_lower[i], FRONT.gamma_upper[i],
    (v) => { state.gamma[i] = v; request(); }));
  const poseSliders = FRONT.pose_names.map((n, i) => slider(
    $("pose-sliders"), n, FRONT.pose_units[i], FRONT.pose_lower[i], FRONT.pose_upper[i],
    (v) => { state.pose[i] = v; request(); }));
  function syncSliders() {
    state.gamma.forEach((v, i) => gammaSliders[i].set(v));
    state.pose.forEach((v, i) => poseSliders[i].set(v));
  }
  $("sliders-note").innerHTML = LIVE
    ? "Each move re-scores the design over the run's workspace on the compiled kernel."
    : "This static page holds the front's designs only: the sliders and the export button " +
      "need Python, so they work in the live page, <code>hexa-pin explore " +
      escapeHtml(FRONT.run) + "</code>.";
  $("reset-button").disabled = !LIVE;
  $("reset-button").onclick = () => { if (state.rank !== null) choose(state.rank); };

  // A move re-scores on the server, then redraws the robot, the scores and the margins at
  // once (the latency measured: from the move to the frame that shows them); the maps and the
  // front's marker, slower to redraw, follow once the sliders rest (MAPS_QUIET_MS).
  const MAPS_QUIET_MS = 120;
  let started = 0;
  let mapsTimer = null;
  function request() {
    stopSweep();
    if (!started) started = performance.now();
    if (state.inflight) { state.queued = true; return; }
    send();
  }
  async function send() {
    state.inflight = true;
    const t0 = started;
    started = 0;
    let res = null;
    try {
      const r = await fetch("api/score", {
        method: "POST", headers: {"X-Hexa-Token": DATA.token, "Content-Type": "application/json"},
        body: JSON.stringify({gamma: state.gamma, pose: state.pose}),
      });
      res = await r.json();
      apply(res);
    } finally {
      requestAnimationFrame(() => {
        state.latencies.push(performance.now() - t0);
        $("latency").textContent = "re-scored and redrawn in " +
          state.latencies[state.latencies.length - 1].toFixed(0) + " ms (server " +
          (state.lastServerMs || 0).toFixed(0) + " ms)";
        state.inflight = false;
        if (state.queued) {
          state.queued = false;
          if (!started) started = performance.now();
          send();
        } else if (res) {
          clearTimeout(mapsTimer);
          mapsTimer = setTimeout(() => { if (!state.inflight) follow(res); }, MAPS_QUIET_MS);
        }
      });
    }
  }
  async function follow(res) {
    if (res.design_error) { mark("live", null, null); return; }
    if (res.xy) mark("live", res.xy[0], res.xy[1]);  // its values of the front's objectives
    else mark("live", null, null);  // unmeasured: it fails the paper's constraints
    const r = await fetch("api/maps", {
      method: "POST", headers: {"X-Hexa-Token": DATA.token, "Content-Type": "application/json"},
      body: JSON.stringify({gamma: res.gamma}),
    });
    const got = await r.json();
    if (got.maps && !state.inflight) showMaps(got.maps);
    state.followed += 1;
  }
  function apply(res) {
    state.lastServerMs = res.server_ms;
    state.updates += 1;
    state.last = res;
    $("scene-title").textContent = "The robot: slider design";
    $("scene-note").textContent = "γ = [" + res.gamma.map((v) => v.toPrecision(5)).join(", ") + "]";
    if (res.design_error) {
      setVisible(false);
      status(false, "no such design: " + res.design_error);
      return;
    }
    state.dims = res.dims;
    showScores(res, "the slider design (compiled kernel)");
    showMargins(res.margins, res.failing, res.binding);
    if (res.joints) {
      showPose(res.joints);
      status(res.feasible, verdict(res.failing, res.binding));
    } else {
      showPose(null);
      status(false, "not drawn: " + res.pose_error + (res.failing.length ? "; " +
             verdict(res.failing, res.binding) : ""));
    }
    state.panel = null;
    showExport();
  }

  // ---- description package -------------------------------------------------------------
  function showExport() {
    const rank = state.panel ? state.rank : null;
    const name = rank !== null ? "hexa_rank" + rank + "_description" : "hexa_custom_description";
    if (!LIVE) {
      $("export").innerHTML = "<h2 style='margin-top:8px'>Description package</h2><code>hexa-pin " +
        "export-urdf --from " + escapeHtml(FRONT.run) + " --rank " + rank + " --package " + name +
        "</code>";
      return;
    }
    $("export").innerHTML = "<h2 style='margin-top:8px'>Description package</h2>" +
      "<input id=export-dir size=34 value='" + name + "'> <label><input type=checkbox " +
      "id=export-force> --force</label> <button id=export-button type=button>export</button>" +
      "<div id=export-result class=note></div>";
    $("export-button").onclick = async () => {
      const r = await fetch("api/export", {
        method: "POST", headers: {"X-Hexa-Token": DATA.token, "Content-Type": "application/json"},
        body: JSON.stringify({gamma: state.gamma, rank: rank, folder: $("export-dir").value,
                              force: $("export-force").checked}),
      });
      const res = await r.json();
      $("export-result").textContent = res.message;
      $("export-result").dataset.ok = String(res.ok);
    };
  }

  choose(DATA.first);
})();
