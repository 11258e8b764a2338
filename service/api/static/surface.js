// The surface page: send a mesh or a sections file to POST /v1/camber/surface, then draw the
// camber surface on a canvas (turned with the mouse) and the section parameters along the span.
// No geometry here beyond drawing: every point and number drawn is the service's.
"use strict";

const PLOT = { width: 360, height: 220, left: 52, right: 14, top: 26, bottom: 34 };
const COLOURS = { surface: [230, 159, 0], le: "#009e73", te: "#cc79a7", axis: "#56b4e9" };
const TURN_PER_PIXEL = 0.01; // radians
// The first view, radians: the plan view turned about the normal to the surface, then tilted
// back, so that the surface is seen obliquely from above the leading edge.
const FIRST_VIEW = { spin: -0.3, tilt: -0.55 };
const LIGHT = normalised([-0.4, 0.6, 0.7]); // in the view's frame: from above, left, front

// Numbers as typed, separated by commas or spaces; the service says what is out of range.
function numbers(text) {
  return text.split(/[\s,;]+/).filter((part) => part !== "").map(Number);
}

function optionalVector(id) {
  const text = $(id).value.trim();
  return text === "" ? null : numbers(text);
}

function readStations() {
  const text = $("stations").value.trim();
  if (text === "") return null;
  return /^\d+$/.test(text) ? Number(text) : numbers(text);
}

function readOptions() {
  return {
    method: $("method").value,
    convention: $("convention").value,
    outline: $("outline").value || null,
    resolution: optionalNumber("resolution"),
    plain: $("plain").checked,
    stations: readStations(),
    cut: $("cut").value,
    span_axis: optionalVector("span-axis"),
    axis_point: optionalVector("axis-point"),
    blade: $("blade").checked
      ? { axial: optionalVector("axial") || [1, 0], pitch: optionalNumber("pitch") }
      : null,
    export: $("export").value || null,
  };
}

// A sections file is JSON: {"sections": [...]} or the list itself; anything else is a mesh.
async function requestFor(file) {
  const options = readOptions();
  if (!file.name.toLowerCase().endsWith(".json")) {
    const form = new FormData();
    form.append("file", file);
    form.append("options", JSON.stringify(options));
    return { body: form, headers: {} };
  }
  const parsed = JSON.parse(await file.text());
  const sections = Array.isArray(parsed) ? parsed : parsed.sections;
  return {
    body: JSON.stringify({ sections, options }),
    headers: { "Content-Type": "application/json" },
  };
}

async function compute(event) {
  event.preventDefault();
  const file = $("file").files[0];
  if (!file) return;
  let request;
  try {
    request = await requestFor(file);
  } catch (error) {
    showProblem(null, { code: "not_json", title: "Not a sections file",
                        detail: `${file.name}: ${error.message}` });
    return;
  }
  await post("v1/camber/surface", request, (answer) => showAnswer(answer, file.name));
}

function showAnswer(answer, name) {
  const ok = answer.errors.filter((error) => error === null).length;
  $("result-title").textContent = `${name}: ${ok} of ${answer.stations.length} stations, ` +
    `${answer.cut} cuts`;
  view.show(answer);
  drawPlots(answer);
  fillTable(answer);
  offerMesh(answer.mesh);
}

// ---- Spanwise plots ------------------------------------------------------------------------

function niceTicks(lo, hi, count = 5) {
  const step = 10 ** Math.floor(Math.log10((hi - lo) / count));
  const factor = [1, 2, 5, 10].find((f) => (hi - lo) / (f * step) <= count);
  const size = factor * step;
  const ticks = [];
  for (let tick = Math.ceil(lo / size) * size; tick <= hi + size * 1e-9; tick += size) {
    ticks.push(Math.abs(tick) < size * 1e-9 ? 0 : tick);
  }
  return ticks;
}

function padded(values) {
  let lo = Math.min(...values);
  let hi = Math.max(...values);
  if (hi - lo < 1e-12 * Math.max(1, Math.abs(hi))) {
    const half = Math.abs(hi) * 0.05 || 0.5;
    lo -= half;
    hi += half;
  }
  const margin = (hi - lo) * 0.08;
  return [lo - margin, hi + margin];
}

function tickLabel(value) {
  return Math.abs(value) >= 1e4 || (value !== 0 && Math.abs(value) < 1e-3)
    ? value.toExponential(1) : String(Number(value.toPrecision(4)));
}

