// The demo page: send the coordinates to POST /v1/camber and draw what comes back.
// No geometry here beyond drawing it: the outline drawn is the one the service used
// (options.contour), the blade's circles and throat are the service's; the page only moves
// the outline by a pitch and measures camber points from the chord.
"use strict";

const PLOT_WIDTH = 800; // SVG user units; the element scales to the page
const PLOT_MAX_HEIGHT = 560;
const CASCADE_MAX_HEIGHT = 720;
const DISTRIBUTION_HEIGHT = 320;
const PAD = 24;

function readOptions() {
  return {
    method: $("method").value,
    convention: $("convention").value,
    outline: $("outline-reading").value,
    resolution: optionalNumber("resolution"),
    plain: $("plain").checked,
    images: [...document.querySelectorAll("input[name=image]:checked")].map((box) => box.value),
    contour: true,
    blade: $("blade").checked ? readBlade() : null,
  };
}

function readBlade() {
  // An empty box is null, which the service names as missing.
  return {
    axial: [optionalNumber("axial-x"), optionalNumber("axial-y")],
    pitch: optionalNumber("pitch"),
  };
}

async function extract(event) {
  event.preventDefault();
  const options = readOptions();
  const request = {
    headers: { "Content-Type": "application/json" },
    body: JSON.stringify({ dat: $("dat").value, options }),
  };
  // Several bodies (a slat, a main element, a flap) are refused by /v1/camber, whose detail
  // names the endpoint that reads each: the page asks it.
  await post("v1/camber", request, (answer) => showAnswer(answer, options), async (problem) => {
    if (problem?.code !== "multiple_loops") return false;
    await post("v1/camber/elements", request, showElements);
    return true;
  });
}

function showElements(answer) {
  // Every element (outline, chord, camber line, edges) and each gap, in one drawing; the
  // table lists the elements and the gaps; the distribution is the main element's.
  const count = answer.elements.length;
  $("result-title").textContent = `Multi-element section: ${count} elements, front to back`;
  drawElements(answer);
  fillElementsTable(answer);
  $("blade-view").hidden = true;
  drawDistribution(answer.elements[answer.main]);
  offerDownloads(answer, answer.elements[answer.main]);
  showImages(Object.fromEntries(answer.elements.flatMap((element, k) =>
    Object.entries(element.images || {}).map(([kind, url]) => [`${kind}-${k + 1}`, url]))));
}

function drawElements(answer) {
  const svg = $("plot");
  const all = answer.elements.flatMap((element) => [...(element.contour || []),
                                                    ...element.camber]);
  const { at, points } = trueAspect(svg, all, PLOT_MAX_HEIGHT);
  answer.elements.forEach((element, k) => {
    const id = `element-${k + 1}`;
    const [le, te] = [at(element.leading_edge), at(element.trailing_edge)];
    if (element.contour) {
      svg.append(svgElement("polygon", { id: `${id}-outline`, class: "outline",
                                         points: points(element.contour) }));
    }
    svg.append(
      svgElement("line", { id: `${id}-chord`, class: "chord", x1: le[0], y1: le[1], x2: te[0],
                           y2: te[1] }),
      svgElement("polyline", { id: `${id}-camber`, class: "camber",
                               points: points(element.camber) }),
      svgElement("circle", { id: `${id}-le`, class: "le", cx: le[0], cy: le[1], r: 4 }),
      svgElement("circle", { id: `${id}-te`, class: "te", cx: te[0], cy: te[1], r: 4 }),
    );
  });
  answer.gap_points.forEach((ends, k) => {
    const [[x1, y1], [x2, y2]] = ends.map(at);
    svg.append(svgElement("line", { id: `gap-${k + 1}`, class: "gap", x1, y1, x2, y2 }));
  });
}

function fillElementsTable(answer) {
  const f4 = (v) => v.toFixed(4);
  const name = (k) => `Element ${k + 1}` + (answer.names[k] ? ` (${answer.names[k]})` : "") +
    (k === answer.main && answer.names[k] !== "main" ? ", main" : "");
  const rows = answer.elements.map((element, k) => [
    `element-${k + 1}`, name(k),
    `chord ${element.chord.toPrecision(6)}, angle ${answer.angle_deg[k].toFixed(2)}° to the ` +
    `main chord; max camber ${f4(element.max_camber.value)} at ` +
    `${element.max_camber.at.toFixed(3)}, max thickness ${f4(element.max_thickness.value)} ` +
    `at ${element.max_thickness.at.toFixed(3)}`]);
  answer.gap.forEach((gap, k) => rows.push([
    `gap-${k + 1}`, `Gap ${k + 1}–${k + 2}`,
    `${gap.toPrecision(4)}; overlap ${answer.overlap[k].toPrecision(4)} (input units)`]));
  answer.elements.forEach((element, k) => element.warnings.forEach((warning, index) =>
    rows.push([`warning-${k + 1}-${index}`, `Warning (element ${k + 1}): ${warning.code}`,
               warning.detail])));
  fillRows($("params"), rows, "data-param");
}

