// The dashboard: reads the form, asks this service for /solve, /sweep (a grid, and a list of
// points with their trajectories for the families of curves), /phase-plane, /sensitivity and
// /optimize, and draws the answers as SVG with the small plotter below. Plain modern JS, no dependencies, no requests to
// any host but the page's own (the server's Content-Security-Policy says so too).
"use strict";

const SVG_NS = "http://www.w3.org/2000/svg";
const DEBOUNCE_MS = 250;

// ---------------------------------------------------------------------------------------------
// Colours and line styles. The Okabe–Ito palette (Okabe & Ito 2008, "Color Universal Design")
// stays distinct for the common colour-vision deficiencies; every series also differs from its
// neighbours by its dash pattern (or its marker), so that no reading depends on hue alone.

const OKABE_ITO = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#B8A000"];
const DASHES = ["none", "8 4", "2 3", "10 3 2 3", "5 5", "14 4", "1 3", "6 2 2 2 2 2"];

const COLORS = {
  rear: OKABE_ITO[0],
  front: OKABE_ITO[1],
  third: OKABE_ITO[2],
  fourth: OKABE_ITO[3],
  fifth: OKABE_ITO[4],
  fit: "#000000",
  grid: "#e5e7eb",
  axis: "#374151",
  reference: "#6b7280",
  infeasible: "rgba(213, 94, 0, 0.13)",
  noDsp: "rgba(107, 114, 128, 0.16)",
  doubleSupport: "rgba(0, 114, 178, 0.10)",
};
// The rear leg is always solid, the front leg always dashed.
const REAR = { color: COLORS.rear, dash: "none" };
const FRONT = { color: COLORS.front, dash: "8 4" };

/// The i-th style of a family: colour and dash pattern both change with i.
function familyStyle(i) {
  return { color: OKABE_ITO[i % 7], dash: DASHES[i % DASHES.length] };
}

// ---------------------------------------------------------------------------------------------
// The plotter: axes with "nice" ticks, units in the axis labels, a legend, lines broken at
// missing values, markers, shaded spans, reference lines. Each plot is drawn at the size it is
// shown (its viewBox is its width in CSS pixels), so its text is the same size at every width,
// and it is drawn again when that width changes.

function el(name, attrs = {}, parent = null) {
  const node = document.createElementNS(SVG_NS, name);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, String(v));
  if (parent) parent.appendChild(node);
  return node;
}

/// Tick values covering [lo, hi]: steps of 1, 2, 2.5 or 5 times a power of ten, the finest
/// that gives at most `count` + 1 ticks.
function niceTicks(lo, hi, count) {
  const span = hi - lo;
  const power = Math.pow(10, Math.floor(Math.log10(span / Math.max(count, 1))) - 1);
  const step = [1, 2, 2.5, 5, 10, 20, 25, 50, 100].map((m) => m * power).find((s) => span / s <= count + 1) || span;
  const ticks = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) {
    ticks.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  }
  return { ticks, step };
}

/// A tick label with as many decimals as the step needs.
function formatTick(v, step) {
  if (v === 0) return "0";
  const abs = Math.abs(v);
  if (abs >= 1e5 || abs < 1e-4) return v.toExponential(1).replace("e+", "e");
  let decimals = 0;
  while (decimals < 8 && Math.abs(Math.round(step * 10 ** decimals) - step * 10 ** decimals) > 1e-6) decimals++;
  return v.toFixed(decimals);
}

/// `[lo, hi]` of the finite numbers in `values`, padded by 5 %, never empty.
function extent(values, pad = 0.05) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) {
    if (Number.isFinite(v)) {
      lo = Math.min(lo, v);
      hi = Math.max(hi, v);
    }
  }
  if (!Number.isFinite(lo)) return [0, 1];
  if (hi - lo < 1e-12 * Math.max(1, Math.abs(hi))) {
    const d = Math.abs(hi) * 0.1 || 1;
    return [lo - d, hi + d];
  }
  const d = (hi - lo) * pad;
  return [lo - d, hi + d];
}

let clipCounter = 0;
/// How to draw each plot again at a new width (its last drawing, as a closure).
const redraws = new Map();

/// The size to draw `svg` at: its shown width, and a height from the aspect of the viewBox it
/// was written with, kept between 0.8 and 1.25 times that height (and at least 200 px), plus
/// the room of `extraRows` legend rows beyond the first.
function plotSize(svg, extraRows = 0) {
  if (!svg.dataset.baseWidth) {
    const box = svg.viewBox.baseVal;
    svg.dataset.baseWidth = String(box.width);
    svg.dataset.baseHeight = String(box.height);
  }
  const baseWidth = Number(svg.dataset.baseWidth);
  const baseHeight = Number(svg.dataset.baseHeight);
  const shown = svg.getBoundingClientRect().width;
  const width = shown > 50 ? Math.round(shown) : baseWidth;
  const scale = Math.min(1.25, Math.max(0.8, width / baseWidth));
  const height = Math.max(200, Math.round(baseHeight * scale)) + 15 * extraRows;
  svg.setAttribute("viewBox", `0 0 ${width} ${height}`);
  return { width, height };
}

/// Draws `spec` into `svg`, replacing what was there.
///
/// spec = { xLabel, yLabel, series: [{ x, y, label, color, dash, width, family }],
///          markers: [{ x, y, label, color, shape: "circle" | "cross" | "diamond" | "triangle", bottom, r, fill }],
///          spans: [{ x0, x1, color, label }] (shaded x ranges behind the data),
///          vlines: [{ x, label, color, dash }], hlines: [{ y, label, color, dash }],
///          xDomain, yDomain, arrows: [{ x, y, dx, dy }] (in data units), legend: false to leave it out,
///          xLabelVerbatim: no subscripts in the x title }
function plot(svg, spec) {
  redraws.set(svg, () => plot(svg, spec));
  const width = plotSize(svg).width;
  const entries = spec.legend === false ? [] : legendEntries(spec);
  const left = width < 360 ? 54 : 64;
  const legendRows = layoutLegend(entries, left, width - 10);
  const { height } = plotSize(svg, Math.max(0, legendRows - 1));
  const margin = { left, right: 12, top: 12 + 15 * legendRows, bottom: 42 };
  const plotW = width - margin.left - margin.right;
  const plotH = height - margin.top - margin.bottom;
  svg.replaceChildren();

  const series = spec.series || [];
  const markers = spec.markers || [];
  const spans = spec.spans || [];
  const vlines = spec.vlines || [];
  const hlines = spec.hlines || [];
  const xs = spec.xDomain || extent([...series.flatMap((s) => s.x), ...markers.map((m) => m.x), ...vlines.map((l) => l.x), ...spans.flatMap((s) => [s.x0, s.x1])], 0.02);
  const ys =
    spec.yDomain ||
    extent([...series.flatMap((s) => s.y), ...markers.filter((m) => !m.bottom).map((m) => m.y), ...hlines.map((l) => l.y)]);
  const sx = (v) => margin.left + ((v - xs[0]) / (xs[1] - xs[0])) * plotW;
  const sy = (v) => margin.top + plotH - ((v - ys[0]) / (ys[1] - ys[0])) * plotH;

  // Grid, ticks and tick labels.
  const axes = el("g", { class: "axes", "font-size": 12, fill: COLORS.axis }, svg);
  const xt = niceTicks(xs[0], xs[1], Math.max(2, Math.round(plotW / 85)));
  for (const v of xt.ticks) {
    const x = sx(v);
    el("line", { x1: x, x2: x, y1: margin.top, y2: margin.top + plotH, stroke: COLORS.grid }, axes);
    el("line", { x1: x, x2: x, y1: margin.top + plotH, y2: margin.top + plotH + 4, stroke: COLORS.axis }, axes);
    el("text", { x, y: margin.top + plotH + 17, "text-anchor": "middle" }, axes).textContent = formatTick(v, xt.step);
  }
  const yt = niceTicks(ys[0], ys[1], Math.max(3, Math.round(plotH / 45)));
  for (const v of yt.ticks) {
    const y = sy(v);
    el("line", { x1: margin.left, x2: margin.left + plotW, y1: y, y2: y, stroke: COLORS.grid }, axes);
    el("line", { x1: margin.left - 4, x2: margin.left, y1: y, y2: y, stroke: COLORS.axis }, axes);
    el("text", { x: margin.left - 7, y: y + 4, "text-anchor": "end" }, axes).textContent = formatTick(v, yt.step);
  }
  el("rect", { x: margin.left, y: margin.top, width: plotW, height: plotH, fill: "none", stroke: COLORS.axis }, axes);
  const xTitle = el("text", { x: margin.left + plotW / 2, y: height - 6, "text-anchor": "middle", "font-size": 13 }, axes);
  // A parameter's name (`foot_separation`) is shown as is; elsewhere `_X` is a subscript.
  if (spec.xLabelVerbatim) xTitle.textContent = spec.xLabel;
  else label(xTitle, spec.xLabel || "");
  const yTitle = el(
    "text",
    {
      x: 15,
      y: margin.top + plotH / 2,
      "text-anchor": "middle",
      "font-size": 13,
      transform: `rotate(-90 15 ${margin.top + plotH / 2})`,
    },
    axes,
  );
  label(yTitle, spec.yLabel || "");

  // Data, clipped to the plot area.
  const clipId = `clip-${++clipCounter}`;
  const clip = el("clipPath", { id: clipId }, el("defs", {}, svg));
  el("rect", { x: margin.left, y: margin.top, width: plotW, height: plotH }, clip);
  const data = el("g", { "clip-path": `url(#${clipId})` }, svg);

  for (const s of spans) {
    const x0 = sx(Math.min(s.x0, s.x1));
    const x1 = sx(Math.max(s.x0, s.x1));
    el("rect", { x: x0, y: margin.top, width: Math.max(x1 - x0, 2), height: plotH, fill: s.color, class: `span ${s.kind || ""}` }, data);
  }
  for (const l of hlines) {
    if (l.y < ys[0] || l.y > ys[1]) continue;
    el("line", { x1: margin.left, x2: margin.left + plotW, y1: sy(l.y), y2: sy(l.y), stroke: l.color || COLORS.reference, "stroke-dasharray": l.dash || "4 3", class: "reference" }, data);
  }
  for (const l of vlines) {
    el("line", { x1: sx(l.x), x2: sx(l.x), y1: margin.top, y2: margin.top + plotH, stroke: l.color || COLORS.reference, "stroke-dasharray": l.dash || "4 3", "stroke-width": 1.5, class: "reference" }, data);
  }
  for (const a of spec.arrows || []) {
    const x0 = sx(a.x);
    const y0 = sy(a.y);
    const x1 = sx(a.x + a.dx);
    const y1 = sy(a.y + a.dy);
    el("line", { x1: x0, y1: y0, x2: x1, y2: y1, stroke: "#c7ccd4", "stroke-width": 1 }, data);
    el("circle", { cx: x1, cy: y1, r: 1.3, fill: "#aab1bc" }, data);
  }
  for (const s of series) {
    let d = "";
    let points = 0;
    let pen = false;
    for (let i = 0; i < s.x.length; i++) {
      const x = s.x[i];
      const y = s.y[i];
      if (!Number.isFinite(x) || !Number.isFinite(y)) {
        pen = false;
        continue;
      }
      d += `${pen ? "L" : "M"}${sx(x).toFixed(2)} ${sy(y).toFixed(2)}`;
      pen = true;
      points++;
    }
    const attrs = {
      d,
      fill: "none",
      stroke: s.color,
      "stroke-width": s.width || 2,
      "stroke-dasharray": s.dash || "none",
      "stroke-linejoin": "round",
      "stroke-linecap": "round",
      class: s.overlay ? "series overlay" : "series",
      "data-points": points,
      "data-label": s.label || "",
    };
    if (s.family !== undefined) attrs["data-family"] = s.family;
    el("path", attrs, data);
  }
  for (const m of markers) drawMarker(data, m, sx(m.x), m.bottom ? margin.top + plotH - 8 : sy(m.y));

  const legend = el("g", { class: "legend", "font-size": 12 }, svg);
  for (const e of entries) {
    if (e.kind === "line") {
      el("line", { x1: e.x, x2: e.x + 22, y1: e.y - 4, y2: e.y - 4, stroke: e.color, "stroke-width": e.width || 2, "stroke-dasharray": e.dash || "none" }, legend);
    } else if (e.kind === "span") {
      el("rect", { x: e.x + 2, y: e.y - 11, width: 18, height: 11, fill: e.color, stroke: COLORS.reference, "stroke-width": 0.5 }, legend);
    } else {
      drawMarker(legend, { shape: e.kind, color: e.color, fill: e.fill, r: 4.5 }, e.x + 11, e.y - 4);
    }
    label(el("text", { x: e.x + 26, y: e.y, fill: COLORS.axis }, legend), e.label);
  }
}

