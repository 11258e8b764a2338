// The demo page: send the coordinates to POST /v1/camber and draw what comes back.
// No geometry here: the outline drawn is the one the service used (options.contour).
"use strict";

const SVG_NS = "http://www.w3.org/2000/svg";
const PLOT_WIDTH = 800; // SVG user units; the element scales to the page
const PLOT_MAX_HEIGHT = 560;
const PAD = 24;

const $ = (id) => document.getElementById(id);

function readOptions() {
  const resolution = $("resolution").value.trim();
  return {
    method: $("method").value,
    convention: $("convention").value,
    // Sent as typed: the service, not the page, says what is out of range.
    resolution: resolution === "" ? null : Number(resolution),
    plain: $("plain").checked,
    images: [...document.querySelectorAll("input[name=image]:checked")].map((box) => box.value),
    contour: true,
  };
}

async function extract(event) {
  event.preventDefault();
  const started = performance.now();
  $("submit").disabled = true;
  $("status").textContent = "Computing…";
  try {
    const response = await fetch("v1/camber", {
      method: "POST",
      headers: { "Content-Type": "application/json", Accept: "application/json" },
      body: JSON.stringify({ dat: $("dat").value, options: readOptions() }),
    });
    const body = await response.json().catch(() => null);
    if (response.ok) {
      showAnswer(body);
      $("status").textContent = `Answered in ${Math.round(performance.now() - started)} ms.`;
    } else {
      showProblem(response, body);
      $("status").textContent = "";
    }
  } catch (error) {
    showProblem(null, { code: "network_error", title: "No answer", detail: String(error) });
    $("status").textContent = "";
  } finally {
    $("submit").disabled = false;
  }
}

function showProblem(response, problem) {
  // Errors are application/problem+json with a stable code; anything else is shown as HTTP.
  const known = problem && typeof problem.code === "string";
  $("result").hidden = true;
  $("error-title").textContent = known ? problem.title : "Unexpected answer";
  $("error-code").textContent = known ? problem.code : `http_${response.status}`;
  $("error-detail").textContent = known ? problem.detail : response.statusText;
  $("error-fields").replaceChildren(...(known && problem.errors ? problem.errors : []).map(
    (field) => element("li", `${field.loc.join(".")}: ${field.msg}`)));
  $("error").hidden = false;
}

function showAnswer(answer) {
  $("error").hidden = true;
  $("result").hidden = false;
  $("result-title").textContent = `Section: ${answer.input_kind.replace("_", " ")}, ` +
    `${answer.points_used} points`;
  drawPlot(answer);
  fillTable(answer);
  showImages(answer.images || {});
}

function element(tag, text, attributes = {}) {
  const node = document.createElement(tag);
  node.textContent = text;
  for (const [name, value] of Object.entries(attributes)) node.setAttribute(name, value);
  return node;
}

function svgElement(tag, attributes) {
  const node = document.createElementNS(SVG_NS, tag);
  for (const [name, value] of Object.entries(attributes)) node.setAttribute(name, value);
  return node;
}

function drawPlot(answer) {
  const outline = answer.contour || [];
  const all = [...outline, ...answer.camber];
  const xs = all.map((p) => p[0]);
  const ys = all.map((p) => p[1]);
  const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  // One scale for both axes (true aspect), as wide as the plot allows unless that is too tall.
  const scale = Math.min((PLOT_WIDTH - 2 * PAD) / (x1 - x0 || 1),
                         (PLOT_MAX_HEIGHT - 2 * PAD) / (y1 - y0 || 1));
  const width = (x1 - x0) * scale + 2 * PAD;
  const height = (y1 - y0) * scale + 2 * PAD;
  // SVG's y axis points down; the airfoil's points up.
  const at = ([x, y]) => [(PAD + (x - x0) * scale).toFixed(2),
                          (PAD + (y1 - y) * scale).toFixed(2)];
  const points = (list) => list.map((p) => at(p).join(",")).join(" ");

  const svg = $("plot");
  svg.setAttribute("viewBox", `0 0 ${width.toFixed(2)} ${height.toFixed(2)}`);
  svg.replaceChildren(svg.querySelector("title"));
  if (outline.length) svg.append(svgElement("polygon", { id: "outline", points: points(outline) }));
  const [le, te] = [at(answer.leading_edge), at(answer.trailing_edge)];
  svg.append(
    svgElement("line", { id: "chord", x1: le[0], y1: le[1], x2: te[0], y2: te[1] }),
    svgElement("polyline", { id: "camber-line", points: points(answer.camber) }),
    svgElement("circle", { id: "le-marker", cx: le[0], cy: le[1], r: 5 }),
    svgElement("circle", { id: "te-marker", cx: te[0], cy: te[1], r: 5 }),
  );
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
    ["method", "Recipe", `${answer.method}, ${answer.convention}, ${answer.resolution} cells` +
      (answer.plain ? ", plain" : "")],
    ["time", "Compute time", `${total.toFixed(1)} ms`],
  ];
  $("params").tBodies[0].replaceChildren(...rows.map(([key, label, value]) => {
    const row = document.createElement("tr");
    row.append(element("th", label, { scope: "row" }), element("td", value, { "data-param": key }));
    return row;
  }));
}

function showImages(images) {
  // Each kind's caption comes with its checkbox, which the service renders into the page.
  const caption = (kind) =>
    document.querySelector(`input[name=image][value="${kind}"]`)?.dataset.caption ?? kind;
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
