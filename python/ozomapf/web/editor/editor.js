// The map editor page: wires the model, the drawing and the server API together.

import { agentColor } from "../common/agent-colors.js";
import { apiFetch, withToken } from "../common/api.js";
import { download, fileNameFor, readPicked } from "./files.js";
import { borderAt, tileAt } from "./geometry.js";
import * as model from "./model.js";
import { draw, drawHover, pointerToGrid } from "./render.js";

const $ = (id) => document.getElementById(id);
const UNDO_LIMIT = 200;

const ui = {
  inst: model.emptyInstance(),
  selected: -1,
  undo: [],
  canSave: false,
  fileName: null,
  painting: null,
  dirty: false,
};

// -- messages -----------------------------------------------------------------------------------

function say(text, isError = false) {
  const el = $("message");
  el.textContent = text;
  el.classList.toggle("error", isError);
}

function describeError(e) {
  return e.line ? `line ${e.line}: ${e.message}` : e.message;
}

// -- state changes ------------------------------------------------------------------------------

/** Applies an edit result ({inst, error}); records undo; redraws. */
function apply(result, { record = true } = {}) {
  if (result.error) {
    say(result.error, true);
    return false;
  }
  if (result.inst === ui.inst) return false;
  if (record) {
    ui.undo.push(ui.inst);
    if (ui.undo.length > UNDO_LIMIT) ui.undo.shift();
  }
  ui.inst = result.inst;
  ui.dirty = true;
  say("");
  refresh();
  return true;
}

function loadInstance(inst, fileName = null) {
  ui.inst = model.normalize({ ...model.emptyInstance(), ...inst, agents: inst.agents ?? [] });
  ui.selected = ui.inst.agents.length ? 0 : -1;
  ui.undo = [];
  if (fileName !== null) ui.fileName = fileName;
  refresh();
}

function undo() {
  const previous = ui.undo.pop();
  if (!previous) {
    say("nothing to undo");
    return;
  }
  ui.inst = previous;
  ui.dirty = true;
  ui.selected = Math.min(ui.selected, ui.inst.agents.length - 1);
  refresh();
}

// -- drawing ------------------------------------------------------------------------------------

function refresh() {
  const { inst } = ui;
  draw($("grid"), inst, ui.selected);
  if (document.activeElement !== $("title")) $("title").value = inst.title;
  $("width").value = inst.width;
  $("height").value = inst.height;
  const list = $("agents");
  list.replaceChildren();
  inst.agents.forEach((a, i) => {
    const li = document.createElement("li");
    li.dataset.index = String(i);
    li.className = i === ui.selected ? "selected" : "";
    const chip = document.createElement("span");
    chip.className = "chip";
    chip.style.background = agentColor(i);
    const name = document.createElement("span");
    name.className = "name";
    name.textContent = a.name;
    const where = document.createElement("span");
    where.className = "where";
    const fmt = (c) => (c ? `(${c[0]},${c[1]})` : "—");
    where.textContent = `${fmt(a.start)} → ${fmt(a.goal)}`;
    li.append(chip, name, where);
    li.addEventListener("click", () => selectAgent(i));
    list.append(li);
  });
  const agent = inst.agents[ui.selected];
  $("agent-name").value = agent ? agent.name : "";
  $("agent-name").disabled = !agent;
  $("remove-agent").disabled = !agent;
  $("undo").disabled = ui.undo.length === 0;
  $("file-name").textContent = ui.fileName ? `${ui.fileName}${ui.canSave ? "" : " (download only)"}` : "";
  const issues = model.problems(inst);
  $("problems").textContent = issues.length ? `Before solving or saving: ${issues.join("; ")}.` : "";
}

function selectAgent(i) {
  ui.selected = i;
  refresh();
}

// -- the grid's pointer tools ----------------------------------------------------------------------

function currentTool() {
  return document.querySelector('input[name="tool"]:checked').value;
}

function setTool(name) {
  const input = document.querySelector(`input[name="tool"][value="${name}"]`);
  if (input) input.checked = true;
}