/// One marker at (x, y) in pixels.
function drawMarker(parent, m, x, y) {
  const r = m.r || 5;
  if (m.shape === "cross") {
    el("path", { d: `M${x - r} ${y - r}L${x + r} ${y + r}M${x - r} ${y + r}L${x + r} ${y - r}`, stroke: m.color, "stroke-width": 2, class: "marker cross" }, parent);
  } else if (m.shape === "diamond") {
    el("path", { d: `M${x} ${y - r * 1.4}L${x + r * 1.4} ${y}L${x} ${y + r * 1.4}L${x - r * 1.4} ${y}Z`, fill: m.fill || m.color, stroke: "white", "stroke-width": 1.5, class: "marker diamond" }, parent);
  } else if (m.shape === "triangle") {
    el("path", { d: `M${x} ${y - r * 1.2}L${x + r * 1.1} ${y + r * 0.8}L${x - r * 1.1} ${y + r * 0.8}Z`, fill: m.fill || "white", stroke: m.color, "stroke-width": 2, class: "marker triangle" }, parent);
  } else {
    el("circle", { cx: x, cy: y, r, fill: m.fill || "white", stroke: m.color, "stroke-width": 2, class: "marker" }, parent);
  }
}

/// The legend: every labelled series, span, reference line and marker kind, once each.
function legendEntries(spec) {
  const entries = [];
  const seen = new Set();
  const add = (label, color, kind, dash, extra = {}) => {
    if (!label || seen.has(label)) return;
    seen.add(label);
    entries.push({ label, color, kind, dash, ...extra });
  };
  for (const s of spec.series || []) add(s.label, s.color, "line", s.dash, { width: s.width });
  for (const s of spec.spans || []) add(s.label, s.color, "span");
  for (const l of [...(spec.vlines || []), ...(spec.hlines || [])]) add(l.label, l.color || COLORS.reference, "line", l.dash || "4 3");
  for (const m of spec.markers || []) add(m.label, m.color, m.shape || "circle", undefined, { fill: m.fill });
  return entries;
}

/// Places the legend's entries in rows between `left` and `right`; returns the number of rows.
function layoutLegend(entries, left, right) {
  let x = left;
  let row = 0;
  for (const e of entries) {
    const w = 34 + plainLength(e.label) * 6.6;
    if (x + w > right && x > left) {
      x = left;
      row++;
    }
    e.x = x;
    e.y = 15 + 15 * row;
    x += w;
  }
  return entries.length ? row + 1 : 0;
}

/// A subscript: `_` and one to four letters or digits that end the word (`θ_R`, `t_f`,
/// `θ_Rf`); a longer run is part of a name (`no_solution`, `foot_separation`) and stays as is.
const SUBSCRIPT = /_([A-Za-z0-9]{1,4})(?![A-Za-z0-9_])/;

function plainLength(text) {
  return text.replace(new RegExp(SUBSCRIPT.source, "g"), "$1").length;
}

/// Writes `text` into an SVG text node, each subscript (see `SUBSCRIPT`) lowered.
function label(node, text) {
  let rest = text;
  while (rest) {
    const m = SUBSCRIPT.exec(rest);
    const before = m ? rest.slice(0, m.index) : rest;
    if (before) el("tspan", {}, node).textContent = before;
    if (!m) break;
    el("tspan", { "baseline-shift": "sub", "font-size": "78%" }, node).textContent = m[1];
    rest = rest.slice(m.index + m[0].length);
  }
  return node;
}

/// The same, as HTML: text and `<sub>` elements appended to `node`.
function htmlLabel(node, text) {
  let rest = text;
  while (rest) {
    const m = SUBSCRIPT.exec(rest);
    const before = m ? rest.slice(0, m.index) : rest;
    if (before) node.appendChild(document.createTextNode(before));
    if (!m) break;
    const sub = document.createElement("sub");
    sub.textContent = m[1];
    node.appendChild(sub);
    rest = rest.slice(m.index + m[0].length);
  }
  return node;
}

/// An empty plot that says why it is empty.
function plotMessage(svg, message) {
  redraws.set(svg, () => plotMessage(svg, message));
  const { width, height } = plotSize(svg);
  svg.replaceChildren();
  el("text", { x: width / 2, y: height / 2, "text-anchor": "middle", "font-size": 13, fill: COLORS.reference }, svg).textContent = message;
}

/// Draws every plot again at its current width.
function redrawAll() {
  for (const redraw of [...redraws.values()]) redraw();
}

// ---------------------------------------------------------------------------------------------
// The form: every input of the service's `Params` and `Numerics`, read into a request. Their
// defaults, units and ranges are not copied here: `loadSpec` reads them from the service's own
// OpenAPI document (`/openapi.json`), which takes them from the validator's tables.

const $ = (id) => document.getElementById(id);
/// The `params` fields, in the form's order (`name`, unit); the units are filled in from the spec.
let PARAMS = [];
let UNITS = {};
/// Where each sweep starts and stops when its parameter is chosen: a presentation choice (a span
/// around the paper's value), not a limit; the service refuses values outside each range.
const SWEEP_RANGES = {
  gravity: [8, 12],
  hip_height: [0.8, 1.2],
  mass: [50, 100],
  foot_separation: [0.7, 1.4],
  theta_rear_start: [-0.5, -0.2],
  theta_dot_rear_start: [-1.6, -0.6],
  speed_start: [0.8, 1.6],
  theta_front_end: [0.2, 0.5],
  front_force_end: [500, 900],
  min_normal_force: [0, 100],
  friction_coefficient: [0.2, 1.5],
};
/// Each parameter's symbol, for legends (`L = 0.8 m`).
const SYMBOLS = {
  gravity: "g",
  hip_height: "y_0",
  mass: "m",
  foot_separation: "L",
  theta_rear_start: "θ_Ri",
  theta_dot_rear_start: "θ̇_Ri",
  speed_start: "V_i",
  theta_front_end: "θ_Ff",
  front_force_end: "F_iSSP",
  min_normal_force: "F_n,min",
  friction_coefficient: "μ",
};

/// A unit as the spec writes it (`m/s^2`, `1`), as a reader does (`m/s²`, `–`).
function displayUnit(unit) {
  if (unit === undefined) return undefined;
  return unit === "1" ? "" : unit.replace("^2", "²");
}

/// Fills the form from the spec: each input's value is its field's `x-default`, its unit the
/// field's `x-unit`, its tooltip the field's description (range included), and `min`/`max` the
/// field's closed bounds. The input's `data-field` names the field (`params.mass`, `theta.min`).
async function loadSpec() {
  const response = await fetch("/openapi.json");
  if (!response.ok) throw new Error(`/openapi.json answered ${response.status}`);
  const spec = await response.json();
  const schemas = spec.components.schemas;
  const property = (schema, name) => (schemas[schema] && schemas[schema].properties[name]) || null;
  const apply = (input, p, value) => {
    if (!input || !p) return;
    if (value !== undefined && value !== null) input.value = String(value);
    if (p.description) input.title = p.description;
    if (typeof p.minimum === "number") input.min = String(p.minimum);
    if (typeof p.maximum === "number") input.max = String(p.maximum);
    const unit = displayUnit(p["x-unit"]);
    const span = input.parentElement.querySelector(".unit");
    if (unit !== undefined && span && input.closest("#inputs")) span.textContent = unit || "–";
  };
  PARAMS = [];
  for (const input of document.querySelectorAll('#inputs input[data-field^="params."]:not([data-multiple-of])')) {
    const name = input.dataset.field.slice("params.".length);
    const p = property("Params", name);
    if (!p) throw new Error(`the spec has no params field ${name}`);
    apply(input, p, p["x-default"]);
    PARAMS.push([name, displayUnit(p["x-unit"]) || ""]);
  }
  const value = (name) => property("Params", name)["x-default"];
  // `speed_start` has no default (it is the alternative to the angular rate): the form offers
  // the speed the default rate gives, V = |θ̇_Ri| y0 / cos² θ_Ri, to four digits.
  const cos = Math.cos(value("theta_rear_start"));
  const speed = (Math.abs(value("theta_dot_rear_start")) * value("hip_height")) / (cos * cos);
  $("speed_start").value = String(Number(speed.toPrecision(4)));
  // The front force as a multiple of the default body's weight: the paper's newtons, to six
  // digits, which then follow the mass and gravity given.
  const multiple = property("BodyWeights", "body_weights");
  const bw = $("front_force_bw");
  if (multiple) {
    bw.title = multiple.description;
    if (typeof multiple.minimum === "number") bw.min = String(multiple.minimum);
    if (typeof multiple.maximum === "number") bw.max = String(multiple.maximum);
  }
  bw.value = String(Number((value("front_force_end") / (value("mass") * value("gravity"))).toPrecision(6)));
  UNITS = Object.fromEntries(PARAMS);
  for (const input of document.querySelectorAll('#inputs input[data-field^="numerics."]')) {
    const p = property("Numerics", input.dataset.field.slice("numerics.".length));
    apply(input, p, p && p["x-default"]);
  }
  const samples = property("SolveRequest", "samples");
  apply($("samples"), samples, samples["x-default"]);
  const phase = (name) => property("PhasePlaneRequest", name);
  const grids = [["theta", "ThetaGrid", "phase-theta"], ["theta_dot", "ThetaDotGrid", "phase-theta-dot"]];
  for (const [name, schema, id] of grids) {
    const grid = phase(name)["x-default"];
    for (const end of ["min", "max", "steps"]) apply($(`${id}-${end}`), property(schema, end), grid[end]);
  }
  apply($("phase-horizon"), phase("horizon"), phase("horizon")["x-default"]);
}

function radio(name) {
  return document.querySelector(`input[name="${name}"]:checked`).value;
}

/// Reads one number field; records a problem for it when it is not a number.
function readNumber(input, problems) {
  const text = input.value.trim();
  const value = Number(text);
  if (input.validity.badInput || text === "" || !Number.isFinite(value)) {
    problems.push({ field: input.dataset.field, message: "enter a number" });
    return undefined;
  }
  return value;
}

