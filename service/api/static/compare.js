// The comparison page: send both sections to POST /v1/camber/compare and draw what comes back.
// No geometry here beyond drawing it: each section is drawn in its own chord frame from the
// answer's contour, camber line and edges; an exaggerated overlay moves the nominal outline by
// the service's deviations, times the factor asked.
"use strict";

const WIDTH = 800; // SVG user units; the element scales to the page
const OVERLAY_MAX_HEIGHT = 420;
const DEVIATIONS_HEIGHT = 320;
const MARGIN = 24;
const KINDS = [
  ["camber_deviation", "camber-deviation", "Camber"],
  ["thickness_deviation", "thickness-deviation", "Thickness"],
  ["upper_deviation", "upper-deviation", "Upper surface"],
  ["lower_deviation", "lower-deviation", "Lower surface"],
];

function readOptions() {
  return {
    method: $("method").value,
    convention: $("convention").value,
    outline: $("outline-reading").value,
    stations: optionalNumber("stations"),
  };
}

async function compare(event) {
  event.preventDefault();
  const body = { nominal: { dat: $("nominal").value }, measured: { dat: $("measured").value },
                 options: readOptions() };
  await post("v1/camber/compare", {
    headers: { "Content-Type": "application/json" },
    body: JSON.stringify(body),
  }, showAnswer);
}

function chordFrame(section) {
  // Input coordinates -> fractions of the section's own chord, leading edge at 0.
  const [lx, ly] = section.leading_edge;
  const [dx, dy] = [section.trailing_edge[0] - lx, section.trailing_edge[1] - ly];
  const squared = dx * dx + dy * dy;
  return ([x, y]) => [(dx * (x - lx) + dy * (y - ly)) / squared,
                      (dx * (y - ly) - dy * (x - lx)) / squared];
}

function interpolate(xs, ys, x) {
  // Piecewise linear, xs increasing; null where ys is.
  if (x <= xs[0]) return ys[0];
  for (let i = 1; i < xs.length; i += 1) {
    if (x <= xs[i]) {
      if (ys[i - 1] === null || ys[i] === null) return null;
      const t = (x - xs[i - 1]) / (xs[i] - xs[i - 1] || 1);
      return ys[i - 1] + t * (ys[i] - ys[i - 1]);
    }
  }
  return ys[ys.length - 1];
}

function exaggerated(answer, factor) {
  // The nominal outline and camber line moved by the deviations, factor times over: each
  // outline point above its camber line by the upper surface's, below by the lower's.
  const frame = chordFrame(answer.nominal);
  const camber = answer.nominal.camber.map(frame);
  const cx = camber.map((p) => p[0]);
  const cy = camber.map((p) => p[1]);
  const x = answer.chord_fraction;
  const move = (kind, at) => factor * (interpolate(x, answer[kind], at) ?? 0);
  const outline = answer.nominal.contour.map(frame).map(([px, py]) => {
    const middle = interpolate(cx, cy, Math.min(Math.max(px, 0), 1));
    return [px, py + move(py >= middle ? "upper_deviation" : "lower_deviation", px)];
  });
  return { outline, camber: camber.map(([px, py]) => [px, py + move("camber_deviation", px)]) };
}

function drawOverlay(answer) {
  const factor = Math.max(1, optionalNumber("exaggerate") ?? 1);
  const nominalFrame = chordFrame(answer.nominal);
  const nominal = { outline: answer.nominal.contour.map(nominalFrame),
                    camber: answer.nominal.camber.map(nominalFrame) };
  const measuredFrame = chordFrame(answer.measured);
  const measured = factor === 1
    ? { outline: answer.measured.contour.map(measuredFrame),
        camber: answer.measured.camber.map(measuredFrame) }
    : exaggerated(answer, factor);
  const all = [...nominal.outline, ...measured.outline];
  const xs = all.map((p) => p[0]);
  const ys = all.map((p) => p[1]);
  const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  const scale = Math.min((WIDTH - 2 * MARGIN) / (x1 - x0 || 1),
                         (OVERLAY_MAX_HEIGHT - 2 * MARGIN) / (y1 - y0 || 1));
  const svg = $("overlay");
  svg.setAttribute("viewBox",
                   `0 0 ${((x1 - x0) * scale + 2 * MARGIN).toFixed(2)} ` +
                   `${((y1 - y0) * scale + 2 * MARGIN).toFixed(2)}`);
  svg.replaceChildren(svg.querySelector("title"));
  const points = (list) => list.map(([x, y]) =>
    `${(MARGIN + (x - x0) * scale).toFixed(2)},${(MARGIN + (y1 - y) * scale).toFixed(2)}`)
    .join(" ");
  svg.append(
    svgElement("polygon", { id: "nominal-outline", class: "nominal-outline",
                            points: points(nominal.outline) }),
    svgElement("polygon", { id: "measured-outline", class: "measured-outline",
                            points: points(measured.outline) }),
    svgElement("polyline", { id: "nominal-camber", class: "nominal-camber",
                             points: points(nominal.camber) }),
    svgElement("polyline", { id: "measured-camber", class: "measured-camber",
                             points: points(measured.camber) }),
  );
  $("overlay-scale").textContent = factor === 1 ? "true scale"
    : `measured deviations drawn ×${factor}`;
}