function showAnswer(answer, options) {
  $("result-title").textContent = `Section: ${answer.input_kind.replace("_", " ")}, ` +
    `${answer.points_used} points`;
  drawPlot(answer);
  fillTable(answer);
  $("blade-view").hidden = !answer.blade;
  if (answer.blade) {
    drawCascade(answer, options.blade);
    fillBladeTable(answer.blade);
  }
  drawDistribution(answer);
  offerDownloads(answer);
  showImages(answer.images || {});
}

function trueAspect(svg, all, maxHeight) {
  // One scale for both axes (true aspect), as wide as the plot allows unless that is too tall;
  // sets the view box and empties the drawing (but its title).
  const xs = all.map((p) => p[0]);
  const ys = all.map((p) => p[1]);
  const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  const scale = Math.min((PLOT_WIDTH - 2 * PAD) / (x1 - x0 || 1),
                         (maxHeight - 2 * PAD) / (y1 - y0 || 1));
  const width = (x1 - x0) * scale + 2 * PAD;
  const height = (y1 - y0) * scale + 2 * PAD;
  svg.setAttribute("viewBox", `0 0 ${width.toFixed(2)} ${height.toFixed(2)}`);
  svg.replaceChildren(svg.querySelector("title"));
  // SVG's y axis points down; the airfoil's points up.
  const at = ([x, y]) => [(PAD + (x - x0) * scale).toFixed(2),
                          (PAD + (y1 - y) * scale).toFixed(2)];
  const points = (list) => list.map((p) => at(p).join(",")).join(" ");
  return { at, points, scale };
}

function drawPlot(answer) {
  const outline = answer.contour || [];
  const svg = $("plot");
  const { at, points } = trueAspect(svg, [...outline, ...answer.camber], PLOT_MAX_HEIGHT);
  if (outline.length) svg.append(svgElement("polygon", { id: "outline", points: points(outline) }));
  const [le, te] = [at(answer.leading_edge), at(answer.trailing_edge)];
  svg.append(
    svgElement("line", { id: "chord", x1: le[0], y1: le[1], x2: te[0], y2: te[1] }),
    svgElement("polyline", { id: "camber-line", points: points(answer.camber) }),
    svgElement("circle", { id: "le-marker", cx: le[0], cy: le[1], r: 5 }),
    svgElement("circle", { id: "te-marker", cx: te[0], cy: te[1], r: 5 }),
  );
}

function drawCascade(answer, asked) {
  // The section and, with a pitch, its neighbours moved by +-pitch normal to axial (as asked).
  const blade = answer.blade;
  const outline = answer.contour;
  const [ax, ay] = asked.axial;
  const length = Math.hypot(ax, ay);
  const [ux, uy] = [ax / length, ay / length];
  const moved = (list, sign) => {
    const [dx, dy] = [-uy * asked.pitch * sign, ux * asked.pitch * sign]; // axial turned +90
    return list.map(([x, y]) => [x + dx, y + dy]);
  };
  const neighbours = asked.pitch === null ? [] : [moved(outline, 1), moved(outline, -1)];
  const svg = $("cascade");
  const { at, points, scale } = trueAspect(svg, [outline, ...neighbours].flat(),
                                           CASCADE_MAX_HEIGHT);
  neighbours.forEach((list, index) => svg.append(svgElement("polygon", {
    id: `neighbour-${index ? "minus" : "plus"}`, class: "neighbour", points: points(list),
  })));
  svg.append(
    svgElement("polygon", { id: "cascade-section", points: points(outline) }),
    svgElement("polyline", { id: "cascade-camber", points: points(answer.camber) }),
  );
  for (const [name, circle] of [["le", blade.le_circle], ["te", blade.te_circle]]) {
    if (!circle) continue;
    const [cx, cy] = at(circle.centre);
    svg.append(svgElement("circle", { id: `${name}-circle`, class: "edge-circle", cx, cy,
                                      r: (circle.radius * scale).toFixed(2) }));
  }
  if (blade.throat_points) {
    const [[x1, y1], [x2, y2]] = blade.throat_points.map(at);
    svg.append(svgElement("line", { id: "throat", x1, y1, x2, y2 }));
  }
  // The centroid, and the axial direction as an arrow of a fifth of the chord from it.
  const tip = [blade.centroid[0] + 0.2 * blade.chord * ux,
               blade.centroid[1] + 0.2 * blade.chord * uy];
  const [[bx, by], [tx, ty]] = [at(blade.centroid), at(tip)].map((p) => p.map(Number));
  const shaft = Math.hypot(tx - bx, ty - by);
  const [hx, hy] = [(tx - bx) / shaft, (ty - by) / shaft];
  const head = [[tx, ty], [tx - 9 * hx - 4 * hy, ty - 9 * hy + 4 * hx],
                [tx - 9 * hx + 4 * hy, ty - 9 * hy - 4 * hx]];
  svg.append(
    svgElement("line", { id: "axial-arrow", x1: bx, y1: by, x2: tx, y2: ty }),
    svgElement("polygon", { id: "axial-head", points: head.map((p) => p.join(",")).join(" ") }),
    svgElement("circle", { id: "centroid", cx: bx, cy: by, r: 3.5 }),
  );
}