/// `{ params, numerics, top, problems }` from the form.
function readForm() {
  const problems = [];
  const params = {};
  const startRate = radio("start_rate");
  for (const [name] of PARAMS) {
    if (name === "theta_dot_rear_start" || name === "speed_start") {
      if (name !== startRate) continue;
    }
    if (name === "front_force_end") {
      const mode = radio("front_force_mode");
      if (mode === "constant_height") {
        params.front_force_end = "constant_height";
        continue;
      }
      if (mode === "body_weights") {
        const k = readNumber($("front_force_bw"), problems);
        if (k !== undefined) params.front_force_end = { body_weights: k };
        continue;
      }
    }
    const value = readNumber($(name), problems);
    if (value !== undefined) params[name] = value;
  }
  const numerics = {};
  for (const input of document.querySelectorAll('[data-group="numerics"]')) {
    const value = readNumber(input, problems);
    if (value !== undefined) numerics[input.name] = value;
  }
  const top = {};
  for (const input of document.querySelectorAll('[data-group="top"]')) {
    const value = readNumber(input, problems);
    if (value !== undefined) top[input.name] = value;
  }
  return { params, numerics, top, problems };
}

/// The conversions shown under the inputs: the start rate in the other unit, and each force in
/// newtons and in body weights. Read from the form alone (the service says the same in
/// `summary.speed_start` and `summary.force_front_end`).
function showDerived() {
  const num = (id) => Number($(id).value);
  const y0 = num("hip_height");
  const c = Math.cos(num("theta_rear_start"));
  const weight = num("mass") * num("gravity");
  const rate = $("start-rate-derived");
  rate.replaceChildren();
  if (radio("start_rate") === "speed_start") {
    const thetaDot = (-num("speed_start") * c * c) / y0;
    if (Number.isFinite(thetaDot)) htmlLabel(rate, `θ̇_Ri = ${fmt(thetaDot, 5)} rad/s at this hip height and start angle`);
  } else {
    const speed = (Math.abs(num("theta_dot_rear_start")) * y0) / (c * c);
    if (Number.isFinite(speed)) htmlLabel(rate, `V_i = ${fmt(speed, 5)} m/s at this hip height and start angle`);
  }
  const mode = radio("front_force_mode");
  const newtons =
    mode === "body_weights" ? num("front_force_bw") * weight : mode === "newtons" ? num("front_force_end") : weight / Math.cos(num("theta_front_end"));
  const forces = [];
  if (Number.isFinite(newtons) && weight > 0) {
    forces.push(`F_iSSP = ${fmt(newtons, 6)} N = ${fmt(newtons / weight, 5)} × m g`);
  }
  const least = num("min_normal_force");
  if (Number.isFinite(least) && weight > 0) forces.push(`F_n,min = ${fmt(least, 4)} N = ${fmt(least / weight, 3)} × m g`);
  if (weight > 0) forces.push(`(m g = ${fmt(weight, 5)} N)`);
  $("forces-derived").replaceChildren();
  htmlLabel($("forces-derived"), forces.join("; "));
}

/// Shows `problems` ({field, message}) next to their fields; clears every other field's error.
/// `scope` is the endpoint that reported them.
function showFieldErrors(problems, scope) {
  for (const span of document.querySelectorAll("[data-error-for]")) {
    if (!span.dataset.owner || span.dataset.owner === scope) {
      span.textContent = "";
      delete span.dataset.owner;
    }
  }
  for (const input of document.querySelectorAll("[data-field]")) {
    if (input.dataset.invalidBy === scope) {
      input.removeAttribute("aria-invalid");
      delete input.dataset.invalidBy;
    }
  }
  const unplaced = [];
  for (const p of problems) {
    const field = p.field || "";
    const span = document.querySelector(`[data-error-for="${CSS.escape(field)}"]`);
    const input = document.querySelector(`input[data-field="${CSS.escape(field)}"]`);
    if (span) {
      span.textContent = p.message;
      span.dataset.owner = scope;
      if (input) {
        input.setAttribute("aria-invalid", "true");
        input.dataset.invalidBy = scope;
      }
    } else {
      unplaced.push(p);
    }
  }
  return unplaced;
}

/// Lists `warnings` (the service's `{code, field, message, points}`) in `list`, hidden when
/// there is none. `points` (a sweep's) are named by their value of `parameter`.
function showWarnings(list, warnings, describePoint) {
  list.replaceChildren();
  for (const w of warnings || []) {
    const item = document.createElement("li");
    const code = document.createElement("code");
    code.textContent = w.code;
    item.append("⚠ ", code, " ");
    const where = w.points && describePoint ? ` (at ${w.points.length === 1 ? "" : `${w.points.length} points, first `}${describePoint(w.points[0])})` : "";
    item.append(`${w.message}${where}.`);
    item.dataset.code = w.code;
    list.appendChild(item);
  }
  list.hidden = list.children.length === 0;
}

/// Marks the inputs a solve's warnings name.
function markWarnedInputs(warnings) {
  for (const input of document.querySelectorAll("#inputs input.warned")) input.classList.remove("warned");
  for (const w of warnings || []) {
    if (!w.field) continue;
    const ids = w.field === "params.front_force_end" ? ["front_force_end", "front_force_bw"] : [w.field.replace(/^params\./, "")];
    for (const id of ids) if ($(id)) $(id).classList.add("warned");
  }
}

// ---------------------------------------------------------------------------------------------
// Talking to the service: one request in flight per endpoint, the newest wins.

const inFlight = {};
let pending = 0;

function setPending(delta) {
  pending += delta;
  document.body.dataset.pending = String(pending);
}

