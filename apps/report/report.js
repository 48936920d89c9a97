// The stridemap report page: draws everything from the JSON document the command inlines
// (the script element "stridemap-data", written by apps/commands_report.cpp): the verdict and stability report
// with the accuracy of each figure, the walker animated over its limit cycle (3D for biped3d with an
// orbiting camera, planar otherwise), phase portraits, torques, multipliers on the unit circle, and the
// sections of included output folders. Hand-written canvas drawing, no libraries, no network.
(function () {
  "use strict";
  const data = JSON.parse(document.getElementById("stridemap-data").textContent);
  const R = data.report;
  const root = document.getElementById("report");
  // Okabe-Ito: distinguishable with the common colour-vision deficiencies.
  const C = { blue: "#0072B2", orange: "#E69F00", green: "#009E73", red: "#D55E00", purple: "#CC79A7",
              sky: "#56B4E9", yellow: "#F0E442", black: "#000000", grey: "#888888" };
  const PALETTE = [C.blue, C.orange, C.green, C.red, C.purple, C.sky, C.black];
  const figures = [];  // every canvas drawn, for the page's own check (window.stridemapReport)
  const torqueSeries = [];  // the torque panels' series names, likewise

  // ---------- small DOM helpers ----------
  function el(tag, attrs, ...kids) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === "class") e.className = v; else if (k === "text") e.textContent = v; else e.setAttribute(k, v);
    }
    for (const k of kids) if (k !== null && k !== undefined) e.append(k);
    return e;
  }
  function table(head, rows, errCols) {
    const t = el("table");
    t.append(el("tr", {}, ...head.map((h) => el("th", { text: h }))));
    for (const r of rows)
      t.append(el("tr", {}, ...r.map((c, i) => el("td", { text: c, class: errCols && errCols.includes(i) ? "err" : "" }))));
    return el("div", { class: "tablewrap" }, t);  // a wide table scrolls, the page does not
  }
  function section(title, parent) {
    const s = el("section");
    s.append(el("h2", { text: title }));
    (parent || root).append(s);
    return s;
  }

  // ---------- numbers: the digits that hold ----------
  // With an error estimate e, a value is shown to the decimal of e's leading digit (at most 12).
  function withError(v, e) {
    if (!(e > 0)) return fix(v, 10);
    const d = Math.min(12, Math.max(0, Math.ceil(-Math.log10(e))));
    return fix(v, d);
  }
  function fix(v, d) { const s = v.toFixed(d); return v >= 0 && !s.startsWith("-") ? "+" + s : s; }
  function sci(v) { return v === 0 ? "0" : v.toExponential(1); }
  function num(v, p) { return Number.isInteger(v) ? String(v) : Number(v).toPrecision(p || 6); }
  const isRate = (n) => n.startsWith("qd") || n.endsWith("_dot");
  const scaled = R.model === "simplest_walker";
  const unitOf = (n) => (isRate(n) ? (scaled ? "rad per sqrt(l/g)" : "rad/s") : "rad");
  const lengthUnit = scaled ? "l" : "m", timeUnit = scaled ? "sqrt(l/g)" : "s";

  // ---------- a 2D plot on a canvas, with axes, legend below the data, hover ----------
  function Plot(parent, opts) {
    const fig = el("div", { class: "figure" });
    const canvas = el("canvas", { id: opts.id || "" });
    const tip = el("div", { class: "tooltip" });
    fig.append(canvas, tip);
    if (opts.caption) fig.append(el("div", { class: "caption", text: opts.caption }));
    parent.append(fig);
    const W = opts.width || 520, H = opts.height || 340, dpr = window.devicePixelRatio || 1;
    canvas.width = W * dpr; canvas.height = H * dpr; canvas.style.maxWidth = W + "px";
    canvas.style.aspectRatio = W + " / " + H;
    const g = canvas.getContext("2d");
    g.scale(dpr, dpr);
    const series = opts.series.filter((s) => s.x.length > 0);
    const tx = (v) => (opts.xlog ? Math.log10(v) : v), ty = (v) => (opts.ylog ? Math.log10(v) : v);
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (const s of series)
      for (let i = 0; i < s.x.length; ++i) {
        const a = tx(s.x[i]), b = ty(s.y[i]);
        if (!isFinite(a) || !isFinite(b)) continue;
        x0 = Math.min(x0, a); x1 = Math.max(x1, a); y0 = Math.min(y0, b); y1 = Math.max(y1, b);
      }
    for (const [k, v] of Object.entries(opts.range || {})) {
      if (k === "x0") x0 = Math.min(x0, tx(v)); if (k === "x1") x1 = Math.max(x1, tx(v));
      if (k === "y0") y0 = Math.min(y0, ty(v)); if (k === "y1") y1 = Math.max(y1, ty(v));
    }
    if (!isFinite(x0)) { x0 = 0; x1 = 1; y0 = 0; y1 = 1; }
    if (x1 - x0 < 1e-12) { x0 -= 0.5; x1 += 0.5; }
    if (y1 - y0 < 1e-12) { y0 -= 0.5; y1 += 0.5; }
    const px = (x1 - x0) * 0.04, py = (y1 - y0) * 0.06;
    x0 -= px; x1 += px; y0 -= py; y1 += py;
    g.font = "12px system-ui, sans-serif";
    const legendLayout = [];  // [x, row] of each labelled series, entries as wide as their text
    {
      let x = 0, row = 0;
      for (const s of series) {
        if (!s.label) continue;
        const w = 36 + g.measureText(s.label).width;
        if (x > 0 && x + w > W - 78) { x = 0; ++row; }
        legendLayout.push([x, row]); x += w;
      }
    }
    const legendRows = legendLayout.length ? legendLayout[legendLayout.length - 1][1] + 1 : 0;
    const M = { l: 64, r: 14, t: opts.title ? 24 : 10, b: 44 + 16 * legendRows };
    const pw = W - M.l - M.r, ph = H - M.t - M.b;
    if (opts.equal) {  // same scale on both axes (the unit circle stays round)
      const sx = pw / (x1 - x0), sy = ph / (y1 - y0);
      if (sx > sy) { const c = (x0 + x1) / 2, h = pw / sy / 2; x0 = c - h; x1 = c + h; }
      else { const c = (y0 + y1) / 2, h = ph / sx / 2; y0 = c - h; y1 = c + h; }
    }
    const X = (v) => M.l + ((tx(v) - x0) / (x1 - x0)) * pw, Y = (v) => M.t + ph - ((ty(v) - y0) / (y1 - y0)) * ph;
    g.fillStyle = "#fff"; g.fillRect(0, 0, W, H);
    g.font = "12px system-ui, sans-serif";
    // ticks and grid
    function ticks(a, b, log) {
      if (log) {  // decades, and 2 and 5 (or every digit) between them when the axis spans few decades
        const out = [], ms = b - a > 4 ? [1] : b - a > 1.5 ? [1, 2, 5] : [1, 2, 3, 4, 5, 6, 7, 8, 9];
        for (let k = Math.floor(a); k <= Math.ceil(b); ++k)
          for (const m of ms) { const v = k + Math.log10(m); if (v >= a && v <= b) out.push(v); }
        return out;
      }
      const step = Math.pow(10, Math.floor(Math.log10((b - a) / 5)));
      const m = [1, 2, 5, 10].find((f) => (b - a) / (f * step) <= 7) * step;
      const out = []; for (let v = Math.ceil(a / m) * m; v <= b + 1e-12 * m; v += m) out.push(Math.abs(v) < 1e-12 * m ? 0 : v);
      return out;
    }
    const label = (v, log) => (log ? String(+Math.pow(10, v).toPrecision(3)) : String(+v.toPrecision(6)));
    g.strokeStyle = "#e6e6e6"; g.fillStyle = "#333"; g.lineWidth = 1;
    g.textAlign = "center"; g.textBaseline = "top";
    for (const v of ticks(x0, x1, opts.xlog)) {
      const xx = M.l + ((v - x0) / (x1 - x0)) * pw;
      g.beginPath(); g.moveTo(xx, M.t); g.lineTo(xx, M.t + ph); g.stroke();
      g.fillText(label(v, opts.xlog), xx, M.t + ph + 4);
    }
    g.textAlign = "right"; g.textBaseline = "middle";
    for (const v of opts.noYTicks ? [] : ticks(y0, y1, opts.ylog)) {
      const yy = M.t + ph - ((v - y0) / (y1 - y0)) * ph;
      g.beginPath(); g.moveTo(M.l, yy); g.lineTo(M.l + pw, yy); g.stroke();
      g.fillText(label(v, opts.ylog), M.l - 4, yy);
    }
    g.strokeStyle = "#333"; g.strokeRect(M.l, M.t, pw, ph);
    g.textAlign = "center"; g.textBaseline = "top";
    g.fillText(opts.xlabel || "", M.l + pw / 2, M.t + ph + 20);
    g.save(); g.translate(14, M.t + ph / 2); g.rotate(-Math.PI / 2); g.textBaseline = "middle";
    g.fillText(opts.ylabel || "", 0, 0); g.restore();
    if (opts.title) { g.font = "600 13px system-ui, sans-serif"; g.textBaseline = "top"; g.fillText(opts.title, M.l + pw / 2, 4); g.font = "12px system-ui, sans-serif"; }
    // data
    g.save(); g.beginPath(); g.rect(M.l, M.t, pw, ph); g.clip();
    if (opts.under) opts.under(g, X, Y);
    const hover = [];
    for (const s of series) {
      g.strokeStyle = s.color || C.blue; g.fillStyle = s.color || C.blue; g.lineWidth = s.width || 1.6;
      g.setLineDash(s.dash ? [6, 4] : []);
      if (s.line !== false) {
        g.beginPath();
        let pen = false;
        for (let i = 0; i < s.x.length; ++i) {
          if (s.breaks && s.breaks[i]) pen = false;
          const a = X(s.x[i]), b = Y(s.y[i]);
          if (!isFinite(a) || !isFinite(b)) { pen = false; continue; }
          if (pen) g.lineTo(a, b); else g.moveTo(a, b);
          pen = true;
        }
        g.stroke();
      }
      g.setLineDash([]);
      if (s.marker) for (let i = 0; i < s.x.length; ++i) marker(g, s.marker, X(s.x[i]), Y(s.y[i]), s.color, s.size);
      for (let i = 0; i < s.x.length; ++i)
        if (s.hover !== false) hover.push([X(s.x[i]), Y(s.y[i]), s.info ? s.info(i) : (s.label || "") + "\n" +
          (opts.xname || "x") + " = " + num(s.x[i]) + "\n" + (opts.yname || "y") + " = " + num(s.y[i])]);
    }
    if (opts.over) opts.over(g, X, Y);
    g.restore();
    // legend, below the axes (never over the data)
    let ly = H - 16 * legendRows - 4, n = 0;
    for (const s of series) {
      if (!s.label) continue;
      const cx = 64 + legendLayout[n][0], cy = ly + legendLayout[n][1] * 16;
      g.strokeStyle = s.color || C.blue; g.fillStyle = s.color || C.blue; g.lineWidth = 2;
      if (s.line !== false) { g.setLineDash(s.dash ? [6, 4] : []); g.beginPath(); g.moveTo(cx, cy + 7); g.lineTo(cx + 22, cy + 7); g.stroke(); g.setLineDash([]); }
      if (s.marker) marker(g, s.marker, cx + 11, cy + 7, s.color, s.size);
      g.fillStyle = "#222"; g.textAlign = "left"; g.textBaseline = "middle"; g.fillText(s.label, cx + 28, cy + 7);
      ++n;
    }
    canvas.addEventListener("mousemove", (ev) => {
      const r = canvas.getBoundingClientRect(), mx = ((ev.clientX - r.left) / r.width) * W, my = ((ev.clientY - r.top) / r.height) * H;
      let best = null, bd = 100;
      for (const h of hover) { const d = (h[0] - mx) ** 2 + (h[1] - my) ** 2; if (d < bd) { bd = d; best = h; } }
      if (!best) { tip.style.display = "none"; return; }
      tip.textContent = best[2].trim(); tip.style.display = "block";
      tip.style.left = (ev.clientX - fig.getBoundingClientRect().left + 12) + "px";
      tip.style.top = (ev.clientY - fig.getBoundingClientRect().top + 12) + "px";
    });
    canvas.addEventListener("mouseleave", () => { tip.style.display = "none"; });
    figures.push(canvas);
    return { canvas, X, Y };
  }
  function marker(g, kind, x, y, color, size) {
    const r = size || 4;
    g.strokeStyle = color; g.fillStyle = color; g.lineWidth = 1.6;
    g.beginPath();
    if (kind === "dot") { g.arc(x, y, r, 0, 2 * Math.PI); g.fill(); }
    else if (kind === "ring") { g.arc(x, y, r + 1.5, 0, 2 * Math.PI); g.stroke(); }
    else if (kind === "square") { g.rect(x - r, y - r, 2 * r, 2 * r); g.fill(); }
    else if (kind === "cross") { g.moveTo(x - r, y - r); g.lineTo(x + r, y + r); g.moveTo(x - r, y + r); g.lineTo(x + r, y - r); g.stroke(); }
    else if (kind === "diamond") { g.moveTo(x, y - r - 2); g.lineTo(x + r + 2, y); g.lineTo(x, y + r + 2); g.lineTo(x - r - 2, y); g.closePath(); g.fill(); }
  }

  // ---------- header, verdict ----------
  const P = data.provenance;
  root.append(el("h1", { text: "stridemap report: " + R.model + " (" + R.map + " map, " + R.steps_per_map + " step" + (R.steps_per_map > 1 ? "s" : "") + ")" }));
  root.append(el("div", { class: "sub", text: "config " + P.config + " (" + P.config_hash + ")" + (P.overrides.length ? ", --set " + P.overrides.join(" --set ") : "") +
    "; stridemap " + P.stridemap_version + "; " + P.date }));
  const vclass = !R.converged ? "none" : R.stable ? "stable" : "unstable";
  const v = el("div", { class: "verdict " + vclass }, el("b", { text: "Verdict: " + R.verdict }), " \u2014 " + R.explanation);
  if (R.warning) v.append(el("div", { class: "warning", text: "Warning: " + R.warning }));
  root.append(v);
  const S = R.solver;
  root.append(el("div", { class: "sub", text: "solver: " + S.method + " shooting, residual " + sci(S.residual) + ", " + S.iterations +
    " iterations (" + S.reason + "); integrator " + S.integrator_method + ", rtol " + sci(S.integrator_rtol) + ", atol " + sci(S.integrator_atol) }));

  const cyc = data.cycle;
  if (R.converged && cyc && cyc.ok) drawGait();
  if (R.converged) stabilitySection();
  if (R.converged && cyc && cyc.ok) cycleFigures();
  for (const inc of data.includes) includedSection(inc);
  const tr = section("Text report (as printed by stridemap analyze)");
  tr.append(el("pre", { text: data.text_report }));
  root.append(el("footer", { text: "Written by stridemap report. Provenance: config " + P.config + ", " + P.config_hash + ", overrides: " +
    (P.overrides.length ? P.overrides.join(", ") : "none") + ", version " + P.stridemap_version + ", " + P.date + "." }));

  // ---------- the gait, animated ----------
  function drawGait() {
    const s = section("The gait over its limit cycle");
    const row = el("div", { class: "row" });
    const left = el("div", { class: "col", style: "flex: 2 1 560px" }), right = el("div", { class: "col" });
    row.append(left, right); s.append(row);
    const fig = el("div", { class: "figure" });
    const W = 720, H = 440, dpr = window.devicePixelRatio || 1;
    const canvas = el("canvas", { id: "animation" });
    canvas.width = W * dpr; canvas.height = H * dpr; canvas.style.maxWidth = W + "px"; canvas.style.aspectRatio = W + " / " + H;
    fig.append(canvas);
    const is3d = cyc.dimensions === 3;
    // a walker with limbs off the ground besides its swing limb rolls on spokes (the rimless wheel)
    const wheel = !!cyc.drawing && cyc.drawing.limb_parts.includes("idle");
    const play = el("button", { type: "button", id: "play", text: "pause" });
    const speed = el("select", { id: "speed" }, ...[0.1, 0.25, 0.5, 1, 2].map((x) => el("option", { value: x, text: x + "\u00d7" })));
    speed.value = "0.5";
    const scrub = el("input", { type: "range", id: "scrubber", min: 0, max: 1000, value: 0 });
    const clock = el("span", { id: "clock", text: "" });
    const orbit = el("input", { type: "checkbox", id: "orbit" }); orbit.checked = true;
    const controls = el("div", { class: "controls" }, play, el("label", {}, "speed ", speed), scrub, clock);
    if (is3d) controls.append(el("label", {}, orbit, " orbit camera"));
    fig.append(controls);
    fig.append(el("div", { class: "caption", text: (is3d ? "3D, perspective; drag to turn the camera. " : "Side view. ") +
      (wheel ? "The " + cyc.drawing.limb_parts.length + " spokes of the wheel: the one on the ground and the next to touch down in blue and orange " +
               "(they swap colours at each support change), those in the air grey; "
             : "Right leg blue, left leg orange; ") + "the stance foot is filled, earlier footprints stay on the ground; " +
      "the ground is drawn at its slope (" + num(cyc.slope, 3) + " rad). " +
      (is3d ? "A red ring at the hip: the hip is locked (Eqs. 19-21). " : "") +
      "Speed 1\u00d7 is real time" + (scaled ? " for a 1 m leg (time unit sqrt(l/g))." : ".") }));
    left.append(fig);
    // key figures of the gait
    const g = R.gait;
    right.append(el("h3", { text: "Gait" }));
    // rows of a term only where the controller has it (the planar walkers have neither); a lock column
    // where a step locks a joint (biped3d's hip lock, the kneed walker's knee strike)
    const terms = new Set((cyc.torques || []).flatMap((c) => c.terms));
    const figures = [
      ["step time", num(g.step_time_mean) + " " + timeUnit], ["stride time", num(g.stride_time) + " " + timeUnit],
      ["step length", num(g.step_length_mean) + " " + lengthUnit], ["speed", num(g.walking_speed) + " " + lengthUnit + "/" + timeUnit],
      ["events per map", String(g.events_per_map)]];
    if (terms.has("energy_feedback")) figures.push(["energy-feedback denominator crossings", String(g.ef_denominator_crossings)]);
    right.append(table(["figure", "value"], figures));
    right.append(el("h3", { text: "Steps of the map" }));
    const locks = g.steps.some((x) => x.hip_lock_time >= 0) || terms.has("hip_lock");
    const lockName = is3d ? "hip lock at" : "joint lock at";  // planar: the declared locking joint (a knee strike)
    right.append(table(["side", "duration [" + timeUnit + "]", "length [" + lengthUnit + "]"].concat(locks ? [lockName + " [" + timeUnit + "]"] : []),
      g.steps.map((x) => [x.side, num(x.duration), num(x.step_length)].concat(locks ? [x.hip_lock_time >= 0 ? num(x.hip_lock_time) : "none"] : []))));

    const ctx = canvas.getContext("2d"); ctx.scale(dpr, dpr);
    const T = cyc.duration, t = cyc.t, B = cyc.bodies, sl = cyc.slope;
    const cs = Math.cos(sl), sn = Math.sin(sl);
    // ground frame (x downhill along the slope, z its normal) -> world (horizontal forward, left, vertical up)
    const world = (p) => [p[0] * cs + p[2] * sn, p[1], -p[0] * sn + p[2] * cs];
    let az = -0.75, el3 = 0.32, playing = true, tau = 0, last = null, drag = null;
    const stepOf = (i) => cyc.step[i];
    function at(time) {  // interpolated sample at `time` (any time: strides repeat by a translation)
      const k = Math.floor(time / T), r = time - k * T;
      let lo = 0, hi = t.length - 1;
      while (hi - lo > 1) { const m = (lo + hi) >> 1; if (t[m] <= r) lo = m; else hi = m; }
      const f = t[hi] > t[lo] ? Math.min(1, Math.max(0, (r - t[lo]) / (t[hi] - t[lo]))) : 0;
      const same = stepOf(lo) === stepOf(hi);
      const off = [k * cyc.stride[0], k * cyc.stride[1], 0];
      const pos = {};
      for (const name of Object.keys(B)) {
        const a = B[name][lo], b = same ? B[name][hi] : a;
        pos[name] = [0, 1, 2].map((j) => a[j] + (b[j] - a[j]) * f + off[j]);
      }
      // the drawing's segments and joints (planar walkers, from the model's description), interpolated alike
      const mix = (a, b) => a.map((v, j) => (j % 3 === 0 ? v + off[0] : j % 3 === 1 ? v + off[1] : v) + ((same ? b[j] : v) - v) * f);
      const Dr = cyc.drawing;
      const limbs = Dr ? Dr.limbs[lo].map((a, n) => ({ seg: mix(a, Dr.limbs[hi][n]), part: Dr.limb_parts[n] })) : [];
      const joints = Dr ? Dr.joints[lo].map((a, n) => mix(a, Dr.joints[hi][n])) : [];
      return { pos, limbs, joints, i: lo, side: cyc.side[lo], locked: cyc.locked[lo], step: stepOf(lo) + k * (stepOf(t.length - 1) + 1) };
    }
    // footprints: the stance foot of every step so far
    const stepStarts = [];
    for (let i = 0; i < t.length; ++i) if (i === 0 || stepOf(i) !== stepOf(i - 1)) stepStarts.push(i);
    function footprints(time) {
      const k = Math.floor(time / T), out = [];
      for (let kk = Math.max(0, k - 2); kk <= k; ++kk)
        for (const i of stepStarts) {
          if (kk === k && t[i] > time - k * T) continue;
          const p = B.stance_foot[i];
          out.push({ p: [p[0] + kk * cyc.stride[0], p[1] + kk * cyc.stride[1], 0], side: cyc.side[i], step: stepOf(i) });
        }
      return out;
    }
    const legColor = (side) => (side > 0 ? C.blue : C.orange);
    // side view: 260 px per m (or l), less for a walker taller than about 1.2 (the rimless wheel's top
    // spoke reaches twice its length), so that it stays in the frame
    let tallest = 0;
    for (let i = 0; i < t.length; ++i) {
      const h = (p) => p[2] - B.stance_foot[i][2];
      tallest = Math.max(tallest, h(B.hip[i]));
      if (cyc.drawing) for (const l of cyc.drawing.limbs[i]) tallest = Math.max(tallest, h(l.slice(0, 3)), h(l.slice(3)));
    }
    const sideScale = Math.min(260, (0.72 * H) / Math.max(tallest, 1e-9));
    function draw(time) {
      const s = at(time);
      const hipW = world(s.pos.hip);
      const scale = is3d ? 300 : sideScale;
      ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, W, H);
      let proj;
      if (is3d) {
        const cx = hipW[0], cy = (s.pos.hip[1] + s.pos.swing_hip[1]) / 2, cz = 0.5;
        const ca = Math.cos(az), sa = Math.sin(az), ce = Math.cos(el3), se = Math.sin(el3), D = 4.0;
        proj = (p) => {
          const w = world(p), a = w[0] - cx, b = w[1] - cy, c = w[2] - cz;
          const x1 = a * ca + b * sa, y1 = -a * sa + b * ca;     // turn about the vertical
          const depth = y1 * ce - c * se, up = y1 * se + c * ce;  // tilt: the camera above, looking down
          const f = D / (D + depth);
          return [W / 2 + scale * x1 * f, H * 0.55 - scale * up * f];
        };
      } else {
        const cx = hipW[0];
        proj = (p) => { const w = world(p); return [W / 2 + scale * (w[0] - cx), H * 0.80 - scale * (w[2] - world(s.pos.stance_foot)[2]) ]; };
      }
      // the ground: a patch of the sloped plane z = 0 around the walker, with lines every 0.25 (m or l)
      const gx = Math.round(s.pos.hip[0] / 0.25) * 0.25, gy = 0;
      const span = 2.0, wy = is3d ? 0.9 : 0;
      ctx.fillStyle = "#efe9dc";
      const corners = [[gx - span, gy - wy, 0], [gx + span, gy - wy, 0], [gx + span, gy + wy, 0], [gx - span, gy + wy, 0]].map(proj);
      if (is3d) {
        ctx.beginPath(); corners.forEach((c, i) => (i ? ctx.lineTo(c[0], c[1]) : ctx.moveTo(c[0], c[1]))); ctx.closePath(); ctx.fill();
        ctx.strokeStyle = "#d3c9b3"; ctx.lineWidth = 1;
        for (let x = gx - span; x <= gx + span + 1e-9; x += 0.25) { const a = proj([x, -wy, 0]), b = proj([x, wy, 0]); ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke(); }
        for (let y = -wy; y <= wy + 1e-9; y += 0.3) { const a = proj([gx - span, y, 0]), b = proj([gx + span, y, 0]); ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke(); }
      } else {
        const a = proj([gx - span, 0, 0]), b = proj([gx + span, 0, 0]);
        ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.lineTo(b[0], H); ctx.lineTo(a[0], H); ctx.closePath(); ctx.fill();
        ctx.strokeStyle = "#8a7d62"; ctx.lineWidth = 2; ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
        ctx.strokeStyle = "#d3c9b3"; ctx.lineWidth = 1;
        for (let x = gx - span; x <= gx + span + 1e-9; x += 0.25) { const p = proj([x, 0, 0]), q = proj([x, 0, -0.04]); ctx.beginPath(); ctx.moveTo(p[0], p[1]); ctx.lineTo(q[0], q[1]); ctx.stroke(); }
      }
      // footprints and the stance foot
      for (const f of footprints(time)) {
        const legSide = is3d ? f.side : (f.step % 2 === 0 ? 1 : -1);
        const a = proj([f.p[0] - 0.06, f.p[1] - 0.03, 0]), b = proj([f.p[0] + 0.08, f.p[1] + 0.03, 0]);
        ctx.strokeStyle = legColor(legSide); ctx.lineWidth = 1.5; ctx.globalAlpha = 0.5;
        ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke(); ctx.globalAlpha = 1;
      }
      const stanceSide = is3d ? s.side : (s.step % 2 === 0 ? 1 : -1);
      const line = (p, q, color, w) => { const a = proj(p), b = proj(q); ctx.strokeStyle = color; ctx.lineWidth = w; ctx.lineCap = "round"; ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke(); };
      const dot = (p, color, r) => { const a = proj(p); ctx.fillStyle = color; ctx.beginPath(); ctx.arc(a[0], a[1], r, 0, 2 * Math.PI); ctx.fill(); };
      // draw the far leg first (depth order for the 3D view is good enough leg by leg)
      const stanceC = legColor(stanceSide), swingC = legColor(-stanceSide);
      if (cyc.drawing) {  // the model's own segments: idle ones (spokes in the air) first, the stance limb on top
        const order = { idle: 0, swing: 1, stance: 2 }, colour = { idle: "#9a9a9a", swing: swingC, stance: stanceC };
        for (const l of [...s.limbs].sort((a, b) => order[a.part] - order[b.part]))
          line(l.seg.slice(0, 3), l.seg.slice(3), colour[l.part], l.part === "idle" ? 4 : 6);
        dot(s.pos.stance_foot, stanceC, 6);
        dot(s.pos.toe, swingC, 4);
        s.joints.forEach((p, n) => dot(p, "#333", n === 0 ? 9 : 5));
      } else {
        line(s.pos.swing_hip, s.pos.toe, swingC, 6);
        if (is3d) line(s.pos.hip, s.pos.swing_hip, "#555", 7);
        line(s.pos.stance_foot, s.pos.hip, stanceC, 6);
        dot(s.pos.stance_foot, stanceC, 6);
        dot(s.pos.toe, swingC, 4);
        dot(s.pos.hip, "#333", is3d ? 5 : 9);
        if (is3d) dot(s.pos.swing_hip, "#333", 5);
      }
      if (s.locked) {
        const a = proj(s.pos.swing_hip); ctx.strokeStyle = C.red; ctx.lineWidth = 3;
        ctx.beginPath(); ctx.arc(a[0], a[1], 11, 0, 2 * Math.PI); ctx.stroke();
      }
      // a just-changed support: the new stance foot rings for a moment
      const i0 = stepStarts.filter((i) => t[i] <= time - Math.floor(time / T) * T).pop();
      const since = time - Math.floor(time / T) * T - t[i0 === undefined ? 0 : i0];
      if (since < 0.12 * (T / Math.max(1, stepStarts.length))) {
        const a = proj(s.pos.stance_foot); ctx.strokeStyle = stanceC; ctx.lineWidth = 2;
        ctx.beginPath(); ctx.arc(a[0], a[1], 16, 0, 2 * Math.PI); ctx.stroke();
      }
      ctx.fillStyle = "#222"; ctx.font = "14px system-ui, sans-serif"; ctx.textAlign = "left"; ctx.textBaseline = "top";
      ctx.fillText((wheel ? (stanceSide > 0 ? "blue" : "orange") + " spoke on the ground" : (stanceSide > 0 ? "right" : "left") + " leg support") +
        (s.locked ? (is3d ? ", hip locked" : ", knee locked") : ""), 12, 10);
      ctx.fillText("t = " + (time - Math.floor(time / T) * T).toFixed(3) + " " + timeUnit + " of " + T.toFixed(3) + " (one stride)", 12, 28);
      clock.textContent = "step " + (s.step + 1);
    }
    function frame(now) {
      if (last !== null && playing) {
        const dt = (now - last) / 1000;
        tau = (tau + (dt * Number(speed.value)) / cyc.seconds_per_time_unit) % (100 * T);
        if (is3d && orbit.checked && !drag) az += dt * 0.25;
        scrub.value = String(Math.round(((tau % T) / T) * 1000));
      }
      last = now;
      draw(tau);
      requestAnimationFrame(frame);
    }
    play.addEventListener("click", () => { playing = !playing; play.textContent = playing ? "pause" : "play"; });
    scrub.addEventListener("input", () => { tau = Math.floor(tau / T) * T + (Number(scrub.value) / 1000) * T; draw(tau); });
    canvas.addEventListener("mousedown", (e) => { drag = [e.clientX, e.clientY, az, el3]; });
    window.addEventListener("mouseup", () => { drag = null; });
    window.addEventListener("mousemove", (e) => {
      if (!drag || !is3d) return;
      az = drag[2] + (e.clientX - drag[0]) * 0.01;
      el3 = Math.max(-0.2, Math.min(1.3, drag[3] + (e.clientY - drag[1]) * 0.01));
    });
    draw(0);
    figures.push(canvas);
    requestAnimationFrame(frame);
  }

  // ---------- the stability report ----------
  function stabilitySection() {
    const s = section("Stability report");
    const names = data.coordinates, A = R.accuracy || { computed: false };
    const row = el("div", { class: "row" }); s.append(row);
    const c1 = el("div", { class: "col fit" }), c2 = el("div", { class: "col fit" }); row.append(c1, c2);
    c1.append(el("h3", { text: "Fixed point (on the section: just after heel strike) and just before the impact" }));
    c1.append(table(["coordinate", "unit", "after impact", "before impact", "change", ""],
      names.map((n, i) => {
        const e1 = A.computed ? A.fixed_point_change[i] : 0, e2 = A.computed ? A.state_before_impact_change[i] : 0;
        return [n, unitOf(n), withError(R.state_after_impact[i], e1), withError(R.state_before_impact[i], e2),
                A.computed ? sci(e1) : "", A.computed ? sci(e2) : ""];
      }), [4, 5]));
    c1.append(el("div", { class: "caption", text: A.computed
      ? "Digits shown are those that hold: each value is rounded at its change when the cycle is solved again with " +
        "the integrator's rtol " + sci(A.integrator_rtol) + ", atol " + sci(A.integrator_atol) + " and the fixed-point tolerance " +
        sci(A.fixed_point_tolerance) + " (each tenfold tighter); the change columns give it (after | before impact)."
      : "Accuracy not estimated" + (A.note ? ": " + A.note : ".") }));
    c2.append(el("h3", { text: "Floquet multipliers (exact: sensitivities and saltation matrices)" }));
    c2.append(table(["re", "im", "|\u03bb|", "angle [rad]", "change"],
      R.multipliers.map((m, k) => {
        const e = A.computed ? A.multiplier_change[k] : 0;
        return [withError(m.re, e), withError(m.im, e), withError(m.abs, e), fix(m.angle, 4), A.computed ? sci(e) : ""];
      }), [4]));
    c2.append(el("div", { class: "sub", text: "spectral radius " + withError(R.spectral_radius, A.computed ? A.spectral_radius_change : 0) +
      (A.computed ? " (change " + sci(A.spectral_radius_change) + ")" : "") }));
    if (R.multipliers_finite_differences)
      c2.append(el("div", { class: "sub", text: "finite-difference multipliers agree with the exact ones to " + sci(R.exact_vs_finite_difference) }));
    c2.append(el("h3", { text: "Trivial multipliers (zero by construction), apart" }));
    c2.append(el("div", { text: R.trivial_multipliers.map((m) => sci(m.abs)).join(", ") + " \u2014 " + R.trivial_explanation +
      (R.trivial_split_ok ? "" : " (NOT all below 1e-6: the split is suspect)") }));
    if (R.dominant_eigenvector) {
      c2.append(el("h3", { text: "Dominant eigenvector (of |\u03bb| = " + num(R.multipliers[0].abs) + "), in named coordinates" }));
      c2.append(table(["coordinate", "re", "im"], R.dominant_eigenvector.map((e) => [e.coordinate, fix(e.re, 5), fix(e.im, 5)])));
    }
    const ctl = R.gait.control;
    const termsOf = (column) => {  // "tau_user (pd)": a recorded torque and the control.terms summed in it
      const c = ((cyc && cyc.torques) || []).find((x) => x.column === column);
      return column === "tau" ? "tau (total)" : c ? column + " (" + c.terms.join(" + ") + ")" : column;
    };
    if (ctl && ctl.tau && ctl.tau.peak_torque > 0) {
      s.append(el("h3", { text: "Control terms over the cycle" }));
      s.append(table(["term", "mean power [W]", "mean |power| [W]", "peak torque [N m]", "peak per joint (roll, ankle pitch, hip) [N m]"],
        Object.entries(ctl).map(([k, x]) => [termsOf(k), num(x.mean_power), num(x.mean_absolute_power), num(x.peak_torque),
          x.peak_torque_per_joint.map((y) => num(y, 4)).join(", ")])));
    }
  }

  // ---------- phase portraits, torques, multipliers ----------
  function cycleFigures() {
    const s = section("Figures of the cycle");
    const cols = cyc.columns, rows = cyc.rows, ci = (n) => cols.indexOf(n);
    const names = data.coordinates, nq = names.length / 2;
    const t = rows.map((r) => r[ci("t")]);
    const breaks = rows.map((r, i) => i > 0 && r[ci("step")] !== rows[i - 1][ci("step")]);
    const grid = el("div", { class: "grid3" }); s.append(grid);
    for (let j = 0; j < nq; ++j) {
      const q = names[j], qd = names[nq + j];
      const x = rows.map((r) => r[ci(q)]), y = rows.map((r) => r[ci(qd)]);
      // the impacts: a jump from the state before to the state after, drawn dashed
      const jx = [], jy = [], jb = [];
      for (let i = 1; i < rows.length; ++i) if (breaks[i]) { jx.push(x[i - 1], x[i]); jy.push(y[i - 1], y[i]); jb.push(true, false); }
      Plot(grid, { id: "phase_" + q, width: 380, height: 320, title: "phase portrait of " + q,
        xlabel: q + " [" + unitOf(q) + "]", ylabel: qd + " [" + unitOf(qd) + "]", xname: q, yname: qd,
        series: [{ x, y, breaks, color: C.blue, label: "swing phases" },
                 { x: jx, y: jy, breaks: jb, color: C.grey, dash: true, label: "impacts", hover: false },
                 { x: [x[0]], y: [y[0]], marker: "dot", line: false, color: C.red, label: "fixed point", size: 5 }] });
    }
    s.append(el("div", { class: "caption", text: "Each joint's angle against its rate over one map (" + R.steps_per_map +
      " step" + (R.steps_per_map > 1 ? "s" : "") + "), in the style of the paper's Fig. 6a: the solid curves are the continuous phases " +
      "(in the new stance leg's coordinates after each impact), the dashed segments the heel-strike jumps; the red dot is the fixed point." }));
    // torques over one stride, per joint, per control term
    // every recorded torque channel that carries a term of the controller, named by its terms
    const channels = (cyc.torques || []).filter((c) => ci(c.column + "1") >= 0);
    if (ci("tau1") >= 0 && channels.length) {
      const tg = el("div", { class: "grid3" }); s.append(tg);
      const joints = R.model === "biped3d" ? ["ankle roll (q1)", "ankle pitch (q2)", "hip (q3)"] : names.slice(0, nq);
      torqueSeries.push("total", ...channels.map((c) => c.terms.join(" + ")));
      for (let j = 1; j <= nq; ++j)
        Plot(tg, { id: "torque_" + j, width: 380, height: 330, title: "torque at the " + joints[j - 1],
          xlabel: "time [" + timeUnit + "]", ylabel: "torque [N m]", xname: "t", yname: "torque",
          // the total first, under the terms: a term that is the whole torque (the PD on the roll) stays visible
          series: [{ x: t, y: rows.map((r) => r[ci("tau" + j)]), breaks, color: C.black, width: 3, label: "total" }]
            .concat(channels.map((c, k) => ({ x: t, y: rows.map((r) => r[ci(c.column + j)]), breaks, color: PALETTE[k % (PALETTE.length - 1)],
              width: 1.6, dash: c.column === "tau_lock", label: c.terms.join(" + "),
              info: (i) => c.terms.join(" + ") + " (" + c.column + j + ")\nt = " + num(t[i]) + "\ntorque = " + num(rows[i][ci(c.column + j)]) + " N m" }))) });
      s.append(el("div", { class: "caption", text: "Torques over one map (" + num(R.gait.map_time, 4) + " " + timeUnit + ") by control term, " +
        "named as in control.terms (" + channels.map((c) => c.terms.join(" + ") + ": " + c.column).join(", ") + "), and their total." }));
    } else {
      s.append(el("p", { class: "sub", text: "No torques: the " + R.model + " is passive." }));
    }
    // multipliers on the unit circle
    const circ = { x: [], y: [] };
    for (let k = 0; k <= 200; ++k) { circ.x.push(Math.cos((2 * Math.PI * k) / 200)); circ.y.push(Math.sin((2 * Math.PI * k) / 200)); }
    const mr = el("div", { class: "row" }); s.append(mr);
    const info = (m, what) => () => what + "\n\u03bb = " + fix(m.re, 8) + (m.im >= 0 ? " +" : " ") + fix(m.im, 8).replace(/^\+/, "") + "i\n|\u03bb| = " + num(m.abs, 8);
    const ex = R.multipliers, fd = R.multipliers_finite_differences || [], tv = R.trivial_multipliers;
    Plot(mr, { id: "multipliers", width: 440, height: 470, equal: true, title: "Floquet multipliers",
      xlabel: "Re \u03bb", ylabel: "Im \u03bb", range: { x0: -1.1, x1: 1.1, y0: -1.1, y1: 1.1 },
      series: [{ x: circ.x, y: circ.y, color: C.grey, label: "unit circle", hover: false },
               { x: ex.map((m) => m.re), y: ex.map((m) => m.im), line: false, marker: "dot", size: 5, color: C.blue, label: "exact",
                 info: (i) => info(ex[i], "exact")() },
               { x: fd.map((m) => m.re), y: fd.map((m) => m.im), line: false, marker: "ring", size: 5, color: C.orange, label: "finite differences",
                 info: (i) => info(fd[i], "finite differences")() },
               { x: tv.map((m) => m.re), y: tv.map((m) => m.im), line: false, marker: "cross", size: 4, color: C.grey, label: "trivial (structural)",
                 info: (i) => info(tv[i], "trivial")() }],
      caption: "Exact multipliers (filled) and finite-difference ones (rings) coincide to " + sci(R.exact_vs_finite_difference || 0) +
        "; all inside the unit circle is a stable cycle (here: " + R.verdict + ", spectral radius " + num(R.spectral_radius) + "). The trivial ones are zero by construction (" + R.trivial_explanation + ")." });
  }

  // ---------- included output folders ----------
  function csvRows(text) {
    const lines = text.split("\n").filter((l) => l && !l.startsWith("#"));
    const head = lines[0].split(",").map((h) => h.replace(/ \[[^\]]*\]$/, ""));  // "name [unit]" -> name
    return lines.slice(1).map((l) => { const c = l.split(","), o = {}; head.forEach((h, i) => { o[h] = isNaN(+c[i]) || c[i] === "" ? c[i] : +c[i]; }); return o; });
  }
  // stable solid, unstable dashed: one series per run of equal stability
  function stabilityRuns(x, y, stable, color, label, info) {
    const out = [];
    let i = 0;
    while (i < x.length) {
      let j = i; while (j + 1 < x.length && stable[j + 1] === stable[i]) ++j;
      const hi = Math.min(j + 1, x.length - 1);  // runs share their end point, so the curve is unbroken
      const idx = []; for (let k = i; k <= hi; ++k) idx.push(k);
      out.push({ x: idx.map((k) => x[k]), y: idx.map((k) => y[k]), color, dash: !stable[i], info: (n) => info(idx[n]),
                 label: out.some((s) => s.dash === !stable[i]) ? "" : label + (stable[i] ? " (stable)" : " (unstable)") });
      i = j + 1;
    }
    return out;
  }
  function includedSection(inc) {
    const f = inc.files;
    const s = section("Included: " + inc.kind + " (" + inc.folder + ")");
    if (inc.kind === "continue") {
      const b1 = f["branch.json"].branch, b2 = f["branch_period2.json"] ? f["branch_period2.json"].branch : null;
      const par = b1.parameter;
      const series = [], rad = [];
      const add = (b, color, name) => {
        const p = b.points, x = p.map((q) => q.p), y = p.map((q) => q.step_length), st = p.map((q) => q.floquet.stable);
        const info = (i) => name + "\n" + par + " = " + num(p[i].p, 8) + "\nstep length = " + num(p[i].step_length) + " " + lengthUnit +
          "\nspectral radius = " + num(p[i].floquet.spectral_radius) + "\nperiod = " + num(p[i].period) + " " + timeUnit + (p[i].label ? "\n" + p[i].label : "");
        series.push(...stabilityRuns(x, y, st, color, name, info));
        rad.push(...stabilityRuns(x, p.map((q) => q.floquet.spectral_radius), st, color, name, info));
      };
      add(b1, C.blue, "period 1");
      if (b2) add(b2, C.orange, "period 2");
      const bifs = (f["bifurcations.json"] ? f["bifurcations.json"].bifurcations : b1.bifurcations).filter((x) => x.located);
      const bx = [], by = [], binfo = [];
      for (const bf of bifs) {
        const br = bf.branch_period === 2 && b2 ? b2 : b1;
        const pts = br.points; let k = 0;
        for (let i = 1; i < pts.length; ++i) if (Math.abs(pts[i].p - bf.p) < Math.abs(pts[k].p - bf.p)) k = i;
        bx.push(bf.p); by.push(pts[k].step_length);
        binfo.push(bf.type + "\n" + par + " = " + num(bf.p, 12) + "\n(\u00b1 " + sci(bf.accuracy) + ")");
      }
      series.push({ x: bx, y: by, line: false, marker: "diamond", color: C.red, label: "bifurcations (located)", info: (i) => binfo[i] });
      const row = el("div", { class: "row" }); s.append(row);
      Plot(row, { id: "branch_" + figures.length, title: "branch diagram", xlabel: par, ylabel: "step length [" + lengthUnit + "]",
        xname: par, yname: "step length", series, caption: "Stable solid, unstable dashed; hover a point for its values." });
      Plot(row, { id: "branch_radius_" + figures.length, title: "spectral radius along the branch", xlabel: par, ylabel: "spectral radius",
        xname: par, yname: "spectral radius", series: rad.concat([{ x: [Math.min(...b1.points.map((q) => q.p)), Math.max(...b1.points.map((q) => q.p))], y: [1, 1], color: C.grey, hover: false, label: "|\u03bb| = 1" }]) });
      s.append(table(["bifurcation", par, "accuracy"], bifs.map((b) => [b.type, num(b.p, 12), sci(b.accuracy)])));
    } else if (inc.kind === "stability-map") {
      const m = f["stability_map.json"], cells = m.cells;
      // the axes' units: stability_map.csv's header names its first two columns "KEY [unit]"
      const head = inc.csv["stability_map.csv"] ? inc.csv["stability_map.csv"].split("\n").find((l) => l && !l.startsWith("#")).split(",") : [];
      const axisLabel = (key, k) => (head[k] && head[k].startsWith(key + " [") ? head[k] : key);
      const xs = [...new Set(cells.map((c) => c.x))].sort((a, b) => a - b), ys = [...new Set(cells.map((c) => c.y))].sort((a, b) => a - b);
      const dx = xs.length > 1 ? xs[1] - xs[0] : 1, dy = ys.length > 1 ? ys[1] - ys[0] : 1;
      const viridis = ["#440154", "#3b528b", "#21918c", "#5ec962", "#fde725"];
      const rgb = viridis.map((h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16)));
      const colour = (r) => {  // viridis, linear between its stops, 0 .. 2 (beyond: the end colour)
        const v = Math.max(0, Math.min(1, r / 2)) * (rgb.length - 1), k = Math.min(rgb.length - 2, Math.floor(v)), f = v - k;
        return "rgb(" + [0, 1, 2].map((i) => Math.round(rgb[k][i] + (rgb[k + 1][i] - rgb[k][i]) * f)).join(",") + ")";
      };
      const groups = {};
      for (const c of cells) (groups[c.outcome] = groups[c.outcome] || []).push(c);
      const sym = { stable: ["dot", C.black], unstable: ["cross", C.red] };
      const series = Object.entries(groups).map(([o, g]) => ({ x: g.map((c) => c.x), y: g.map((c) => c.y), line: false,
        marker: (sym[o] || ["square", C.grey])[0], color: (sym[o] || ["square", C.grey])[1], label: o + (o === "stable" ? " (S)" : o === "unstable" ? " (u)" : ""),
        info: (i) => o + "\n" + m.x + " = " + num(g[i].x) + "\n" + m.y + " = " + num(g[i].y) + "\nspectral radius = " + (g[i].spectral_radius === null ? "-" : num(g[i].spectral_radius)) + (g[i].detail ? "\n" + g[i].detail : "") }));
      const codim2 = [];  // named on the map (over the data, beside each point)
      if (f["boundaries.json"])
        for (const cv of f["boundaries.json"].curves) {
          // a curve continued in both keys along its trace, else through its located row points
          const continued = cv.method === "continued" && cv.trace && cv.trace.length > 1;
          const pts = continued ? cv.trace : cv.points.filter((p) => p.located);
          const name = cv.type.replace(/_/g, " ");
          series.push({ x: pts.map((p) => p.x), y: pts.map((p) => p.y), color: C.purple, width: 2.5,
            label: name + " curve (" + (continued ? "continued" : "row points linked") + ")",
            info: (i) => cv.type + "\n" + m.x + " = " + num(pts[i].x, 10) + "\n" + m.y + " = " + num(pts[i].y) +
              (pts[i].normal_form && pts[i].normal_form.criticality ? "\n" + pts[i].normal_form.criticality : "") });
          const c2 = cv.codim2 || [];
          codim2.push(...c2);
          if (c2.length)
            series.push({ x: c2.map((q) => q.x), y: c2.map((q) => q.y), line: false, marker: "diamond", size: 5, color: C.orange,
              label: "codimension-two points on the " + name + " curve",
              info: (i) => c2[i].type.replace(/_/g, " ") + (c2[i].note ? " (uncertain: " + c2[i].note + ")" : "") +
                "\n" + m.x + " = " + num(c2[i].x, 10) + "\n" + m.y + " = " + num(c2[i].y, 10) });
        }
      Plot(s, { id: "stability_map_" + figures.length, width: 700, height: 480, title: "stability map (colour: spectral radius, 0 to 2)",
        xlabel: axisLabel(m.x, 0), ylabel: axisLabel(m.y, 1), xname: m.x, yname: m.y, series,
        range: { x0: xs[0] - dx / 2, x1: xs[xs.length - 1] + dx / 2, y0: ys[0] - dy / 2, y1: ys[ys.length - 1] + dy / 2 },
        over: (g, X, Y) => {
          g.font = "11px system-ui, sans-serif"; g.textAlign = "left"; g.textBaseline = "bottom"; g.lineWidth = 3;
          codim2.forEach((q, k) => {
            const text = (q.type.startsWith("resonance_") ? q.type.slice(10).replace("_", ":") : q.type.replace(/_/g, " ")) + (q.note ? "?" : "");
            const near = codim2.slice(0, k).filter((o) => Math.abs(X(o.x) - X(q.x)) < 40 && Math.abs(Y(o.y) - Y(q.y)) < 14).length;
            const x = X(q.x) + 7, y = Y(q.y) - 4 + 13 * near;
            g.strokeStyle = "#fff"; g.strokeText(text, x, y); g.fillStyle = "#222"; g.fillText(text, x, y);
          });
        },
        under: (g, X, Y) => { for (const c of cells) if (c.spectral_radius !== null && c.spectral_radius !== undefined) {
          g.fillStyle = colour(c.spectral_radius); g.globalAlpha = 0.55;
          g.fillRect(X(c.x - dx / 2), Y(c.y + dy / 2), X(c.x + dx / 2) - X(c.x - dx / 2) + 0.5, Y(c.y - dy / 2) - Y(c.y + dy / 2) + 0.5); g.globalAlpha = 1; } },
        caption: "S: stable cycle, u: unstable (the terminal's symbols); cells coloured by spectral radius (scale below); bifurcation curves in purple " +
          "(continued in both keys where boundaries.json has their trace), codimension-two points on them as orange diamonds, named (1:4: a 1:4 resonance; ?: uncertain). Hover a cell or point for its values." });
      const bar = [], barx = [];
      for (let k = 0; k <= 100; ++k) { barx.push(k / 50); bar.push(0); }
      Plot(s, { id: "colour_bar_" + figures.length, width: 700, height: 92, xlabel: "spectral radius (cell colour)", ylabel: "", noYTicks: true,
        series: [{ x: barx, y: bar, line: false, hover: false }], range: { y0: -0.5, y1: 0.5 },
        under: (g, X, Y) => { for (const r of barx) { g.fillStyle = colour(r); g.globalAlpha = 0.55; g.fillRect(X(r) - 4, Y(0.6), 9, Y(-0.6) - Y(0.6)); g.globalAlpha = 1; } } });
    } else if (inc.kind === "orbit-diagram") {
      const rows = inc.csv["orbit.csv"] ? csvRows(inc.csv["orbit.csv"]) : [];
      const par = f["orbit.json"].param;
      const walking = rows.filter((r) => r.outcome === "walking");
      Plot(s, { id: "orbit_" + figures.length, width: 700, height: 420, title: "orbit diagram", xlabel: par, ylabel: "step length [" + lengthUnit + "]",
        xname: par, yname: "step length", series: [{ x: walking.map((r) => r.parameter), y: walking.map((r) => r.step_length), line: false, marker: "dot", size: 2, color: C.blue, label: "iterates after the transient" }],
        caption: "Step lengths of the last iterates at each parameter value; one value: period 1, two: period 2, a band: chaos or quasi-periodicity." });
    } else {
      for (const [name, j] of Object.entries(f)) {
        if (j.measure && j.columns && j.rows) {  // --along or --compare: one row per parameter value or config
          s.append(el("h3", { text: j.measure + " (" + name + ")" }));
          const cell = (x) => (typeof x === "number" ? num(x) : x === null || x === undefined ? "" : typeof x === "object" ? JSON.stringify(x) : String(x));
          s.append(table(j.columns, j.rows.slice(0, 60).map((r) => j.columns.map((c, k) => cell(Array.isArray(r) ? r[k] : r[c])))));
          continue;
        }
        if (!j.measure || !j.records) continue;
        const recs = j.records;
        s.append(el("h3", { text: j.measure + " (" + name + ")" }));
        if (recs.length && typeof recs[0].survived === "boolean" && recs[0].magnitude !== undefined && recs[0].phase !== undefined) {
          // push map: each push (phase, magnitude) survived or not
          const grp = [true, false].map((sv) => recs.filter((r) => r.survived === sv));
          Plot(s, { id: "push_map_" + figures.length, width: 640, height: 400, title: "pushes survived and fallen",
            xlabel: "phase of the step (fraction of the step time)", ylabel: "push magnitude [N s]", xname: "phase", yname: "push",
            series: grp.map((g, k) => ({ x: g.map((r) => r.phase), y: g.map((r) => r.magnitude), line: false,
              marker: k === 0 ? "dot" : "cross", color: k === 0 ? C.green : C.red, label: k === 0 ? "survived" : "fell",
              info: (i) => (k === 0 ? "survived" : "fell: " + g[i].outcome) + "\nphase " + num(g[i].phase, 3) + "\npush " + num(g[i].magnitude) + " N s" })) });
        }
        if (recs.length && typeof recs[0].survived === "number") {  // push limit: the largest push survived
          const dirs = [...new Set(recs.map((r) => r.direction))];
          const ok = recs.every((r) => r.survived > 0);
          Plot(s, { id: "robustness_" + figures.length, width: 640, height: 400, ylog: ok, title: "largest push survived",
            xlabel: "phase of the step (fraction of the step time)", ylabel: "push [N s]" + (ok ? " (log scale)" : ""), xname: "phase", yname: "push",
            series: dirs.map((d, k) => { const g = recs.filter((r) => r.direction === d); return { x: g.map((r) => r.phase), y: g.map((r) => r.survived), marker: "dot", color: PALETTE[k], label: d,
              info: (i) => d + ", phase " + num(g[i].phase, 3) + "\nsurvived " + num(g[i].survived) + " N s\nfell at " + num(g[i].fell) + " N s" + (g[i].fall ? "\n" + g[i].fall.outcome : "") }; }) });
        }
        const keys = recs.length ? Object.keys(recs[0]).filter((k) => typeof recs[0][k] !== "object") : [];
        s.append(table(keys, recs.slice(0, 40).map((r) => keys.map((k) => (typeof r[k] === "number" ? num(r[k]) : String(r[k]))))));
        if (recs.length > 40) s.append(el("div", { class: "sub", text: (recs.length - 40) + " more records in " + name }));
      }
    }
  }

  // The page's own account of what it drew (the browser test reads it).
  window.stridemapReport = { figures: figures.map((c) => c.id || "figure"), torque_series: torqueSeries };
})();