function drawDeviations(answer) {
  // Chord fraction across, deviations up, the vertical scale exaggerated to fill the plot
  // (over 5-95 % of the chord: the cuts at the very edges are steep, and clipped).
  const x = answer.chord_fraction;
  const inner = (i) => x[i] >= 0.05 && x[i] <= 0.95;
  const values = [0, ...KINDS.flatMap(([kind]) =>
    answer[kind].filter((v, i) => v !== null && inner(i)))];
  const [lo, hi] = [Math.min(...values), Math.max(...values)];
  const across = WIDTH - 2 * MARGIN;
  const up = (DEVIATIONS_HEIGHT - 2 * MARGIN) / (hi - lo || 1);
  const at = (u, v) => [(MARGIN + u * across).toFixed(2),
                        (MARGIN + (hi - Math.min(Math.max(v, lo), hi)) * up).toFixed(2)];
  const svg = $("deviations");
  svg.setAttribute("viewBox", `0 0 ${WIDTH} ${DEVIATIONS_HEIGHT}`);
  svg.replaceChildren(svg.querySelector("title"));
  for (const u of [0, 0.25, 0.5, 0.75, 1]) {
    const [gx, top] = at(u, hi);
    const [, bottom] = at(u, lo);
    svg.append(svgElement("line", { class: "grid", x1: gx, y1: top, x2: gx, y2: bottom }),
               svgElement("text", { class: "tick", x: gx, y: (Number(bottom) + 16).toFixed(2) },
                          String(u)));
  }
  const [zx0, zero] = at(0, 0);
  const [zx1] = at(1, 0);
  svg.append(
    svgElement("line", { id: "deviations-zero", class: "grid", x1: zx0, y1: zero, x2: zx1,
                         y2: zero }),
    svgElement("text", { class: "tick value", x: zx0, y: (MARGIN - 6).toFixed(2) },
               hi.toExponential(2)),
    ...KINDS.map(([kind, id]) => svgElement("polyline", {
      id, class: "deviation",
      points: answer[kind].map((v, i) => (v === null ? null : at(x[i], v).join(",")))
        .filter((p) => p !== null).join(" "),
    })),
  );
  $("deviation-scale").textContent = `vertical scale ×${(up / across).toFixed(0)}`;
}

function fillTable(answer) {
  const shift = ([dx, dy]) => `(${dx.toPrecision(4)}, ${dy.toPrecision(4)})`;
  const signed = (v) => (v >= 0 ? "+" : "") + v.toFixed(5);
  const largest = (kind) => {
    let best = 0;
    let where = 0;
    answer[kind].forEach((v, i) => {
      const x = answer.chord_fraction[i];
      if (v !== null && x >= 0.05 && x <= 0.95 && Math.abs(v) > Math.abs(best)) {
        best = v;
        where = x;
      }
    });
    return `${signed(best)} at ${where.toFixed(3)} chord`;
  };
  const rows = [
    ["le_shift", "Leading-edge shift", shift(answer.le_shift)],
    ["te_shift", "Trailing-edge shift", shift(answer.te_shift)],
    ["twist_deg", "Twist", `${answer.twist_deg.toFixed(4)}°`],
    ["chord_ratio", "Chord ratio", answer.chord_ratio.toFixed(6)],
    ["max_camber_delta", "Max camber, measured − nominal", signed(answer.max_camber_delta)],
    ["max_thickness_delta", "Max thickness, measured − nominal",
     signed(answer.max_thickness_delta)],
    ...KINDS.map(([kind, , label]) => [kind, `Largest ${label.toLowerCase()} deviation`,
                                       largest(kind)]),
    ["measured_noise", "Measured points' noise",
     `${answer.measured.noise.toExponential(2)} chord (${answer.measured.outline} outline)`],
    ["nominal_noise", "Nominal points' noise",
     `${answer.nominal.noise.toExponential(2)} chord (${answer.nominal.outline} outline)`],
    ...answer.warnings.map((warning, index) =>
      [`warning-${index}`, `Warning: ${warning.code}`, warning.detail]),
  ];
  $("params").tBodies[0].replaceChildren(...rows.map(([key, label, value]) => {
    const row = document.createElement("tr");
    row.append(element("th", label, { scope: "row" }), element("td", value, { "data-param": key }));
    return row;
  }));
}

function offerDownloads(answer) {
  const rows = answer.chord_fraction.map((x, i) =>
    [x, ...KINDS.map(([kind]) => answer[kind][i] ?? "")].join(","));
  const files = {
    json: new Blob([JSON.stringify(answer, null, 2)], { type: "application/json" }),
    csv: new Blob([["chord_fraction,camber,thickness,upper,lower", ...rows, ""].join("\n")],
                  { type: "text/csv" }),
  };
  for (const [kind, blob] of Object.entries(files)) {
    const link = $(`download-${kind}`);
    if (link.href) URL.revokeObjectURL(link.href);
    link.href = URL.createObjectURL(blob);
  }
}

let lastAnswer = null;

function showAnswer(answer) {
  lastAnswer = answer;
  drawOverlay(answer);
  fillTable(answer);
  drawDeviations(answer);
  offerDownloads(answer);
}

async function loadFile(input, target) {
  const [file] = $(input).files;
  if (file) $(target).value = await file.text();
}

$("form").addEventListener("submit", compare);
$("nominal-file").addEventListener("change", () => loadFile("nominal-file", "nominal"));
$("measured-file").addEventListener("change", () => loadFile("measured-file", "measured"));
$("exaggerate").addEventListener("input", () => { if (lastAnswer) drawOverlay(lastAnswer); });