function hoverFor(point) {
  const [px, py] = point;
  if (currentTool() === "wall") {
    const border = borderAt(ui.inst, px, py);
    return border ? { kind: "border", a: border[0], b: border[1] } : null;
  }
  const tile = tileAt(ui.inst, px, py);
  return tile ? { kind: "tile", tile } : null;
}

/** The agent a start/goal click acts on: the selected one, or a new one when there is none. */
function agentForMarker() {
  if (ui.selected >= 0 && ui.selected < ui.inst.agents.length) return ui.selected;
  if (!apply(model.addAgent(ui.inst))) return -1;
  ui.selected = ui.inst.agents.length - 1;
  return ui.selected;
}

function clickAt(point) {
  const tool = currentTool();
  const hover = hoverFor(point);
  if (!hover) return;
  if (tool === "wall") {
    apply(model.toggleWall(ui.inst, hover.a, hover.b));
  } else if (tool === "block") {
    const [x, y] = hover.tile;
    ui.painting = { blocking: !model.isBlocked(ui.inst, x, y), last: `${x},${y}` };
    apply(model.toggleBlocked(ui.inst, x, y));
  } else {
    const index = agentForMarker();
    if (index < 0) return;
    apply(model.placeMarker(ui.inst, index, tool, ...hover.tile));
  }
}

/** Dragging with the block tool paints (or clears) every tile it passes. */
function dragAt(point) {
  if (!ui.painting || currentTool() !== "block") return;
  const tile = tileAt(ui.inst, ...point);
  if (!tile) return;
  const k = `${tile[0]},${tile[1]}`;
  if (k === ui.painting.last) return;
  ui.painting.last = k;
  if (model.isBlocked(ui.inst, ...tile) !== ui.painting.blocking) apply(model.toggleBlocked(ui.inst, ...tile));
}

function wireGrid() {
  const svg = $("grid");
  svg.addEventListener("pointerdown", (ev) => {
    if (ev.button !== 0) return;
    svg.setPointerCapture(ev.pointerId);
    clickAt(pointerToGrid(svg, ev));
  });
  svg.addEventListener("pointermove", (ev) => {
    const point = pointerToGrid(svg, ev);
    drawHover(svg, hoverFor(point));
    if (ev.buttons & 1) dragAt(point);
  });
  const stop = () => {
    ui.painting = null;
  };
  svg.addEventListener("pointerup", stop);
  svg.addEventListener("pointercancel", stop);
  svg.addEventListener("pointerleave", () => drawHover(svg, null));
}

// -- the side panel -----------------------------------------------------------------------------

function wirePanel() {
  $("title").addEventListener("change", () => apply(model.setTitle(ui.inst, $("title").value)));
  $("add-agent").addEventListener("click", () => {
    if (apply(model.addAgent(ui.inst))) {
      ui.selected = ui.inst.agents.length - 1;
      setTool("start");
      refresh();
    }
  });
  $("remove-agent").addEventListener("click", () => {
    if (ui.selected < 0) return;
    if (apply(model.removeAgent(ui.inst, ui.selected))) {
      ui.selected = Math.min(ui.selected, ui.inst.agents.length - 1);
      refresh();
    }
  });
  $("agent-name").addEventListener("change", () => {
    if (ui.selected >= 0 && !apply(model.renameAgent(ui.inst, ui.selected, $("agent-name").value))) refresh();
  });
  $("resize").addEventListener("click", () => {
    apply(model.resize(ui.inst, Number($("width").value), Number($("height").value)));
  });
  $("undo").addEventListener("click", undo);
  $("new").addEventListener("click", () => {
    ui.undo.push(ui.inst);
    ui.inst = model.emptyInstance(ui.inst.width, ui.inst.height);
    ui.dirty = true;
    ui.selected = -1;
    refresh();
  });
  $("load").addEventListener("click", () => $("file-input").click());
  $("file-input").addEventListener("change", loadPickedFile);
  $("save").addEventListener("click", save);
  $("download").addEventListener("click", downloadToml);
  $("solve").addEventListener("click", solve);
  $("open-display").href = withToken("../display/");
  $("display-link").href = withToken("../display/");
  $("remote-link").href = withToken("../remote/");
}

function wireLeaving() {
  window.addEventListener("beforeunload", (ev) => {
    if (!ui.dirty) return;
    ev.preventDefault();
    ev.returnValue = "";
  });
}

