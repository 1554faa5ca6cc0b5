// The readiness checklist on the display page (docs/classroom.md): a panel with the battery
// reminder, the program to load (the server's reflex.ozocode and Ozobot's editor), the printable
// labels, and per robot its name, label colour, start tile and heading and a check box; on the map
// each robot's start tile ringed in its label colour, and for the robot being calibrated a white
// circle there with Ozobot's screen-calibration steps. The run's start stays locked until every
// robot is checked, or until someone chooses "start anyway" (shown as a banner). The list lives on
// the server: the phone's remote page shows and ticks the same one. Loaded by main.js on a served
// page only.

import { programUrl, setOverride, summary, tickRobot, watchReadiness } from "../readiness/client.js";
import { printLabels } from "./readiness-labels.js";
import { BATTERY_NOTE, CALIBRATION_STEPS, CAMERA_NOTE, EDITOR_URL, PROGRAM_STEPS, robotsOf, seenByCamera, whereText } from "../readiness/robots.js";

const TICK_MS = 250;

function el(doc, tag, attrs = {}, text = "") {
  const e = doc.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

function list(doc, tag, items) {
  const l = el(doc, tag);
  for (const item of items) l.append(el(doc, "li", {}, item));
  return l;
}

function panelHtml(doc, robots) {
  const panel = el(doc, "aside", { id: "readiness", class: "overlay readiness-panel", "aria-label": "robot readiness" });
  const head = el(doc, "header");
  head.append(
    el(doc, "h2", {}, "Robots ready?"),
    el(doc, "span", { id: "ready-count", class: "ready-pill" }, "…"),
    el(doc, "button", { id: "ready-side", type: "button", title: "move this panel to the other side" }, "⇆"),
    el(doc, "button", { id: "ready-fold", type: "button", title: "fold / unfold the checklist" }, "▾"),
  );
  const body = el(doc, "div", { class: "ready-body" });
  const battery = el(doc, "section");
  battery.append(el(doc, "h3", {}, "1 · Battery"), el(doc, "p", {}, BATTERY_NOTE));
  const program = el(doc, "section");
  const links = el(doc, "p", { class: "ready-links" });
  links.append(
    el(doc, "a", { id: "ready-program", href: programUrl(), download: "reflex.ozocode" }, "⬇ reflex.ozocode"),
    el(doc, "a", { id: "ready-editor", href: EDITOR_URL, target: "_blank", rel: "noopener" }, "ozoblockly.com ↗"),
  );
  program.append(el(doc, "h3", {}, "2 · Program every robot"), list(doc, "ol", PROGRAM_STEPS), links);
  const labels = el(doc, "section");
  const print = el(doc, "button", { id: "ready-print", type: "button" }, "Print labels");
  labels.append(
    el(doc, "h3", {}, "3 · Tell them apart"),
    el(doc, "p", {}, "The program is the same for every robot: stick a printed label (name and colour) on each."),
    print,
  );
  const each = el(doc, "section");
  each.append(
    el(doc, "h3", {}, "4 · Each robot: calibrate, place, check"),
    el(doc, "p", { class: "note" }, "Tap “calibrate” for the steps at its start tile; place it facing the arrow."),
  );
  const ul = el(doc, "ul", { id: "ready-robots" });
  for (const r of robots) {
    const li = el(doc, "li", { "data-robot": r.name });
    const box = el(doc, "input", { type: "checkbox", "data-robot": r.name, id: `ready-${r.index}` });
    const label = el(doc, "label", { for: `ready-${r.index}` });
    const dot = el(doc, "span", { class: "ready-dot" });
    dot.style.background = r.color;
    const seen = el(doc, "span", { class: "ready-camera", "data-robot": r.name }, CAMERA_NOTE);
    seen.hidden = true;
    label.append(dot, el(doc, "b", {}, r.name), el(doc, "span", { class: "ready-where" }, ""), seen);
    const cal = el(doc, "button", { type: "button", "data-calibrate": r.name, title: "show the calibration steps at its start tile" }, "calibrate");
    li.append(box, label, cal);
    ul.append(li);
  }
  each.append(ul);
  const foot = el(doc, "footer");
  foot.append(
    el(doc, "p", { id: "ready-status", role: "status" }, ""),
    el(doc, "button", { id: "ready-override", type: "button", title: "allow the start with robots unchecked" }, "Start anyway"),
  );
  body.append(battery, program, labels, each);
  panel.append(head, body, foot);
  return panel;
}

// The rectangle (CSS px) of a map rectangle in mm, whichever way the map is turned.
function screenRect(api, [x, y, w, h]) {
  const [ax, ay] = api.toScreen([x, y]);
  const [bx, by] = api.toScreen([x + w, y + h]);
  return { left: Math.min(ax, bx), top: Math.min(ay, by), width: Math.abs(bx - ax), height: Math.abs(by - ay) };
}

export function createReadiness({ show, api, doc = document }) {
  const robots = robotsOf(show);
  const css = el(doc, "link", { rel: "stylesheet", href: "../readiness/readiness.css" });
  doc.head.append(css);
  const panel = panelHtml(doc, robots);
  const marks = el(doc, "div", { id: "readiness-marks", class: "overlay", "aria-hidden": "true" });
  const banner = el(doc, "div", { id: "override-banner", class: "overlay banner", role: "status" });
  doc.body.append(marks, panel, banner);
  const $ = (sel) => panel.querySelector(sel);
  const startButton = doc.getElementById("btn-start");
  const startTitle = startButton?.title ?? "";
  const radiusMm = show?.profile?.robot?.radius_mm ?? 15;
  let snapshot = null;
  let calibrating = null;
  let message = "";
  let layoutKey = "";

  const markOf = new Map();
  for (const r of robots) {
    const m = el(doc, "div", { class: "ready-mark", "data-robot": r.name });
    m.style.borderColor = r.color;
    const tag = el(doc, "span", { class: "ready-tag" }, r.name);
    tag.style.background = r.color;
    const disk = el(doc, "div", { class: "ready-disk" });
    const steps = el(doc, "div", { class: "ready-steps" });
    steps.append(el(doc, "b", {}, `Calibrate ${r.name} here`), list(doc, "ol", CALIBRATION_STEPS));
    m.append(disk, tag, steps);
    marks.append(m);
    markOf.set(r.name, m);
  }

  const checkedOf = (name) => Boolean(snapshot?.robots?.find((r) => r.name === name)?.checked);
  const began = () => {
    const st = api.state();
    return st.running || st.phase === "paused";
  };
  const ready = () => snapshot === null || snapshot.ready;

  function place() {
    const cal = api.calibration();
    // The key is the map's transform itself (where two of its points land), not the window's size:
    // an interval tick between a resize and the page's own re-layout would otherwise store the new
    // size with the old transform and never place the marks again.
    const key = `${cal.pxPerMm}|${api.toScreen([0, 0])}|${api.toScreen([1000, 1000])}|${innerWidth}x${innerHeight}`;
    if (key === layoutKey) return;
    layoutKey = key;
    const tiles = [];
    for (const r of robots) {
      const m = markOf.get(r.name);
      const rect = screenRect(api, [r.start[0] * r.tile_mm, r.start[1] * r.tile_mm, r.tile_mm, r.tile_mm]);
      tiles.push(rect);
      Object.assign(m.style, { left: `${rect.left}px`, top: `${rect.top}px`, width: `${rect.width}px`, height: `${rect.height}px` });
      const d = (2 * radiusMm + 8) * cal.pxPerMm;
      Object.assign(m.querySelector(".ready-disk").style, { width: `${d}px`, height: `${d}px` });
      const below = rect.top + rect.height / 2 < innerHeight / 2;
      const steps = m.querySelector(".ready-steps");
      steps.classList.toggle("below", below);
      steps.classList.toggle("above", !below);
      const where = panel.querySelector(`li[data-robot="${CSS.escape(r.name)}"] .ready-where`);
      where.textContent = whereText(r, (p) => api.toScreen(p));
    }
    chooseSide(tiles);
  }

  // The side of the screen where the panel covers fewer start tiles (until ⇆ is pressed).
  let sideChosenByHand = false;
  function chooseSide(tiles) {
    if (sideChosenByHand) return;
    const box = panel.getBoundingClientRect();
    // Where it would lie on either side (readiness.css: right 8 px, top 8 px; left 8 px, top 70 px).
    const covered = (left) =>
      tiles.filter((t) => {
        const x0 = left ? 8 : innerWidth - 8 - box.width;
        const y0 = left ? 70 : 8;
        return t.left < x0 + box.width && t.left + t.width > x0 && t.top < y0 + box.height && t.top + t.height > y0;
      }).length;
    const onLeft = panel.classList.contains("left");
    if (covered(!onLeft) < covered(onLeft)) panel.classList.toggle("left");
  }

  function render() {
    const all = snapshot ? snapshot.checked === snapshot.total : false;
    $("#ready-count").textContent = snapshot ? `${snapshot.checked}/${snapshot.total}` : "…";
    $("#ready-count").classList.toggle("ok", Boolean(snapshot?.ready));
    for (const box of panel.querySelectorAll("input[data-robot]")) box.checked = checkedOf(box.dataset.robot);
    for (const seen of panel.querySelectorAll(".ready-camera")) seen.hidden = !seenByCamera(snapshot, seen.dataset.robot);
    for (const [name, m] of markOf) {
      m.classList.toggle("checked", checkedOf(name));
      m.classList.toggle("calibrating", name === calibrating);
    }
    for (const b of panel.querySelectorAll("button[data-calibrate]")) b.classList.toggle("on", b.dataset.calibrate === calibrating);
    const override = Boolean(snapshot?.override);
    $("#ready-override").textContent = override ? "Undo “start anyway”" : "Start anyway";
    $("#ready-override").classList.toggle("on", override);
    $("#ready-override").hidden = all && !override;
    const status = snapshot?.ready
      ? all
        ? "Every robot is checked: press Start."
        : "Start is unlocked without the checklist."
      : "Start is locked until every robot is checked.";
    $("#ready-status").textContent = message || `${summary(snapshot)}. ${status}`;
    banner.style.display = override && !all ? "" : "none";
    banner.textContent = override && !all ? `Start anyway: ${summary(snapshot)}` : "";
  }

  let lastPhase = null;
  let autoFolded = false;
  function tick() {
    place();
    const phase = api.state().phase;
    if (phase !== lastPhase) {
      // The marks belong to the placement; once a run begins the panel folds out of the way.
      marks.style.display = phase === "ready" ? "" : "none";
      // Folded by the start, it unfolds again at the next placement (one folded by hand stays).
      if (lastPhase === "ready" && phase !== "ready" && !panel.classList.contains("folded")) {
        panel.classList.add("folded");
        autoFolded = true;
      } else if (phase === "ready" && autoFolded) {
        panel.classList.remove("folded");
        autoFolded = false;
      }
      lastPhase = phase;
    }
    if (startButton) {
      const locked = !ready() && !began();
      startButton.disabled = locked;
      startButton.title = locked ? "locked: check every robot on the readiness list first" : startTitle;
    }
  }

  const accept = (s) => {
    snapshot = s;
    if (calibrating && checkedOf(calibrating)) calibrating = null; // checked (here or on the phone): its arrow shows again
    message = "";
    render();
    tick();
  };
  const watcher = watchReadiness(accept, (e) => {
    message = `checklist: ${e.message}`;
    render();
  });
  const send = (promise) =>
    promise.then(watcher.deliver).catch((e) => {
      message = e.message;
      render();
    });

  panel.addEventListener("change", (e) => {
    const robot = e.target.dataset?.robot;
    if (!robot) return;
    send(tickRobot(robot, e.target.checked));
  });
  panel.addEventListener("click", (e) => {
    const b = e.target.closest("button");
    if (!b) return;
    b.blur();
    if (b.dataset.calibrate) {
      calibrating = calibrating === b.dataset.calibrate ? null : b.dataset.calibrate;
      render();
    } else if (b.id === "ready-override") send(setOverride(!snapshot?.override));
    else if (b.id === "ready-fold") panel.classList.toggle("folded");
    else if (b.id === "ready-side") {
      sideChosenByHand = true;
      panel.classList.toggle("left");
    }
    else if (b.id === "ready-print") printLabels({ robots, doc });
  });
  render();
  tick();
  const timer = setInterval(tick, TICK_MS);

  return {
    // Whether a start now is allowed (a paused run may always go on).
    allowsStart: () => ready() || began(),
    // A start was refused: say why, with the panel open.
    refuse() {
      panel.classList.remove("folded");
      message = `Not yet: ${summary(snapshot)}. Check every robot, or choose “Start anyway”.`;
      render();
    },
    calibrate(name) {
      calibrating = name;
      render();
    },
    state: () => snapshot,
    close() {
      clearInterval(timer);
      watcher.close();
    },
  };
}