/// The API key for a service started with `--api-keys`: from the page's fragment (`/#key=…`,
/// never sent to the server, and removed from the address bar at once), else asked for on the
/// first 401; kept for the tab's session only, and sent as `Authorization: Bearer`.
const API_KEY_SLOT = "double-support-api-key";
(() => {
  const match = /(?:^#|&)key=([^&]*)/.exec(window.location.hash);
  if (match) {
    sessionStorage.setItem(API_KEY_SLOT, decodeURIComponent(match[1]));
    history.replaceState(null, "", window.location.pathname + window.location.search);
  }
})();

function authorization() {
  const key = sessionStorage.getItem(API_KEY_SLOT);
  return key ? { authorization: `Bearer ${key}` } : {};
}

/// POSTs `body` to `path`; resolves to `{ ok, status, json, text }`, or null when superseded.
/// `key` names the request's slot (one in flight per slot). A 401 asks for an API key once and
/// sends the request again with it.
async function post(path, body, accept = "application/json", key = `${path} ${accept}`, asked = false) {
  if (inFlight[key]) inFlight[key].abort();
  const controller = new AbortController();
  inFlight[key] = controller;
  setPending(1);
  try {
    const response = await fetch(path, {
      method: "POST",
      headers: { "content-type": "application/json", accept, ...authorization() },
      body: JSON.stringify(body),
      signal: controller.signal,
    });
    if (response.status === 401 && !asked) {
      const entered = window.prompt("This service needs an API key:");
      if (entered) {
        sessionStorage.setItem(API_KEY_SLOT, entered.trim());
        delete inFlight[key];
        return post(path, body, accept, key, true);
      }
    }
    const text = await response.text();
    let json = null;
    try {
      json = JSON.parse(text);
    } catch {
      // CSV, or an answer that is not JSON: the caller has the text.
    }
    return { ok: response.ok, status: response.status, json, text };
  } catch (error) {
    if (error.name === "AbortError") return null;
    return { ok: false, status: 0, json: { title: "the service did not answer", detail: String(error) }, text: "" };
  } finally {
    if (inFlight[key] === controller) delete inFlight[key];
    setPending(-1);
  }
}

function problemText(json) {
  if (!json) return "the service answered with an error";
  return json.detail || json.title || "error";
}

/// Marks `panels` stale (the last answer that worked, shown faded and grey under a banner that
/// says why) or fresh again.
function markStale(panels, stale, why = "") {
  for (const name of panels) {
    const panel = document.querySelector(`[data-panel="${name}"]`);
    panel.classList.toggle("stale", stale);
    let banner = panel.querySelector(":scope > .stale-banner");
    if (!banner) {
      banner = document.createElement("p");
      banner.className = "stale-banner";
      banner.setAttribute("role", "status");
      panel.querySelector("h2").after(banner);
    }
    banner.hidden = !stale;
    banner.textContent = stale ? `Stale: the last answer that worked, not the current inputs'. ${why}` : "";
  }
}

// ---------------------------------------------------------------------------------------------
// Solve: the paper's figures for one case.

let lastSolve = null;
let lastPhase = null;

function fmt(v, digits = 4) {
  if (!Number.isFinite(v)) return "–";
  if (v !== 0 && (Math.abs(v) >= 1e5 || Math.abs(v) < 1e-3)) return v.toExponential(digits - 1);
  return Number(v.toPrecision(digits)).toString();
}

function verdictInWords(c) {
  const u = c.unilateral;
  const f = c.friction;
  const parts = [];
  if (u.ok) {
    parts.push(
      u.threshold > 0
        ? `the rear leg keeps at least ${fmt(u.threshold)} N (least ${fmt(u.min_normal_force)} N at t = ${fmt(u.time, 3)} s)`
        : `the rear leg never pulls (least normal force ${fmt(u.min_normal_force)} N at t = ${fmt(u.time, 3)} s)`,
    );
  } else {
    parts.push(
      u.threshold > 0
        ? `the ${u.leg} leg's normal force falls to ${fmt(u.min_normal_force)} N at t = ${fmt(u.time, 3)} s, below the ${fmt(u.threshold)} N required`
        : `the ${u.leg} leg would have to pull (normal force ${fmt(u.min_normal_force)} N at t = ${fmt(u.time, 3)} s)`,
    );
  }
  if (f.ok) {
    parts.push(`friction needs μ ≥ ${f.max_ratio.toFixed(3)} (μ = ${fmt(f.coefficient)} given)`);
  } else {
    parts.push(`the ${f.leg} foot slips: friction needs μ ≥ ${f.max_ratio.toFixed(3)} at t = ${fmt(f.time, 3)} s, but μ = ${fmt(f.coefficient)}`);
  }
  return `${c.feasible ? "feasible" : "infeasible"}: ${parts.join("; ")}`;
}

function renderSummary(r) {
  const s = r.summary;
  const verdict = $("verdict");
  verdict.textContent = verdictInWords(r.constraints);
  verdict.classList.toggle("bad", !r.constraints.feasible);
  showWarnings($("solve-warnings"), r.warnings);
  markWarnedInputs(r.warnings);
  const p = r.inputs.params;
  const weight = p.mass * p.gravity;
  const rows = [
    ["DSP duration t_f", r.duration, "s"],
    ["hip displacement", s.displacement, "m"],
    ["hip speed at start / end / mean", `${fmt(s.speed_start)} / ${fmt(s.speed_end)} / ${fmt(s.speed_mean)}`, "m/s"],
    ["rear force F_R at start / end", `${fmt(s.force_rear_start)} / ${fmt(s.force_rear_end)}`, "N"],
    ["… in body weights", `${fmt(s.force_rear_start / weight)} / ${fmt(s.force_rear_end / weight)}`, "× m g"],
    ["front force F_F at end", `${fmt(s.force_front_end, 6)} (${fmt(s.force_front_end / weight, 5)} × m g)`, "N"],
    ["rear angle at end θ_Rf", s.theta_rear_end, "rad"],
    ["front angle at start θ_Fi", s.theta_front_start, "rad"],
    ["front rate at end θ̇_Ff", s.theta_dot_front_end, "rad/s"],
    ["kinetic energy change", s.kinetic_energy_change, "J"],
    ["speed mismatch (periodicity)", r.periodicity.speed_mismatch, "m/s"],
  ];
  const table = document.createElement("table");
  for (const [name, value, unit] of rows) {
    const tr = table.insertRow();
    htmlLabel(tr.insertCell(), name);
    const cell = tr.insertCell();
    cell.textContent = typeof value === "number" ? fmt(value, 5) : value;
    cell.className = "num";
    tr.insertCell().textContent = unit;
  }
  const note = document.createElement("p");
  note.className = "note";
  note.textContent = `The service's verdict: ${r.constraints.verdict}`;
  $("summary").replaceChildren(table, note);
}

function renderSolve(r) {
  const tr = r.trajectory;
  const t = tr.t;
  plot($("plot-angles"), {
    xLabel: "t [s]",
    yLabel: "angle [rad]",
    series: [
      { x: t, y: tr.theta_rear, label: "θ_R rear", ...REAR },
      { x: t, y: tr.theta_front, label: "θ_F front", ...FRONT },
    ],
  });
  plot($("plot-rate"), {
    xLabel: "t [s]",
    yLabel: "θ̇ [rad/s]",
    series: [
      { x: t, y: tr.theta_dot_rear, label: "θ̇_R rear", ...REAR },
      { x: t, y: tr.theta_dot_front, label: "θ̇_F front", ...FRONT },
    ],
  });
  plot($("plot-accel"), {
    xLabel: "t [s]",
    yLabel: "θ̈ [rad/s²]",
    series: [
      { x: t, y: tr.theta_ddot_rear, label: "θ̈_R rear", ...REAR },
      { x: t, y: tr.theta_ddot_front, label: "θ̈_F front", ...FRONT },
    ],
    hlines: [{ y: 0 }],
  });

  const fit = r.summary.force_rear_fit;
  plot($("plot-forces"), {
    xLabel: "t [s]",
    yLabel: "leg force [N]",
    series: [
      { x: t, y: tr.force_rear, label: "F_R rear", ...REAR },
      { x: t, y: tr.force_front, label: "F_F front", ...FRONT },
      { x: [t[0], t[t.length - 1]], y: [fit.intercept + fit.slope * t[0], fit.intercept + fit.slope * t[t.length - 1]], label: "F_R fitted line", color: COLORS.fit, dash: "2 3", width: 1.5 },
    ],
  });
  $("fit").textContent = `Fitted line: F_R ≈ ${fmt(fit.intercept, 5)} N ${fit.slope < 0 ? "−" : "+"} ${fmt(Math.abs(fit.slope), 5)} N/s · t (adjusted R² = ${fit.adjusted_r2.toFixed(4)})`;

  plot($("plot-powers"), {
    xLabel: "t [s]",
    yLabel: "leg power [W]",
    series: [
      { x: t, y: tr.power_rear, label: "P_R rear", ...REAR },
      { x: t, y: tr.power_front, label: "P_F front", ...FRONT },
    ],
    hlines: [{ y: 0 }],
  });
  const work = r.summary.work;
  const table = $("work");
  table.replaceChildren();
  const head = table.createTHead().insertRow();
  for (const h of ["work [J]", "positive", "negative", "net"]) {
    const th = document.createElement("th");
    th.textContent = h;
    head.appendChild(th);
  }
  const body = table.createTBody();
  for (const [name, key] of [["rear leg", "rear"], ["front leg", "front"], ["both legs", "total"], ["combined limbs", "combined_limbs"]]) {
    const row = body.insertRow();
    row.insertCell().textContent = name;
    for (const part of ["positive", "negative", "net"]) {
      const cell = row.insertCell();
      cell.textContent = fmt(work[key][part], 4);
      cell.className = "num";
    }
  }

  const curve = r.epsilon_curve;
  if (curve && curve.duration.length) {
    // Trials that ended early (the hip turned back, the leg lay flat) have no miss to plot.
    const reached = curve.epsilon.map((e, i) => (curve.outcome[i] === "reached" ? e : NaN));
    const early = curve.duration
      .map((d, i) => ({ x: d, y: 0, bottom: true, shape: "cross", color: COLORS.reference, outcome: curve.outcome[i] }))
      .filter((m) => m.outcome !== "reached")
      .map((m, i) => ({ ...m, label: i === 0 ? "trial ended early" : "" }));
    plot($("plot-epsilon"), {
      xLabel: "trial duration t_f [s]",
      yLabel: "ε = θ_R(t_f) − θ_Rf [rad]",
      series: [{ x: curve.duration, y: reached, label: "ε(t_f)", ...REAR }],
      hlines: [{ y: 0, label: "ε = 0" }],
      markers: [...early, ...r.shooting.roots.map((root, i) => ({ x: root, y: 0, color: COLORS.front, shape: "diamond", label: i === 0 ? "root (the DSP duration)" : "another root" }))],
    });
    const others = curve.outcome.filter((o) => o !== "reached");
    $("roots").textContent =
      `Root${r.shooting.roots.length > 1 ? "s" : ""}: ${r.shooting.roots.map((x) => `${fmt(x, 6)} s`).join(", ")} ` +
      `(${r.shooting.iterations} Newton iterations, residual ${fmt(r.shooting.residual, 2)} rad).` +
      (others.length ? ` ${others.length} trial(s) of the curve ended early (${[...new Set(others)].join(", ")}).` : "");
  } else {
    plotMessage($("plot-epsilon"), "set “ε(t_f) points” above 0 to see the curve");
    $("roots").textContent = `Root: ${fmt(r.duration, 6)} s.`;
  }
}

const SOLVE_PANELS = ["summary", "kinematics", "forces", "powers", "epsilon"];

async function runSolve() {
  const form = readForm();
  const status = $("status");
  if (form.problems.length) {
    showFieldErrors(form.problems, "solve");
    status.textContent = "Fix the marked inputs.";
    status.className = "bad";
    markStale(SOLVE_PANELS, lastSolve !== null, "Fix the marked inputs.");
    return;
  }
  const body = { params: form.params, numerics: form.numerics, ...form.top };
  status.textContent = "Solving…";
  status.className = "";
  const started = performance.now();
  const answer = await post("/solve", body);
  if (!answer) return;
  const unplaced = showFieldErrors(answer.ok ? [] : (answer.json && answer.json.errors) || [], "solve");
  if (!answer.ok) {
    document.body.dataset.solve = "error";
    status.className = "bad";
    status.textContent =
      answer.json && answer.json.errors
        ? `Invalid input: ${answer.json.errors.map((e) => `${e.field}: ${e.message}`).join("; ")}`
        : `No solution: ${problemText(answer.json)}`;
    if (unplaced.length === 0 && answer.json && answer.json.errors) status.textContent = "Invalid input: see the marked fields.";
    markStale(SOLVE_PANELS, true, status.textContent);
    // A problem without a DSP says what about the inputs is probably wrong, as a 200 would.
    showWarnings($("solve-warnings"), (answer.json && answer.json.warnings) || []);
    markWarnedInputs((answer.json && answer.json.warnings) || []);
    $("download-json").disabled = true;
    $("download-csv").disabled = true;
    renderPhase();
    return;
  }
  lastSolve = { body, text: answer.text, json: answer.json };
  markStale(SOLVE_PANELS, false);
  renderSummary(answer.json);
  renderSolve(answer.json);
  document.body.dataset.solve = "ok";
  document.body.dataset.solves = String(Number(document.body.dataset.solves || 0) + 1);
  const warned = answer.json.warnings.length ? ` ${answer.json.warnings.length} warning(s): see the summary.` : "";
  status.textContent = `Solved: t_f = ${fmt(answer.json.duration, 6)} s (${Math.round(performance.now() - started)} ms).${warned}`;
  status.className = answer.json.warnings.length ? "warn" : "";
  $("download-json").disabled = false;
  $("download-csv").disabled = false;
  renderPhase();
  markReady("solve");
}

// ---------------------------------------------------------------------------------------------
// The parameter choices of the sweep and the families.

function fillChoices(select, chosen, onChange) {
  for (const [name, unit] of PARAMS) {
    const option = document.createElement("option");
    option.value = name;
    option.textContent = unit ? `${name} [${unit}]` : name;
    select.appendChild(option);
  }
  select.value = chosen;
  select.addEventListener("change", onChange);
}

/// The request's `params` with `parameter` left to the sweep: its alternative removed (the
/// service would refuse both), and a force given otherwise than in newtons replaced.
function paramsFor(parameter, params) {
  const out = { ...params };
  if (parameter === "speed_start") delete out.theta_dot_rear_start;
  if (parameter === "theta_dot_rear_start") delete out.speed_start;
  if (parameter === "front_force_end" && typeof out.front_force_end !== "number") delete out.front_force_end;
  return out;
}

/// A parameter's value as a legend names it: `L = 0.8 m`.
function valueLabel(parameter, v) {
  const unit = UNITS[parameter];
  return `${SYMBOLS[parameter] || parameter} = ${fmt(v, 4)}${unit ? ` ${unit}` : ""}`;
}

/// Shaded x spans over the runs of consecutive points for which `flag(i)` holds, each reaching
/// halfway to its neighbours.
function spansWhere(x, flag, color, label, kind) {
  const spans = [];
  const half = (i, j) => (x[i] + x[j]) / 2;
  for (let i = 0; i < x.length; i++) {
    if (!flag(i)) continue;
    let j = i;
    while (j + 1 < x.length && flag(j + 1)) j++;
    const x0 = i > 0 ? half(i - 1, i) : x[i] - (x.length > 1 ? (x[1] - x[0]) / 2 : 0.01);
    const x1 = j + 1 < x.length ? half(j, j + 1) : x[j] + (x.length > 1 ? (x[j] - x[j - 1 >= 0 ? j - 1 : j]) / 2 : 0.01);
    spans.push({ x0, x1, color, label: spans.length === 0 ? label : "", kind });
    i = j;
  }
  return spans;
}

// ---------------------------------------------------------------------------------------------
// Sweep: duration, work (Figs. 10, 11) and the constraints against one parameter, with the
// points without a DSP and the infeasible ones marked.

async function runSweep() {
  const form = readForm();
  const parameter = $("sweep-parameter").value;
  const problems = [];
  const start = readNumber($("sweep-start"), problems);
  const stop = readNumber($("sweep-stop"), problems);
  const steps = readNumber($("sweep-steps"), problems);
  const error = $("sweep-error");
  if (form.problems.length || problems.length) {
    error.textContent = problems.length ? "the range needs numbers" : "";
    markStale(["sweep"], redraws.has($("plot-sweep-duration")), "The inputs need numbers.");
    return;
  }
  const params = paramsFor(parameter, form.params);
  const answer = await post("/sweep", { params, numerics: form.numerics, vary: [{ parameter, start, stop, steps }] });
  if (!answer) return;
  if (!answer.ok) {
    const unplaced = showFieldErrors((answer.json && answer.json.errors) || [], "sweep");
    error.textContent = unplaced.length ? unplaced.map((e) => `${e.field}: ${e.message}`).join("; ") : problemText(answer.json);
    markStale(["sweep"], true, error.textContent);
    return;
  }
  showFieldErrors([], "sweep");
  error.textContent = "";
  markStale(["sweep"], false);
  renderSweep(answer.json, parameter, params[parameter]);
  document.body.dataset.sweeps = String(Number(document.body.dataset.sweeps || 0) + 1);
  markReady("sweep");
}

function renderSweep(r, parameter, current) {
  const unit = UNITS[parameter];
  const xLabel = unit ? `${parameter} [${unit}]` : parameter;
  const x = r.points.map((p) => p.values[parameter]);
  const solved = (i) => r.points[i].status === "ok";
  const infeasible = (i) => solved(i) && !r.points[i].constraints.feasible;
  const ok = (f) => r.points.map((p) => (p.status === "ok" ? f(p) : NaN));
  const spans = [
    ...spansWhere(x, infeasible, COLORS.infeasible, "solved, infeasible", "infeasible"),
    ...spansWhere(x, (i) => !solved(i), COLORS.noDsp, "no DSP", "no-dsp"),
  ];
  // Few points: each is marked, the infeasible ones by an open triangle, the ones without a
  // DSP by a cross. Many: the shaded spans alone, so that markers never merge into a band.
  const few = r.points.length <= 40;
  const noDsp = few ? r.points.map((p, i) => ({ i, p })).filter(({ i }) => !solved(i)).map(({ i }) => ({ x: x[i], y: 0, bottom: true, shape: "cross", color: COLORS.reference })) : [];
  const pointMarks = (y, color) =>
    few
      ? y.map((v, i) => ({ x: x[i], y: v, color, shape: infeasible(i) ? "triangle" : "circle", r: infeasible(i) ? 5 : 2.5, fill: infeasible(i) ? "white" : color })).filter((m) => Number.isFinite(m.y))
      : [];
  const vlines = Number.isFinite(current) ? [{ x: current, label: "current value" }] : [];
  const base = { xLabel, xLabelVerbatim: true, spans, vlines };
  const duration = ok((p) => p.duration);
  plot($("plot-sweep-duration"), {
    ...base,
    yLabel: "DSP duration t_f [s]",
    series: [{ x, y: duration, label: "t_f", ...REAR }],
    markers: [...pointMarks(duration, COLORS.rear), ...noDsp],
  });
  plot($("plot-sweep-work"), {
    ...base,
    yLabel: "work, both legs [J]",
    series: [
      { x, y: ok((p) => p.summary.work.total.positive), label: "W⁺ total", color: COLORS.third, dash: "none" },
      { x, y: ok((p) => p.summary.work.total.negative), label: "W⁻ total", color: COLORS.fourth, dash: "8 4" },
      { x, y: ok((p) => p.summary.work.total.net), label: "net", color: COLORS.fit, dash: "2 3" },
      { x, y: ok((p) => p.summary.work.combined_limbs.positive), label: "combined limbs W⁺", color: COLORS.fifth, dash: "10 3 2 3" },
    ],
    markers: noDsp,
    hlines: [{ y: 0 }],
  });
  plot($("plot-sweep-legs"), {
    ...base,
    yLabel: "work of each leg [J]",
    series: [
      { x, y: ok((p) => p.summary.work.rear.positive), label: "rear W⁺", ...REAR },
      { x, y: ok((p) => p.summary.work.rear.negative), label: "rear W⁻", color: COLORS.rear, dash: "2 3" },
      { x, y: ok((p) => p.summary.work.front.positive), label: "front W⁺", color: COLORS.front, dash: "10 3 2 3" },
      { x, y: ok((p) => p.summary.work.front.negative), label: "front W⁻", ...FRONT },
    ],
    markers: noDsp,
    hlines: [{ y: 0 }],
  });
  // m g at each point: the swept mass or gravity where that is the parameter.
  const weight = (p) => (p.values.mass ?? r.inputs.params.mass) * (p.values.gravity ?? r.inputs.params.gravity);
  plot($("plot-sweep-constraints"), {
    ...base,
    yLabel: "μ, F_n ÷ m g [–]",
    series: [
      { x, y: ok((p) => p.constraints.friction.max_ratio), label: "μ needed", color: COLORS.third, dash: "none" },
      { x, y: ok((p) => p.constraints.unilateral.min_normal_force / weight(p)), label: "least rear F_n ÷ m g", color: COLORS.fourth, dash: "8 4" },
    ],
    markers: [...pointMarks(ok((p) => p.constraints.friction.max_ratio), COLORS.third), ...noDsp],
    hlines: [{ y: r.inputs.params.friction_coefficient, label: "μ given", color: COLORS.third, dash: "3 3" }, { y: 0 }],
  });
  const failed = r.points.filter((p) => p.status !== "ok");
  const bad = r.points.filter((p, i) => infeasible(i));
  $("sweep-note").textContent =
    `${r.points.length} points: ${r.points.length - failed.length} solved (${bad.length} of them infeasible, shaded), ${failed.length} without a DSP (shaded grey` +
    (few ? ", crossed" : "") +
    ").";
  if (bad.length) $("sweep-note").textContent += ` First infeasible: ${parameter} = ${fmt(bad[0].values[parameter])}: ${bad[0].constraints.verdict}.`;
  if (failed.length) $("sweep-note").textContent += ` First without a DSP: ${failed[0].error}`;
  showWarnings($("sweep-warnings"), r.warnings, (i) => valueLabel(parameter, r.points[i].values[parameter]));
}

// ---------------------------------------------------------------------------------------------
// Families: several values of one parameter, one curve each, over time (the paper's Figs. 5, 6,
// 8 and 9 vary L): one /sweep with `points` and their trajectories.

const FAMILY_PLOTS = [
  ["plot-family-theta-rear", "theta_rear", "θ_R rear leg angle [rad]", "Fig. 5"],
  ["plot-family-theta-dot-rear", "theta_dot_rear", "θ̇_R rear leg rate [rad/s]", "Fig. 5"],
  ["plot-family-theta-front", "theta_front", "θ_F front leg angle [rad]", "Fig. 6"],
  ["plot-family-theta-dot-front", "theta_dot_front", "θ̇_F front leg rate [rad/s]", "Fig. 6"],
  ["plot-family-length-rear", "length_rear", "r_R rear leg length [m]", "Fig. 8"],
  ["plot-family-length-front", "length_front", "r_F front leg length [m]", "Fig. 8"],
  ["plot-family-force-rear", "force_rear", "F_R rear leg force [N]", "Fig. 9"],
  ["plot-family-force-front", "force_front", "F_F front leg force [N]", "Fig. 9"],
];

/// `count` evenly spaced values over a parameter's presentation range, rounded for reading.
function familyDefaults(parameter, count = 6) {
  const [lo, hi] = SWEEP_RANGES[parameter] || [0, 1];
  return Array.from({ length: count }, (_, i) => Number((lo + ((hi - lo) * i) / (count - 1)).toPrecision(3)));
}

async function runFamilies() {
  const form = readForm();
  const parameter = $("families-parameter").value;
  const error = $("families-error");
  const text = $("families-values").value;
  const values = text
    .split(/[\s,;]+/)
    .filter((v) => v !== "")
    .map(Number);
  if (form.problems.length || values.length === 0 || values.some((v) => !Number.isFinite(v))) {
    error.textContent = form.problems.length ? "" : "the values need numbers, separated by commas";
    markStale(["families"], redraws.has($(FAMILY_PLOTS[0][0])), "The inputs need numbers.");
    return;
  }
  if (values.length > 8) {
    error.textContent = "at most 8 values, one colour and line style each";
    markStale(["families"], redraws.has($(FAMILY_PLOTS[0][0])), error.textContent);
    return;
  }
  const request = {
    params: paramsFor(parameter, form.params),
    numerics: form.numerics,
    points: values.map((v) => ({ [parameter]: v })),
    include_trajectories: true,
    samples: 101,
  };
  const answer = await post("/sweep", request, "application/json", "families");
  if (!answer) return;
  if (!answer.ok) {
    const problems = (answer.json && answer.json.errors) || [];
    error.textContent = problems.length ? problems.map((e) => `${e.field.replace(/^points\[(\d+)\]/, (_, i) => `value ${Number(i) + 1}`)}: ${e.message}`).join("; ") : problemText(answer.json);
    markStale(["families"], true, error.textContent);
    return;
  }
  error.textContent = "";
  markStale(["families"], false);
  renderFamilies(answer.json, parameter, values);
  document.body.dataset.families = String(Number(document.body.dataset.families || 0) + 1);
  markReady("families");
}

function renderFamilies(r, parameter, values) {
  const legend = $("families-legend");
  legend.replaceChildren();
  const styles = values.map((_, i) => familyStyle(i));
  r.points.forEach((p, i) => {
    const item = document.createElement("li");
    const swatch = document.createElementNS(SVG_NS, "svg");
    swatch.setAttribute("viewBox", "0 0 34 12");
    swatch.setAttribute("class", "swatch");
    el("line", { x1: 1, x2: 33, y1: 6, y2: 6, stroke: styles[i].color, "stroke-width": 2.5, "stroke-dasharray": styles[i].dash, "stroke-linecap": "round" }, swatch);
    item.appendChild(swatch);
    htmlLabel(item, valueLabel(parameter, values[i]));
    if (p.status !== "ok") {
      item.classList.add("no-dsp");
      item.append(" — no DSP");
    } else if (!p.constraints.feasible) {
      item.classList.add("infeasible");
      item.append(" — infeasible");
    }
    legend.appendChild(item);
  });
  for (const [id, key, yLabel, figure] of FAMILY_PLOTS) {
    const series = r.points
      .map((p, i) => ({ p, i }))
      .filter(({ p }) => p.status === "ok")
      .map(({ p, i }) => ({ x: p.trajectory.t, y: p.trajectory[key], label: valueLabel(parameter, values[i]), family: i, width: 2, ...styles[i] }));
    if (series.length === 0) {
      plotMessage($(id), "no value has a DSP");
      continue;
    }
    plot($(id), { xLabel: `t [s]   (${figure})`, yLabel, series, legend: false });
  }
  const failed = r.points.map((p, i) => ({ p, i })).filter(({ p }) => p.status !== "ok");
  const infeasible = r.points.filter((p) => p.status === "ok" && !p.constraints.feasible).length;
  $("families-note").textContent =
    `${r.points.length} values, one curve each (colour and line style as in the legend): ${r.points.length - failed.length} solved` +
    (infeasible ? ` (${infeasible} infeasible)` : "") +
    (failed.length ? `; no DSP at ${failed.map(({ i }) => valueLabel(parameter, values[i])).join(", ")} (${failed[0].p.error})` : "") +
    ".";
  showWarnings($("families-warnings"), r.warnings, (i) => valueLabel(parameter, values[i]));
}

// ---------------------------------------------------------------------------------------------
// Phase portrait of the rear leg, with the DSP of the solve on it: its start state and its own
// trajectory.

const OUTCOMES = {
  reaches_target: { words: "reaches the target", color: OKABE_ITO[2], dash: "none" },
  turns_back: { words: "turns back", color: OKABE_ITO[4], dash: "8 4" },
  falls: { words: "falls", color: OKABE_ITO[3], dash: "2 3" },
  horizon: { words: "none within the horizon", color: "#6b7280", dash: "10 3 2 3" },
};

async function runPhase() {
  const form = readForm();
  const problems = [];
  const read = (id) => readNumber($(id), problems);
  const request = {
    params: form.params,
    numerics: form.numerics,
    forcing: $("phase-forcing").value,
    theta: { min: read("phase-theta-min"), max: read("phase-theta-max"), steps: read("phase-theta-steps") },
    theta_dot: { min: read("phase-theta-dot-min"), max: read("phase-theta-dot-max"), steps: read("phase-theta-dot-steps") },
    horizon: read("phase-horizon"),
  };
  const error = $("phase-error");
  if (form.problems.length || problems.length) {
    error.textContent = problems.length ? "the grid needs numbers" : "";
    markStale(["phase"], lastPhase !== null, "The inputs need numbers.");
    return;
  }
  const answer = await post("/phase-plane", request);
  if (!answer) return;
  if (!answer.ok) {
    const unplaced = showFieldErrors((answer.json && answer.json.errors) || [], "phase");
    error.textContent = unplaced.length ? unplaced.map((e) => `${e.field}: ${e.message}`).join("; ") : problemText(answer.json);
    markStale(["phase"], true, error.textContent);
    return;
  }
  showFieldErrors([], "phase");
  error.textContent = "";
  markStale(["phase"], false);
  lastPhase = { json: answer.json, request };
  renderPhase();
  markReady("phase");
}

/// Draws the last portrait, with the last solve's DSP on it when that solve is of the same
/// inputs and succeeded.
function renderPhase() {
  if (!lastPhase) return;
  const r = lastPhase.json;
  const request = lastPhase.request;
  const solve = lastSolve && document.body.dataset.solve === "ok" ? lastSolve.json : null;
  const series = [];
  const seen = new Set();
  for (const tr of r.trajectories) {
    const o = OUTCOMES[tr.outcome];
    const label = seen.has(tr.outcome) ? "" : o.words;
    seen.add(tr.outcome);
    series.push({ x: tr.theta, y: tr.theta_dot, label, color: o.color, dash: o.dash, width: 1.6 });
  }
  r.nullclines.forEach((n, i) => series.push({ x: n.theta, y: n.theta_dot, label: i === 0 ? "nullcline θ̈_R = 0" : "", color: COLORS.fit, dash: "1 3", width: 1.5 }));
  const markers = [
    ...r.equilibria.map((e, i) => ({ x: e.theta, y: e.theta_dot, color: COLORS.fit, label: i === 0 ? "equilibrium" : "" })),
    ...r.trajectories.map((tr) => ({ x: tr.theta_start, y: tr.theta_dot_start, color: OUTCOMES[tr.outcome].color, r: 2.2, fill: OUTCOMES[tr.outcome].color })),
  ];
  if (solve) {
    const t = solve.trajectory;
    series.push({ x: t.theta_rear, y: t.theta_dot_rear, label: "this DSP, 0 to t_f", color: COLORS.fit, dash: "none", width: 3.5, overlay: true });
    markers.push({ x: t.theta_rear[0], y: t.theta_dot_rear[0], color: COLORS.fit, shape: "diamond", r: 5.5, label: "its start state (θ_Ri, θ̇_Ri)" });
  }
  // Every path to its end: the domain holds every trajectory, the DSP, the target and the grid.
  const allTheta = [...r.trajectories.flatMap((tr) => tr.theta), r.theta_target, request.theta.min, request.theta.max, ...(solve ? solve.trajectory.theta_rear : [])];
  const allRate = [...r.trajectories.flatMap((tr) => tr.theta_dot), request.theta_dot.min, request.theta_dot.max, 0, ...(solve ? solve.trajectory.theta_dot_rear : [])];
  const xDomain = extent(allTheta, 0.04);
  const yDomain = extent(allRate, 0.06);
  // Arrows of the vector field, scaled so the longest is one grid cell.
  const f = r.vector_field;
  let longest = 0;
  for (let i = 0; i < f.theta.length; i++) longest = Math.max(longest, Math.hypot(f.theta_dot[i] / (xDomain[1] - xDomain[0]), f.theta_ddot[i] / (yDomain[1] - yDomain[0])));
  const cell = 1 / Math.max(Math.sqrt(f.theta.length), 1);
  const scale = longest > 0 ? (0.8 * cell) / longest : 0;
  const arrows = f.theta.map((th, i) => ({ x: th, y: f.theta_dot[i], dx: f.theta_dot[i] * scale, dy: f.theta_ddot[i] * scale }));
  plot($("plot-phase"), {
    xLabel: "θ_R [rad]",
    yLabel: "θ̇_R [rad/s]",
    xDomain,
    yDomain,
    series,
    arrows,
    vlines: [{ x: r.theta_target, label: `target θ_Rf = ${fmt(r.theta_target)} rad`, color: COLORS.rear, dash: "6 3" }],
    hlines: [{ y: 0 }],
    markers,
  });
  const counts = {};
  for (const tr of r.trajectories) counts[tr.outcome] = (counts[tr.outcome] || 0) + 1;
  $("phase-note").textContent =
    `${r.trajectories.length} start states: ` +
    Object.entries(counts)
      .map(([k, n]) => `${n} ${OUTCOMES[k].words}`)
      .join(", ") +
    `. Field and nullclines drawn at t = ${fmt(f.time, 3)} s` +
    (r.ramp_duration ? ` of the ${fmt(r.ramp_duration, 4)} s ramp.` : " (no front force).") +
    (solve ? ` The thick black path is this DSP, from its start state (the diamond) to θ_Rf.` : " This DSP is not drawn: the solve failed.");
  showWarnings($("phase-warnings"), r.warnings);
}

// ---------------------------------------------------------------------------------------------
// Parameter study: a tornado of elasticities at the current inputs, Sobol indices over ±10 % of
// them, and the optimiser with its path and a button that loads the optimum into the form.

/// The outputs offered (a presentation choice; the service names and checks them).
const STUDY_OUTPUTS = [
  "duration", "force_rear_end", "force_rear_min", "work_total_positive", "work_total_negative",
  "work_total_net", "work_combined_positive", "work_total_positive_per_metre",
  "work_combined_positive_per_metre", "speed_end", "speed_mismatch", "unilateral_margin", "friction_margin",
];
/// The inputs a Sobol study varies by ±10 % of the form's values (those the motion depends on).
const SOBOL_INPUTS = ["foot_separation", "theta_rear_start", "theta_front_end", "front_force_end", "mass"];
let lastOptimum = null;

function fillStudyChoices() {
  const option = (select, value, text) => {
    const o = document.createElement("option");
    o.value = value;
    o.textContent = text;
    select.appendChild(o);
  };
  for (const id of ["study-output", "optimize-objective"]) {
    for (const name of STUDY_OUTPUTS) option($(id), name, name);
  }
  $("study-output").value = "duration";
  $("optimize-objective").value = "work_total_positive_per_metre";
  const parameter = $("optimize-parameter");
  for (const [name, unit] of PARAMS) {
    if (name === "min_normal_force" || name === "friction_coefficient") continue;
    option(parameter, name, unit ? `${name} [${unit}]` : name);
  }
  parameter.value = "foot_separation";
  parameter.addEventListener("change", () => {
    const [low, high] = SWEEP_RANGES[parameter.value];
    $("optimize-low").value = low;
    $("optimize-high").value = high;
  });
}

/// Horizontal bars from zero: `bars` of `{ label, value, error, cls }`, largest magnitude first.
/// Drawn at the plot's shown width (as `plot` is), and again when it changes.
function drawBars(svg, bars, options) {
  redraws.set(svg, () => drawBars(svg, bars, options));
  const { title, xLabel, low, high, whiskers } = options;
  const { width, height } = plotSize(svg);
  svg.replaceChildren();
  const left = Math.min(190, Math.round(width * 0.36)), right = width - 20, top = 30, bottom = height - 36;
  const lo = Math.min(0, low ?? Math.min(...bars.map((b) => b.value - (b.error || 0))));
  const hi = Math.max(0, high ?? Math.max(...bars.map((b) => b.value + (b.error || 0))));
  const span = hi - lo || 1;
  const x = (v) => left + ((v - lo) / span) * (right - left);
  const rowHeight = (bottom - top) / Math.max(bars.length, 1);
  const heading = el("text", { x: width / 2, y: 16, "text-anchor": "middle", "font-size": 12, fill: COLORS.axis }, svg);
  heading.textContent = title;
  // A title wider than the plot is shrunk to fit, never below 10 px.
  const room = width - 8;
  const measured = heading.getComputedTextLength ? heading.getComputedTextLength() : 0;
  if (measured > room) heading.setAttribute("font-size", String(Math.max(10, (12 * room) / measured)));
  const { ticks, step } = niceTicks(lo, hi, Math.max(2, Math.round((right - left) / 70)));
  for (const t of ticks) {
    el("line", { x1: x(t), x2: x(t), y1: top, y2: bottom, stroke: COLORS.grid }, svg);
    el("text", { x: x(t), y: bottom + 15, "text-anchor": "middle", "font-size": 12, fill: COLORS.axis }, svg).textContent = formatTick(t, step);
  }
  el("line", { x1: x(0), x2: x(0), y1: top, y2: bottom, stroke: COLORS.axis, class: "reference" }, svg);
  el("text", { x: (left + right) / 2, y: height - 6, "text-anchor": "middle", "font-size": 12, fill: COLORS.axis }, svg).textContent = xLabel;
  bars.forEach((b, i) => {
    const y = top + i * rowHeight;
    const barHeight = Math.max(rowHeight * (b.thin ? 0.35 : 0.7), 2);
    const offset = b.thin ? rowHeight * 0.55 : rowHeight * 0.15;
    const x0 = x(Math.min(0, b.value)), x1 = x(Math.max(0, b.value));
    const bar = el("rect", { x: x0, y: y + offset, width: Math.max(x1 - x0, 0.5), height: barHeight, class: `bar ${b.cls}` }, svg);
    bar.dataset.value = String(b.value);
    if (whiskers && b.interval) {
      const [a, c] = b.interval;
      el("line", { x1: x(a), x2: x(c), y1: y + offset + barHeight / 2, y2: y + offset + barHeight / 2, class: "whisker" }, svg);
    }
    if (b.label) el("text", { x: left - 6, y: y + rowHeight / 2 + 4, "text-anchor": "end", class: "bar-label" }, svg).textContent = b.label;
  });
}

async function runTornado() {
  const form = readForm();
  if (form.problems.length) return;
  const output = $("study-output").value;
  const answer = await post("/sensitivity", { params: form.params, numerics: form.numerics, outputs: [output] });
  if (!answer) return;
  const error = $("study-error");
  if (!answer.ok) {
    error.textContent = problemText(answer.json);
    markStale(["study"], true, error.textContent);
    return;
  }
  error.textContent = "";
  markStale(["study"], false);
  const rows = answer.json.local.rows.filter((r) => r.elasticity !== undefined);
  rows.sort((a, b) => Math.abs(b.elasticity) - Math.abs(a.elasticity));
  drawBars($("plot-tornado"), rows.map((r) => ({
    label: r.input,
    value: r.elasticity,
    error: r.elasticity_error,
    cls: r.elasticity >= 0 ? "positive" : "negative",
  })), { title: `elasticity of ${output} (∂y/∂x · x/y) at the current inputs`, xLabel: "elasticity [–]" });
  $("study-note").textContent =
    `Elasticities from ${answer.json.local.solves} solve and ${answer.json.local.integrations} sensitivity integrations (exact derivatives).` +
    (rows.some((r) => r.derivation === "kink") ? " A kink (two tied branches) is shown as the mean of its branches." : "");
  document.body.dataset.tornados = String(Number(document.body.dataset.tornados || 0) + 1);
  markReady("tornado");
}

async function runSobol() {
  const form = readForm();
  if (form.problems.length) return;
  const output = $("study-output").value;
  const ranges = [];
  for (const name of SOBOL_INPUTS) {
    const v = form.params[name];
    if (typeof v !== "number" || v === 0) continue;
    const [a, b] = [v * 0.9, v * 1.1];
    ranges.push({ parameter: name, low: Math.min(a, b), high: Math.max(a, b) });
  }
  const rate = radio("start_rate");
  const v = form.params[rate];
  if (typeof v === "number") ranges.push({ parameter: rate, low: Math.min(v * 0.9, v * 1.1), high: Math.max(v * 0.9, v * 1.1) });
  const answer = await post("/sensitivity", { params: form.params, numerics: form.numerics, method: "sobol", ranges, outputs: [output], samples: 256, seed: 1 });
  if (!answer) return;
  if (!answer.ok) {
    $("study-error").textContent = problemText(answer.json);
    plotMessage($("plot-sobol"), "no indices: " + problemText(answer.json));
    return;
  }
  const sobol = answer.json.sobol;
  const bars = [];
  for (const r of sobol.rows) {
    bars.push({ label: r.input, value: r.first, interval: [r.first_low, r.first_high], cls: "first" });
    bars.push({ label: "", value: r.total, interval: [r.total_low, r.total_high], cls: "total", thin: true });
  }
  if (!bars.length) {
    plotMessage($("plot-sobol"), `${output} does not vary over these ranges`);
  } else {
    drawBars($("plot-sobol"), bars, { title: `Sobol indices of ${output}: first order (dark), total (light), 95 % intervals`, xLabel: "index [–]", low: 0, high: 1, whiskers: true });
  }
  $("study-note").textContent =
    `Sobol: ${sobol.evaluations} solves over ±10 % of ${ranges.length} inputs (uniform, N = ${sobol.samples}, seed ${sobol.seed})` +
    (sobol.rows_left_out ? `; ${sobol.rows_left_out} rows left out (a point without a DSP).` : "; every point had a DSP.");
  document.body.dataset.sobols = String(Number(document.body.dataset.sobols || 0) + 1);
}

async function runOptimize() {
  const form = readForm();
  const problems = [];
  const low = readNumber($("optimize-low"), problems);
  const high = readNumber($("optimize-high"), problems);
  const error = $("optimize-error");
  if (form.problems.length || problems.length) {
    error.textContent = problems.length ? "the bounds need numbers" : "";
    return;
  }
  const parameter = $("optimize-parameter").value;
  const params = paramsFor(parameter, form.params);
  const constraints = [];
  if ($("optimize-feasible").checked) constraints.push({ kind: "feasible" });
  if ($("optimize-periodic").checked) constraints.push({ kind: "periodic" });
  const request = {
    params, numerics: form.numerics, goal: $("optimize-goal").value, objective: $("optimize-objective").value,
    inputs: [{ parameter, low, high }], constraints, samples: 2,
  };
  const answer = await post("/optimize", request);
  if (!answer) return;
  if (!answer.ok) {
    const unplaced = showFieldErrors((answer.json && answer.json.errors) || [], "optimize");
    error.textContent = unplaced.length ? unplaced.map((e) => `${e.field}: ${e.message}`).join("; ") : problemText(answer.json);
    return;
  }
  showFieldErrors([], "optimize");
  error.textContent = "";
  const o = answer.json;
  const evaluation = o.path.objective.map((_, i) => i + 1);
  const feasibleOnly = o.path.objective.map((y, i) => (o.path.feasible[i] && y !== null ? y : NaN));
  plot($("plot-optimize"), {
    xLabel: "evaluation",
    xLabelVerbatim: true,
    yLabel: `${o.objective.output.replaceAll("_", " ")} [${displayUnit(o.objective.unit) || "–"}]`,
    series: [
      { x: evaluation, y: o.path.objective.map((y) => (y === null ? NaN : y)), label: "every evaluation", color: COLORS.reference, dash: "2 3" },
      { x: evaluation, y: feasibleOnly, label: "constraints met", ...REAR, width: 2 },
    ],
    hlines: [{ y: o.objective.value }],
  });
  const input = o.optimum[0];
  lastOptimum = { parameter: input.parameter, value: input.value };
  $("optimize-load").disabled = o.outcome !== "optimal";
  const unit = UNITS[input.parameter] ? ` ${UNITS[input.parameter]}` : "";
  $("optimize-note").textContent = o.outcome === "optimal"
    ? `Optimum: ${input.parameter} = ${fmt(input.value, 6)}${unit}${input.at_bound ? " (at a bound)" : ""}, ` +
      `${o.objective.output} = ${fmt(o.objective.value, 6)} ${displayUnit(o.objective.unit)}; ${o.evaluations} solves, ${o.stop.description}. ` +
      placeText(o.diagnosis)
    : `Infeasible: ${o.infeasible.constraint} cannot be met (best margin ${fmt(o.infeasible.margin, 4)}); the closest point is ${input.parameter} = ${fmt(input.value, 6)}${unit}.`;
  $("optimize-note").dataset.place = o.diagnosis.place;
  showWarnings($("optimize-warnings"), o.warnings);
  document.body.dataset.optimizations = String(Number(document.body.dataset.optimizations || 0) + 1);
}

/// What the answer's `diagnosis` says of where the optimum lies, in words: an interior minimum,
/// or the edge of a constraint, a bound or a flat objective (the service's warnings say more).
function placeText(d) {
  const active = d.active_constraints.map((a) => a.name).join(", ");
  const spread = d.starts.agree ? "" : ` The starts disagree (${d.starts.feasible} of ${d.starts.total} feasible).`;
  switch (d.place) {
    case "interior":
      return `An interior optimum: the objective turns at it.${spread}`;
    case "constraint_edge":
      return `Not an interior optimum: it sits on the edge of ${active || "a constraint"} (margin 0); past the edge the objective would still improve.${spread}`;
    case "bound":
      return `Not an interior optimum: it sits on a bound of the range searched; past it the objective would still improve.${spread}`;
    case "flat":
      return `The objective is flat over the range (it varies by ${fmt(d.objective_range, 3)}): any point is as good.${spread}`;
    default:
      return spread;
  }
}

function loadOptimum() {
  if (!lastOptimum) return;
  const { parameter, value } = lastOptimum;
  if (parameter === "speed_start" || parameter === "theta_dot_rear_start") {
    document.querySelector(`input[name="start_rate"][value="${parameter}"]`).checked = true;
  }
  if (parameter === "front_force_end") {
    document.querySelector('input[name="front_force_mode"][value="newtons"]').checked = true;
  }
  $(parameter).value = String(value);
  showChoices();
  showDerived();
  schedule(...INPUT_RUNNERS);
}


// ---------------------------------------------------------------------------------------------
// The whole step: a periodic gait from the form's inputs (the first guess), its stride's forces
// for both feet and the hip's speed, the double supports shaded.

async function runGait() {
  const form = readForm();
  const problems = [];
  const error = $("gait-error");
  const periodic = { solve_for: $("gait-solve-for").value.split(",") };
  for (const [name, id] of [["speed_mean", "gait-speed-mean"], ["cadence", "gait-cadence"], ["dsp_fraction", "gait-dsp-fraction"]]) {
    if ($(id).value.trim() !== "") periodic[name] = readNumber($(id), problems);
  }
  if (form.problems.length || problems.length) {
    error.textContent = problems.length ? "the targets need numbers" : "";
    return;
  }
  const params = { ...form.params, front_force_end: "constant_height" };
  const answer = await post("/gait", { params, numerics: form.numerics, periodic, samples_per_phase: 61 });
  if (!answer) return;
  if (!answer.ok) {
    const unplaced = showFieldErrors((answer.json && answer.json.errors) || [], "gait");
    error.textContent = unplaced.length ? unplaced.map((e) => `${e.field}: ${e.message}`).join("; ") : problemText(answer.json);
    markStale(["gait"], redraws.has($("plot-gait-vertical")), error.textContent);
    return;
  }
  showFieldErrors([], "gait");
  error.textContent = "";
  markStale(["gait"], false);
  renderGait(answer.json);
  document.body.dataset.gaits = String(Number(document.body.dataset.gaits || 0) + 1);
}

function renderGait(r) {
  const s = r.stride;
  const x = s.percent;
  const weight = r.inputs.params.mass * r.inputs.params.gravity;
  const spans = spansWhere(x, (i) => s.phase[i] === "double_support", COLORS.doubleSupport, "double support", "dsp");
  const base = { xLabel: "stride [%]", xLabelVerbatim: true, spans };
  plot($("plot-gait-vertical"), {
    ...base,
    yLabel: "vertical force ÷ m g [–]",
    series: [
      { x, y: s.vertical_reference.map((v) => v / weight), label: "reference foot", ...REAR },
      { x, y: s.vertical_other.map((v) => v / weight), label: "other foot", ...FRONT },
    ],
    hlines: [{ y: 1, label: "1 body weight" }, { y: 0 }],
  });
  plot($("plot-gait-fore-aft"), {
    ...base,
    yLabel: "fore-aft force ÷ m g [–]",
    series: [
      { x, y: s.fore_aft_reference.map((v) => v / weight), label: "reference foot", ...REAR },
      { x, y: s.fore_aft_other.map((v) => v / weight), label: "other foot", ...FRONT },
    ],
    hlines: [{ y: 0 }],
  });
  plot($("plot-gait-speed"), {
    ...base,
    yLabel: "hip speed [m/s]",
    series: [{ x, y: s.hip_velocity, label: "hip speed", color: COLORS.third, dash: "none" }],
  });
  const m = r.step.summary;
  const solved = r.periodic.unknowns.map((u) => `${u.input} = ${fmt(u.value, 6)}`).join(", ");
  const worst = Math.max(...r.periodic.residuals.map((q) => Math.abs(q.value)));
  $("gait-note").textContent =
    `Periodic: ${solved} (${r.periodic.method.replaceAll("_", " ")}, ${r.periodic.iterations} iterations, largest residual ${worst.toExponential(1)}). ` +
    `Step ${fmt(m.step_duration)} s, cadence ${fmt(m.cadence)} steps/min, walking speed ${fmt(m.step_speed_mean)} m/s, ` +
    `each DSP ${fmt(50 * m.dsp_fraction, 3)} % of the stride; ${fmt(r.step.work.positive_per_metre)} J/m. ` +
    `The single support's vertical force is flat at one body weight: people show two peaks of about 1.1–1.2 and a valley of about 0.8.`;
}

// ---------------------------------------------------------------------------------------------
// Wiring: debounced reruns, readiness for the browser test, downloads, redrawing on resize.

const timers = {};
const RUNNERS = { solve: runSolve, sweep: runSweep, phase: runPhase, families: runFamilies, tornado: runTornado };
/// What an input of the form changes.
const INPUT_RUNNERS = ["solve", "sweep", "phase", "families", "tornado"];
const ready = new Set();

function markReady(what) {
  ready.add(what);
  if (ready.size === Object.keys(RUNNERS).length) document.body.dataset.state = "ready";
}

function schedule(...what) {
  for (const w of what) {
    if (!timers[w]) setPending(1);
    clearTimeout(timers[w]);
    timers[w] = setTimeout(() => {
      delete timers[w];
      setPending(-1);
      RUNNERS[w]();
    }, DEBOUNCE_MS);
  }
}

function download(name, type, text) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = document.createElement("a");
  a.href = url;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/// Shows the inputs of the chosen start rate and front force only.
function showChoices() {
  for (const div of document.querySelectorAll("[data-alternative]")) div.hidden = div.dataset.alternative !== radio("start_rate");
  const mode = radio("front_force_mode");
  $("front_force_newtons").hidden = mode !== "newtons";
  $("front_force_multiple").hidden = mode !== "body_weights";
}

async function start() {
  document.body.dataset.pending = "0";
  try {
    await loadSpec();
  } catch (error) {
    $("status").textContent = `The service's description could not be read: ${error.message}`;
    document.body.dataset.state = "error";
    return;
  }
  fillChoices($("sweep-parameter"), "foot_separation", () => {
    const [lo, hi] = SWEEP_RANGES[$("sweep-parameter").value];
    $("sweep-start").value = lo;
    $("sweep-stop").value = hi;
    schedule("sweep");
  });
  fillChoices($("families-parameter"), "foot_separation", () => {
    $("families-values").value = familyDefaults($("families-parameter").value).join(", ");
    schedule("families");
  });
  showChoices();
  showDerived();
  for (const input of $("inputs").querySelectorAll("input")) {
    input.addEventListener("input", () => {
      showChoices();
      showDerived();
      schedule(...INPUT_RUNNERS);
    });
  }
  for (const input of $("sweep-form").querySelectorAll("input")) input.addEventListener("input", () => schedule("sweep"));
  for (const input of $("families-form").querySelectorAll("input")) input.addEventListener("input", () => schedule("families"));
  for (const input of $("phase-form").querySelectorAll("input, select")) input.addEventListener("input", () => schedule("phase"));
  for (const form of ["sweep-form", "families-form", "phase-form", "study-form", "optimize-form", "gait-form", "inputs"]) {
    $(form).addEventListener("submit", (e) => e.preventDefault());
  }
  fillStudyChoices();
  $("study-output").addEventListener("change", () => schedule("tornado"));
  $("sobol-run").addEventListener("click", () => runSobol());
  $("optimize-run").addEventListener("click", () => runOptimize());
  $("gait-run").addEventListener("click", () => runGait());
  $("optimize-load").addEventListener("click", () => loadOptimum());
  $("download-json").addEventListener("click", () => {
    if (lastSolve) download("double-support-solve.json", "application/json", lastSolve.text);
  });
  $("download-csv").addEventListener("click", async () => {
    if (!lastSolve) return;
    const answer = await post("/solve", lastSolve.body, "text/csv");
    if (answer && answer.ok) download("double-support-solve.csv", "text/csv", answer.text);
  });
  let resizing = null;
  window.addEventListener("resize", () => {
    clearTimeout(resizing);
    resizing = setTimeout(redrawAll, 120);
  });
  startFit();
  runSolve();
  runSweep();
  runPhase();
  runFamilies();
  runTornado();
}

// ---------------------------------------------------------------------------------------------
// A measured step (`POST /fit`, docs/fit.md): a CSV trace uploaded or the example one, drawn with
// its events and DSPs, one DSP's straight line and the fitted model's force over the measured one.

let traceText = null;
let traceName = "";

/// The columns of a CSV trace: a header row of names, or none (`t,vertical[,fore_aft]`).
function traceColumns(text) {
  const rows = text.split(/\r?\n/).filter((l) => l.trim() && !l.startsWith("#"));
  let names = rows.length ? rows[0].split(",").map((c) => c.trim()) : [];
  let body = rows;
  if (names.some((n) => Number.isNaN(Number(n)))) body = rows.slice(1);
  else names = ["t", "vertical", "fore_aft"].slice(0, names.length);
  const columns = Object.fromEntries(names.map((n) => [n, []]));
  for (const row of body) {
    const cells = row.split(",");
    names.forEach((n, i) => columns[n].push(Number(cells[i])));
  }
  return columns;
}

async function runFit() {
  if (traceText === null) return;
  const error = $("trace-error");
  const query = new URLSearchParams();
  for (const [name, id] of [["threshold", "trace-threshold"], ["hip_height", "trace-hip"], ["foot_separation", "trace-step"], ["speed_mean", "trace-speed"]]) {
    if ($(id).value.trim() !== "") query.set(name, $(id).value.trim());
  }
  setPending(1);
  let answer;
  try {
    const response = await fetch(`/fit?${query}`, {
      method: "POST",
      headers: { "content-type": "text/csv", accept: "application/json" },
      body: traceText,
    });
    answer = { ok: response.ok, json: await response.json() };
  } catch (e) {
    answer = { ok: false, json: { detail: String(e) } };
  } finally {
    setPending(-1);
  }
  if (!answer.ok) {
    error.textContent = problemText(answer.json);
    markStale(["trace"], true, error.textContent);
    return;
  }
  error.textContent = "";
  markStale(["trace"], false);
  lastFit = answer.json;
  drawFit();
}

let lastFit = null;

function drawFit() {
  const fit = lastFit;
  if (!fit) return;
  const columns = traceColumns(traceText);
  const t = columns.t;
  const force = columns.vertical || columns.vertical_left;
  // The first eight seconds, every sample: about six strides.
  const end = Math.min(t[t.length - 1], t[0] + 8);
  const shown = t.map((v, i) => i).filter((i) => t[i] <= end);
  const series = [{ x: shown.map((i) => t[i]), y: shown.map((i) => force[i]), label: columns.vertical ? "F_z" : "F_z, left", color: COLORS.rear }];
  if (columns.vertical_right) series.push({ x: shown.map((i) => t[i]), y: shown.map((i) => columns.vertical_right[i]), label: "F_z, right", color: COLORS.front, dash: "8 4" });
  const spans = fit.dsps.filter((d) => d.start <= end).map((d) => ({ x0: d.start, x1: d.start + d.duration, color: "rgba(0, 114, 178, 0.15)" }));
  const strikes = fit.events.flatMap((e) => e.heel_strikes).filter((s) => s <= end);
  plot($("plot-trace"), {
    xLabel: "t [s]",
    yLabel: "vertical force [N]",
    series,
    spans,
    markers: strikes.map((s) => ({ x: s, y: fit.detection.threshold, color: COLORS.fit, shape: "triangle", r: 4 })),
    hlines: [{ y: fit.detection.threshold, label: `threshold ${fit.detection.threshold} N` }],
    xDomain: [t[0], end],
  });
  const k = Math.min(Math.max(1, Math.round(Number($("trace-dsp").value) || 1)), fit.dsps.length) - 1;
  const dsp = fit.dsps[k];
  const line = dsp.vertical_line;
  const dspSeries = [
    { x: [0, dsp.duration], y: [line.intercept, line.intercept + line.slope * dsp.duration], label: "straight line", color: COLORS.reference, dash: "4 3" },
  ];
  if (dsp.fit) dspSeries.push({ x: dsp.t, y: dsp.fit.vertical, label: "model F_F cos θ_F", color: COLORS.front });
  plot($("plot-trace-dsp"), {
    xLabel: "t since heel strike [s]",
    yLabel: "rising foot's vertical force [N]",
    series: dspSeries,
    markers: dsp.t.map((x, i) => ({ x, y: dsp.vertical[i], color: COLORS.rear, shape: "circle", r: 3 })),
  });
  const v = fit.linearity.vertical;
  const f = fit.fit;
  $("trace-note").textContent =
    `${traceName}: ${fit.stances} stances, stride ${fit.stride.mean.toFixed(4)} s, DSP ${fit.dsp.mean.toFixed(4)} s (${fit.dsps.length} DSPs, ${(100 * fit.dsp_share).toFixed(1)} % of the stride), ` +
    `body weight ${fit.body_weight.value.toFixed(1)} N (${fit.body_weight.origin}). Straight line: R² ${v.r_squared.mean.toFixed(3)} on average (lowest ${v.r_squared.min.toFixed(3)}), ` +
    `largest deviation ${v.max_deviation.mean.toFixed(3)} body weights; ${fit.linearity.verdict === "linear_within_noise" ? "linear within the noise" : "not linear within the noise"}` +
    (fit.linearity.noise !== null ? ` (${fit.linearity.noise.toFixed(4)} body weights in swing).` : ".") +
    (f ? ` Fitted ${f.fitted.join(", ")} (held ${f.held.join(", ") || "none"}${f.tied.length ? `; ${f.tied.join(", ")}` : ""}): residual ${f.vertical_rms.mean.toFixed(3)} body weights RMS, model DSP ${f.duration.mean.toFixed(4)} s against ${f.measured_duration.mean.toFixed(4)} s measured.` : "") +
    periodicGaitNote(fit) +
    ` DSP ${k + 1}: R² ${line.r_squared.toFixed(3)}, largest deviation ${line.max_deviation.toFixed(3)} body weights at ${line.max_deviation_at.toFixed(2)} of it.`;
  document.body.dataset.fits = String(Number(document.body.dataset.fits || 0) + 1);
}

/// With a walking speed, the subject's periodic gait at the measured stride beside the fit
/// (`periodic_gait`), or why there is none (the warning `no_periodic_gait_for_trace`).
function periodicGaitNote(fit) {
  const g = fit.periodic_gait;
  if (g) {
    const s = g.subject;
    const i = g.inputs;
    const m = g.measured;
    return ` The periodic gait at ${s.speed_mean} m/s (step ${s.foot_separation.toFixed(4)} m, DSP ${(100 * s.dsp_fraction).toFixed(1)} % of the step): ` +
      `θ_Ri ${i.theta_rear_start.toFixed(4)} rad, V_i ${i.speed_start.toFixed(4)} m/s, θ_Ff ${i.theta_front_end.toFixed(4)} rad, F_iSSP ${i.front_force_end.toFixed(1)} N; ` +
      `stride ${m.stride_model.toFixed(4)} s against ${m.stride_measured.toFixed(4)} s measured, DSP ${m.dsp_model.toFixed(4)} s against ${m.dsp_measured.toFixed(4)} s.`;
  }
  const missing = (fit.warnings || []).find((w) => w.code === "no_periodic_gait_for_trace");
  return missing ? ` No periodic gait at this speed: ${missing.message}.` : "";
}

function startFit() {
  plotMessage($("plot-trace"), "Upload a CSV trace, or use the example trace");
  plotMessage($("plot-trace-dsp"), "One double support, its straight line and the fitted model, once a trace is read");
  $("trace-form").addEventListener("submit", (e) => e.preventDefault());
  $("trace-example").addEventListener("click", async () => {
    const response = await fetch("/dashboard/example_vertical_grf.csv");
    traceText = await response.text();
    traceName = "example_vertical_grf.csv";
    runFit();
  });
  $("trace-file").addEventListener("change", async () => {
    const file = $("trace-file").files[0];
    if (!file) return;
    traceText = await file.text();
    traceName = file.name;
    runFit();
  });
  for (const id of ["trace-threshold", "trace-hip", "trace-step", "trace-speed"]) $(id).addEventListener("change", () => runFit());
  $("trace-dsp").addEventListener("input", () => drawFit());
}

start();
