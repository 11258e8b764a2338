// What both pages share: element helpers and the problem panel (an answer of
// application/problem+json, shown with its stable code). Loaded before each page's script.
"use strict";

const SVG_NS = "http://www.w3.org/2000/svg";

const $ = (id) => document.getElementById(id);

function element(tag, text, attributes = {}) {
  const node = document.createElement(tag);
  node.textContent = text;
  for (const [name, value] of Object.entries(attributes)) node.setAttribute(name, value);
  return node;
}

function svgElement(tag, attributes = {}, text = null) {
  const node = document.createElementNS(SVG_NS, tag);
  for (const [name, value] of Object.entries(attributes)) node.setAttribute(name, value);
  if (text !== null) node.textContent = text;
  return node;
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
