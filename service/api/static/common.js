// What both pages share: element helpers, the request with its status line, and the problem
// panel (an answer of application/problem+json, shown with its stable code). Loaded before
// each page's script.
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

// A number box as typed, null when empty: the service, not the page, says what is out of range.
function optionalNumber(id) {
  const text = $(id).value.trim();
  return text === "" ? null : Number(text);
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

// POST to the service, the submit button held and the status line kept meanwhile; an answer
// shows the result (the problem panel hidden) for onAnswer to fill, a problem the problem panel
// unless onProblem (given the problem) takes it over and resolves to true.
async function post(path, request, onAnswer, onProblem = null) {
  const started = performance.now();
  $("submit").disabled = true;
  $("status").textContent = "Computing…";
  try {
    const response = await fetch(path, {
      method: "POST",
      headers: { Accept: "application/json", ...request.headers },
      body: request.body,
    });
    const body = await response.json().catch(() => null);
    if (response.ok) {
      $("error").hidden = true;
      $("result").hidden = false;
      onAnswer(body);
      $("status").textContent = `Answered in ${Math.round(performance.now() - started)} ms.`;
    } else if (!(onProblem && await onProblem(body))) {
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