function fillBladeTable(blade) {
  const deg = (v) => `${v.toFixed(2)}°`;
  const length = (v) => v.toPrecision(6);
  const point = ([x, y]) => `(${length(x)}, ${length(y)})`;
  const circle = (c) => (c ? `radius ${length(c.radius)} at ${point(c.centre)}`
                           : "none (sharp or square)");
  const rows = [
    ["inlet_angle_deg", "Inlet metal angle", deg(blade.inlet_angle_deg)],
    ["outlet_angle_deg", "Outlet metal angle", deg(blade.outlet_angle_deg)],
    ["camber_angle_deg", "Camber angle", deg(blade.camber_angle_deg)],
    ["stagger_deg", "Stagger", deg(blade.stagger_deg)],
    ["le_circle", "Leading-edge circle", circle(blade.le_circle)],
    ["te_circle", "Trailing-edge circle", circle(blade.te_circle)],
    ["le_wedge_deg", "Leading-edge wedge", deg(blade.le_wedge_deg)],
    ["te_wedge_deg", "Trailing-edge wedge", deg(blade.te_wedge_deg)],
    ["chord", "Chord", length(blade.chord)],
    ["axial_chord", "Axial chord", length(blade.axial_chord)],
    ["camber_length", "Camber line length", length(blade.camber_length)],
    ["max_thickness", "Max thickness",
     `${length(blade.max_thickness)} at ${blade.max_thickness_at.toFixed(3)} chord`],
    ["area", "Area", length(blade.area)],
    ["centroid", "Centroid", point(blade.centroid)],
    ["moments", "Ixx, Iyy, Ixy (axial frame)",
     [blade.ixx, blade.iyy, blade.ixy].map(length).join(", ")],
    ["throat", "Throat", blade.throat === null ? "no pitch given" : length(blade.throat)],
    ["solidity", "Solidity", blade.solidity === null ? "no pitch given"
                                                      : blade.solidity.toFixed(4)],
  ];
  fillRows($("blade-params"), rows, "data-blade");
}

function fillRows(table, rows, attribute) {
  // A row for each [key, label, value]; the value's cell carries the key as attribute
  // (data-param, data-blade), by which it is found.
  table.tBodies[0].replaceChildren(...rows.map(([key, label, value]) => {
    const row = document.createElement("tr");
    row.append(element("th", label, { scope: "row" }), element("td", value, { [attribute]: key }));
    return row;
  }));
}

function chordHeights(answer) {
  // Each camber point's height above the chord, signed like max_camber, fraction of chord.
  const [lx, ly] = answer.leading_edge;
  const [dx, dy] = [answer.trailing_edge[0] - lx, answer.trailing_edge[1] - ly];
  const squared = dx * dx + dy * dy;
  return answer.camber.map(([x, y]) => (dx * (y - ly) - dy * (x - lx)) / squared);
}