function wireKeys() {
  document.addEventListener("keydown", (ev) => {
    const typing = ev.target instanceof HTMLInputElement || ev.target instanceof HTMLSelectElement;
    if ((ev.ctrlKey || ev.metaKey) && ev.key === "z" && !typing) {
      ev.preventDefault();
      undo();
      return;
    }
    if ((ev.ctrlKey || ev.metaKey) && ev.key === "s") {
      ev.preventDefault();
      save();
      return;
    }
    if (typing || ev.ctrlKey || ev.metaKey || ev.altKey) return;
    const tools = { 1: "block", 2: "wall", 3: "start", 4: "goal" };
    if (tools[ev.key]) setTool(tools[ev.key]);
  });
}

// -- talking to the server ----------------------------------------------------------------------

function readyOrSay() {
  const issues = model.problems(ui.inst);
  if (issues.length) {
    say(`Not yet: ${issues.join("; ")}.`, true);
    return false;
  }
  return true;
}

async function busy(button, work) {
  button.disabled = true;
  try {
    await work();
  } finally {
    button.disabled = false;
  }
}

async function save() {
  if (!readyOrSay()) return;
  await busy($("save"), async () => {
    try {
      const answer = await apiFetch("/api/instance", { body: { instance: model.normalize(ui.inst) } });
      ui.dirty = false;
      if (answer.saved) {
        say(`Saved to ${answer.saved}`);
      } else {
        download(ui.fileName || fileNameFor(ui.inst.title), answer.toml);
        say("Downloaded (the server was not started from a .toml file, so it keeps no file)");
      }
    } catch (e) {
      say(`Not saved: ${describeError(e)}`, true);
    }
  });
}

async function downloadToml() {
  if (!readyOrSay()) return;
  try {
    const answer = await apiFetch("/api/instance/format", { body: { instance: model.normalize(ui.inst) } });
    download(fileNameFor(ui.inst.title), answer.toml);
    ui.dirty = false;
    say("Downloaded");
  } catch (e) {
    say(`Cannot download: ${describeError(e)}`, true);
  }
}

async function loadPickedFile(ev) {
  const file = ev.target.files?.[0];
  ev.target.value = "";
  if (!file) return;
  try {
    const text = await readPicked(file);
    const answer = await apiFetch("/api/instance/parse", { body: { toml: text, source: file.name } });
    const previous = ui.inst;
    loadInstance(answer.instance);
    ui.undo = [previous];
    ui.dirty = true;
    refresh();
    say(`Loaded ${file.name} (saving downloads a file: the server keeps only the file it was started with)`);
  } catch (e) {
    say(`Cannot load ${file.name}: ${describeError(e)}`, true);
  }
}

async function solve() {
  const result = $("solve-result");
  const link = $("open-display");
  if (!readyOrSay()) return;
  link.hidden = true;
  result.className = "result";
  result.textContent = "Solving…";
  await busy($("solve"), async () => {
    try {
      const body = { instance: model.normalize(ui.inst), semantics: $("semantics").value };
      if ($("preset").value) body.preset = $("preset").value;
      const answer = await apiFetch("/api/solve", { body });
      result.className = "result ok";
      result.textContent = `Solved (${answer.semantics}): sum of costs ${answer.cost}, makespan ${answer.makespan}`;
      link.hidden = false;
    } catch (e) {
      result.className = "result error";
      const what = { no_plan: "No plan", validation: "Plan not valid", instance: "Instance not valid" }[e.kind];
      result.textContent = `${what ? `${what}: ` : ""}${describeError(e)}`;
    }
  });
}

async function start() {
  wireGrid();
  wirePanel();
  wireKeys();
  wireLeaving();
  refresh();
  try {
    const answer = await apiFetch("/api/instance");
    ui.canSave = Boolean(answer.can_save);
    if (answer.instance) loadInstance(answer.instance, answer.path);
    else refresh();
    say(answer.can_save ? `Editing ${answer.path}: Save writes it back` : "");
  } catch (e) {
    say(`Cannot reach the server: ${describeError(e)}`, true);
  }
  document.body.dataset.ready = "true";
}

start();