// One plot of some series against the span; a station without a value leaves a gap.
function plot(key, title, stations, series, failed) {
  const { width, height, left, right, top, bottom } = PLOT;
  const root = svgElement("svg", { id: `plot-${key}`, class: "plot", viewBox: `0 0 ${width} ${height}`,
                            role: "img", "aria-label": `${title} against the span` });
  const values = series.flatMap((one) => one.values.filter((v) => v !== null));
  root.dataset.points = String(values.length);
  root.append(svgElement("text", { x: left, y: 16, class: "title" }, title));
  if (values.length === 0) {
    root.append(svgElement("text", { x: width / 2, y: height / 2, "text-anchor": "middle" },
                    "no station has a value"));
    return root;
  }
  const [xLo, xHi] = padded(stations);
  const [yLo, yHi] = padded(values);
  const px = (x) => left + (x - xLo) / (xHi - xLo) * (width - left - right);
  const py = (y) => height - bottom - (y - yLo) / (yHi - yLo) * (height - top - bottom);
  for (const tick of niceTicks(yLo, yHi)) {
    root.append(svgElement("line", { x1: left, x2: width - right, y1: py(tick), y2: py(tick),
                              class: "grid" }));
    root.append(svgElement("text", { x: left - 6, y: py(tick) + 4, "text-anchor": "end" },
                    tickLabel(tick)));
  }
  for (const tick of niceTicks(xLo, xHi)) {
    root.append(svgElement("text", { x: px(tick), y: height - bottom + 16, "text-anchor": "middle" },
                    tickLabel(tick)));
  }
  root.append(svgElement("text", { x: width - right, y: height - 4, "text-anchor": "end" }, "span"));
  root.append(svgElement("rect", { x: left, y: top, width: width - left - right,
                            height: height - top - bottom, class: "frame" }));
  for (const [index, one] of series.entries()) {
    const second = index > 0 ? " second" : "";
    if (series.length > 1) {
      root.append(svgElement("text", { x: width - right - 60 * (series.length - 1 - index), y: 16,
                                "text-anchor": "end", class: `key${second}` }, one.label));
    }
    let path = "";
    let pen = "M";
    one.values.forEach((value, k) => {
      if (value === null) {
        pen = "M";
        return;
      }
      path += `${pen}${px(stations[k]).toFixed(2)},${py(value).toFixed(2)} `;
      pen = "L";
      root.append(svgElement("circle", { cx: px(stations[k]), cy: py(value), r: 2.5,
                                  class: `dot${second}` }));
    });
    const line = svgElement("path", { d: path.trim(), class: `series${second}` });
    line.append(svgElement("title", {}, one.label));
    root.append(line);
  }
  failed.forEach((k) => root.append(svgElement("circle", {
    cx: px(stations[k]), cy: height - bottom, r: 3.5, class: "failed" })));
  return root;
}

function drawPlots(answer) {
  const failed = answer.errors.flatMap((error, k) => (error === null ? [] : [k]));
  const plots = [
    plot("chord", "Chord", answer.stations, [{ values: answer.chord, label: "chord" }], failed),
    plot("twist_deg", "Twist (degrees)", answer.stations,
         [{ values: answer.twist_deg, label: "twist" }], failed),
    plot("max_camber", "Max camber (fraction of chord)", answer.stations,
         [{ values: answer.max_camber, label: "max camber" }], failed),
    plot("max_thickness", "Max thickness (fraction of chord)", answer.stations,
         [{ values: answer.max_thickness, label: "max thickness" }], failed),
  ];
  if (answer.blades) {
    const angle = (name) => answer.blades.map((blade) => (blade === null ? null : blade[name]));
    plots.push(plot("metal_angles", "Metal angles (degrees)",
                    answer.stations, [{ values: angle("inlet_angle_deg"), label: "inlet" },
                                      { values: angle("outlet_angle_deg"), label: "outlet" }],
                    failed));
  }
  $("plots").replaceChildren(...plots);
}