function drawDistribution(answer) {
  // Chord fraction across, camber and thickness up, the vertical scale exaggerated to fill
  // the plot's height.
  const fraction = answer.thickness.chord_fraction;
  const thickness = answer.thickness.thickness;
  const camber = chordHeights(answer);
  const values = [0, ...camber, ...thickness];
  const [lo, hi] = [Math.min(...values), Math.max(...values)];
  const across = PLOT_WIDTH - 2 * PAD;
  const up = (DISTRIBUTION_HEIGHT - 2 * PAD) / (hi - lo || 1);
  const at = (x, y) => [(PAD + x * across).toFixed(2), (PAD + (hi - y) * up).toFixed(2)];
  const points = (ys) => ys.map((y, i) => at(fraction[i], y).join(",")).join(" ");
  const svg = $("distribution");
  svg.setAttribute("viewBox", `0 0 ${PLOT_WIDTH} ${DISTRIBUTION_HEIGHT}`);
  svg.replaceChildren(svg.querySelector("title"));
  for (const x of [0, 0.25, 0.5, 0.75, 1]) {
    const [gx, top] = at(x, hi);
    const [, bottom] = at(x, lo);
    svg.append(svgElement("line", { class: "grid", x1: gx, y1: top, x2: gx, y2: bottom }));
    svg.append(svgElement("text", { class: "tick", x: gx, y: (Number(bottom) + 16).toFixed(2) },
                          String(x)));
  }
  const [x0, zero] = at(0, 0);
  const [x1] = at(1, 0);
  svg.append(
    svgElement("line", { id: "distribution-zero", x1: x0, y1: zero, x2: x1, y2: zero }),
    svgElement("text", { class: "tick value", x: x0, y: (PAD - 6).toFixed(2) }, hi.toFixed(4)),
    svgElement("polyline", { id: "thickness-curve", points: points(thickness) }),
    svgElement("polyline", { id: "camber-curve", points: points(camber) }),
  );
  $("exaggeration").textContent = `vertical scale ×${(up / across).toFixed(1)}`;
}

function offerDownloads(answer, section = answer) {
  // Object URLs of this answer (and of one section's camber line, for the CSV); the previous
  // answer's are let go.
  const name = ($("file").files[0]?.name ?? "camber").replace(/\.[^.]*$/, "");
  const rows = section.camber.map(([x, y], i) =>
    [section.thickness.chord_fraction[i], x, y, section.thickness.thickness[i]].join(","));
  const files = {
    json: new Blob([JSON.stringify(answer, null, 2)], { type: "application/json" }),
    csv: new Blob([["chord_fraction,x,y,thickness", ...rows, ""].join("\n")],
                  { type: "text/csv" }),
  };
  for (const [kind, blob] of Object.entries(files)) {
    const link = $(`download-${kind}`);
    if (link.href) URL.revokeObjectURL(link.href);
    link.href = URL.createObjectURL(blob);
    link.download = `${name}.${kind}`;
  }
}

function fillTable(answer) {
  const f4 = (v) => v.toFixed(4);
  const extremum = (e) => `${f4(e.value)} at ${e.at.toFixed(3)}`;
  const total = Object.values(answer.timings_ms).reduce((a, b) => a + b, 0);
  const rows = [
    ["max_camber", "Max camber", extremum(answer.max_camber)],
    ["max_thickness", "Max thickness", extremum(answer.max_thickness)],
    ["le_radius", "Leading-edge radius", f4(answer.le_radius)],
    ["te_thickness", "Trailing-edge thickness", f4(answer.te_thickness)],
    ["chord", "Chord", `${answer.chord.toPrecision(6)} (input units)`],
    ["angle_deg", "Chord angle", `${answer.angle_deg.toFixed(2)}°`],
    ["noise", "Points' noise", answer.noise ? `${answer.noise.toExponential(2)} chord (measured)`
                                            : "0 (design coordinates)"],
    ["method", "Recipe", `${answer.method}, ${answer.convention}, ${answer.outline} outline, ` +
      `${answer.resolution} cells` + (answer.plain ? ", plain" : "")],
    ["time", "Compute time", `${total.toFixed(1)} ms`],
    // What was answered but looks wrong: a stable code and what was seen.
    ...answer.warnings.map((warning, index) =>
      [`warning-${index}`, `Warning: ${warning.code}`, warning.detail]),
  ];
  fillRows($("params"), rows, "data-param");
}

function showImages(images) {
  // Each kind's caption comes with its checkbox, which the service renders into the page; an
  // element's images are keyed "kind-k".
  const caption = (key) => {
    const [kind, k] = key.split("-");
    const text = document.querySelector(`input[name=image][value="${kind}"]`)?.dataset.caption
      ?? kind;
    return k ? `Element ${k}: ${text}` : text;
  };
  $("images").replaceChildren(...Object.entries(images).map(([kind, url]) => {
    const figure = document.createElement("figure");
    figure.append(element("img", "", { id: `image-${kind}`, src: url, alt: caption(kind) }),
                  element("figcaption", caption(kind)));
    return figure;
  }));
}

async function loadFile() {
  const [file] = $("file").files;
  if (file) $("dat").value = await file.text();
}

$("form").addEventListener("submit", extract);
$("file").addEventListener("change", loadFile);
// Giving an axial direction or a pitch asks for the blade parameters.
for (const id of ["axial-x", "axial-y", "pitch"]) {
  $(id).addEventListener("input", () => { $("blade").checked = true; });
}