function fillTable(answer) {
  const fixed = (value, digits) => (value === null ? "–" : value.toFixed(digits));
  $("stations-table").tBodies[0].replaceChildren(...answer.stations.map((station, k) => {
    const row = document.createElement("tr");
    const error = answer.errors[k];
    // A failed station says why; an answered one, what looks wrong in it.
    const note = error === null
      ? answer.warnings[k].map((warning) => `warning ${warning.code}: ${warning.detail}`)
        .join("; ")
      : `${error.code}: ${error.detail}`;
    row.append(
      element("td", Number(station.toPrecision(6)).toString()),
      element("td", answer.chord[k] === null ? "–" : Number(answer.chord[k].toPrecision(5))),
      element("td", fixed(answer.twist_deg[k], 2)),
      element("td", fixed(answer.max_camber[k], 4)),
      element("td", fixed(answer.max_camber_at[k], 3)),
      element("td", fixed(answer.max_thickness[k], 4)),
      element("td", fixed(answer.max_thickness_at[k], 3)),
      element("td", note, note === "" ? {} : { class: error === null ? "warning" : "error" }),
    );
    return row;
  }));
}

function offerMesh(mesh) {
  const link = $("download");
  if (link.href) URL.revokeObjectURL(link.href);
  link.hidden = mesh === null;
  if (mesh === null) {
    link.removeAttribute("href");
    return;
  }
  const bytes = Uint8Array.from(atob(mesh.data), (char) => char.charCodeAt(0));
  link.href = URL.createObjectURL(new Blob([bytes], { type: "application/octet-stream" }));
  link.download = `camber-surface.${mesh.format}`;
  link.textContent = `Download the mesh (${mesh.format}, ${mesh.faces} triangles)`;
}

// ---- The 3D view: an orthographic projection, turned by dragging -------------------------

function multiply(a, b) {
  return a.map((row) => [0, 1, 2].map((j) => row[0] * b[0][j] + row[1] * b[1][j] +
                                             row[2] * b[2][j]));
}

function turn(axis, angle) {
  const c = Math.cos(angle);
  const s = Math.sin(angle);
  return {
    x: [[1, 0, 0], [0, c, -s], [0, s, c]],
    y: [[c, 0, s], [0, 1, 0], [-s, 0, c]],
    z: [[c, -s, 0], [s, c, 0], [0, 0, 1]],
  }[axis];
}

function dot(a, b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

function cross(a, b) {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}

function normalised(vector) {
  const length = Math.hypot(...vector);
  return vector.map((value) => value / length);
}

class SurfaceView {
  constructor(canvas) {
    this.canvas = canvas;
    this.context = canvas.getContext("2d");
    this.answer = null;
    this.pending = false;
    let last = null;
    canvas.addEventListener("pointerdown", (event) => {
      last = [event.clientX, event.clientY];
      canvas.setPointerCapture(event.pointerId);
      canvas.classList.add("turning");
    });
    canvas.addEventListener("pointermove", (event) => {
      if (last === null) return;
      this.turnBy(event.clientX - last[0], event.clientY - last[1]);
      last = [event.clientX, event.clientY];
    });
    const release = () => {
      last = null;
      canvas.classList.remove("turning");
    };
    canvas.addEventListener("pointerup", release);
    canvas.addEventListener("pointercancel", release);
    canvas.addEventListener("wheel", (event) => {
      event.preventDefault();
      this.zoom *= Math.exp(-event.deltaY * 0.001);
      this.redraw();
    }, { passive: false });
    canvas.addEventListener("dblclick", () => this.reset());
    canvas.addEventListener("keydown", (event) => {
      const step = { ArrowLeft: [-10, 0], ArrowRight: [10, 0], ArrowUp: [0, -10],
                     ArrowDown: [0, 10] }[event.key];
      if (step) {
        event.preventDefault();
        this.turnBy(...step);
      }
    });
  }

  show(answer) {
    this.answer = answer;
    // The model frame: span to the right, the stations' first 2D axis up, the third toward
    // the viewer (right-handed), so that the first view looks down on the surface.
    const first = answer.reference_axis;
    const span = answer.span_axis;
    this.axes = [span, first, cross(span, first)];
    const points = answer.camber.flat().filter((point) => point !== null);
    const lo = [0, 1, 2].map((i) => Math.min(...points.map((p) => p[i])));
    const hi = [0, 1, 2].map((i) => Math.max(...points.map((p) => p[i])));
    this.centre = lo.map((value, i) => (value + hi[i]) / 2);
    this.radius = Math.max(1e-12, Math.hypot(...hi.map((value, i) => value - lo[i])) / 2);
    this.reset();
  }

  reset() {
    this.rotation = multiply(turn("x", FIRST_VIEW.tilt), turn("z", FIRST_VIEW.spin));
    this.zoom = 1;
    this.redraw();
  }

  turnBy(dx, dy) {
    this.rotation = multiply(multiply(turn("y", dx * TURN_PER_PIXEL),
                                      turn("x", dy * TURN_PER_PIXEL)), this.rotation);
    this.redraw();
  }

  redraw() {
    if (this.pending || this.answer === null) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.draw();
    });
  }

  // Screen coordinates (pixels, y down) and depth (toward the viewer, pixels) of a 3D point.
  project(point) {
    const relative = [0, 1, 2].map((i) => point[i] - this.centre[i]);
    const model = this.axes.map((axis) => dot(axis, relative));
    const [x, y, z] = this.rotation.map((row) => dot(row, model));
    const scale = 0.46 * Math.min(this.canvas.width, this.canvas.height) / this.radius *
      this.zoom;
    return [this.canvas.width / 2 + x * scale, this.canvas.height / 2 - y * scale, z * scale];
  }

  draw() {
    const { canvas, context, answer } = this;
    context.clearRect(0, 0, canvas.width, canvas.height);
    const lines = answer.camber.map((line) => (line === null ? null : line.map(
      (point) => (point === null ? null : this.project(point)))));
    const quads = [];
    for (let k = 0; k + 1 < lines.length; k += 1) {
      const [a, b] = [lines[k], lines[k + 1]];
      if (a === null || b === null) continue;
      for (let j = 0; j + 1 < a.length; j += 1) {
        const corners = [a[j], a[j + 1], b[j + 1], b[j]];
        if (corners.every((corner) => corner !== null)) quads.push(corners);
      }
    }
    // Painter's algorithm: the farthest first. Both faces lit alike, by one light.
    quads.sort((p, q) => p.reduce((sum, c) => sum + c[2], 0) - q.reduce((sum, c) => sum + c[2], 0));
    for (const [p0, p1, p2, p3] of quads) {
      // Screen y runs down: flipped back to the view's frame before lighting.
      const u = [p2[0] - p0[0], p0[1] - p2[1], p2[2] - p0[2]];
      const v = [p3[0] - p1[0], p1[1] - p3[1], p3[2] - p1[2]];
      const normal = cross(u, v);
      const shade = 0.3 + 0.7 * Math.abs(dot(normal, LIGHT)) / (Math.hypot(...normal) || 1);
      const colour = `rgb(${COLOURS.surface.map((c) => Math.round(c * shade)).join(" ")})`;
      context.fillStyle = colour;
      context.strokeStyle = colour;
      context.lineWidth = 0.6;
      context.beginPath();
      context.moveTo(p0[0], p0[1]);
      context.lineTo(p1[0], p1[1]);
      context.lineTo(p2[0], p2[1]);
      context.lineTo(p3[0], p3[1]);
      context.closePath();
      context.fill();
      context.stroke();
    }
    this.polyline(answer.leading_edge, COLOURS.le, 2.5);
    this.polyline(answer.trailing_edge, COLOURS.te, 2.5);
    this.drawAxis();
    canvas.dataset.quads = String(quads.length);
    canvas.dataset.rotation = JSON.stringify(this.rotation.map(
      (row) => row.map((value) => Number(value.toFixed(6)))));
  }

  polyline(points, colour, width) {
    const { context } = this;
    context.strokeStyle = colour;
    context.lineWidth = width;
    context.beginPath();
    let pen = "moveTo";
    for (const point of points) {
      if (point === null) {
        pen = "moveTo";
        continue;
      }
      const [x, y] = this.project(point);
      context[pen](x, y);
      pen = "lineTo";
    }
    context.stroke();
  }

  // The span axis through the axis point, across the surface's extent along it.
  drawAxis() {
    const { answer } = this;
    const along = answer.camber.flat().filter((p) => p !== null).map(
      (p) => dot(answer.span_axis, p.map((value, i) => value - answer.axis_point[i])));
    const ends = [Math.min(...along), Math.max(...along)].map(
      (t) => answer.axis_point.map((value, i) => value + t * answer.span_axis[i]));
    this.context.setLineDash([6, 4]);
    this.polyline(ends, COLOURS.axis, 1.5);
    this.context.setLineDash([]);
  }
}

const view = new SurfaceView($("view"));
$("form").addEventListener("submit", compute);
