// Draws a simulated run (the digital twin's trace, `show.replay`, docs/experiments.md) over the
// display page: each robot's body and heading, what its line sensors and colour sensor read, a
// line from its planned position to where it actually is, and where the run failed.
//
// `drawReplay(ctx, trace, t_s, mmToPx)` draws the trace at plan time t_s on any canvas context,
// `mmToPx([x_mm, y_mm])` giving the point in the context's coordinates (a number instead of a
// function is taken as a plain scale). `attachReplay(show, api)` lays one more canvas over the
// page and redraws it every animation frame and on every seek/renderAt of the page's API.

const SENSOR_DEFAULTS = { line_forward_mm: 8.0, line_spacing_mm: 2.4, color_forward_mm: 6.0 };
const COLOR_CSS = {
  black: "#000",
  red: "#e00",
  green: "#0b0",
  yellow: "#ee0",
  blue: "#00e",
  magenta: "#e0e",
  cyan: "#0dd",
  white: "#fff",
};
const BODY_FILL = "rgba(90, 90, 90, 0.28)";
const BODY_STROKE = "rgba(40, 40, 40, 0.9)";
const FAILED_STROKE = "rgba(220, 0, 0, 0.95)";
const PLANNED_STROKE = "rgba(0, 140, 0, 0.9)";

// The robot at t_s: the two samples around it interpolated (the pose) or the nearer one (the
// readings); before the first sample the first, after the last the last.
export function sampleAt(robot, dtS, tS) {
  const s = robot.samples;
  if (!s || s.length === 0) return null;
  if (tS <= s[0].t_s) return s[0];
  const last = s[s.length - 1];
  if (tS >= last.t_s) return last;
  let i = Math.floor((tS - s[0].t_s) / dtS);
  i = Math.max(0, Math.min(s.length - 2, i));
  while (i > 0 && s[i].t_s > tS) i--;
  while (i < s.length - 2 && s[i + 1].t_s <= tS) i++;
  const a = s[i];
  const b = s[i + 1];
  const f = b.t_s > a.t_s ? (tS - a.t_s) / (b.t_s - a.t_s) : 0;
  let dh = b.heading_deg - a.heading_deg;
  dh -= 360 * Math.round(dh / 360);
  const near = f < 0.5 ? a : b;
  return {
    ...near,
    t_s: tS,
    x_mm: a.x_mm + f * (b.x_mm - a.x_mm),
    y_mm: a.y_mm + f * (b.y_mm - a.y_mm),
    heading_deg: a.heading_deg + f * dh,
  };
}

function mapper(mmToPx) {
  if (typeof mmToPx === "function") return mmToPx;
  const k = Number(mmToPx) || 1;
  return ([x, y]) => [x * k, y * k];
}

// A point `ahead` mm in front of and `right` mm to the right of a pose (0 deg = +x, 90 deg = +y:
// clockwise on the screen, so "right" is heading + 90 deg).
function robotPoint(p, ahead, right) {
  const h = (p.heading_deg * Math.PI) / 180;
  return [p.x_mm + ahead * Math.cos(h) - right * Math.sin(h), p.y_mm + ahead * Math.sin(h) + right * Math.cos(h)];
}

// Draws the replay `trace` at plan time `tS`. `options.planned`: per robot the planned position
// [x_mm, y_mm] (the page's frame), drawn as a ring joined to the robot; `options.outcome`: the
// run's outcome, whose failure is marked from its time on.
export function drawReplay(ctx, trace, tS, mmToPx, options = {}) {
  if (!trace || !Array.isArray(trace.robots)) return;
  const toPx = mapper(mmToPx);
  const pxPerMm = Math.hypot(...sub(toPx([1, 0]), toPx([0, 0])));
  const radius = (trace.radius_mm ?? 15) * pxPerMm;
  const sensors = { ...SENSOR_DEFAULTS, ...(trace.sensors ?? {}) };
  const failure = options.outcome && options.outcome.status === "failure" ? options.outcome : null;
  const failedNow = failure && tS >= failure.t_s;
  ctx.save();
  ctx.lineCap = "round";
  trace.robots.forEach((robot, i) => {
    const p = sampleAt(robot, trace.dt_s || 0.05, tS);
    if (!p) return;
    const c = toPx([p.x_mm, p.y_mm]);
    const planned = options.planned?.[i];
    if (planned) {
      const q = toPx(planned);
      ctx.strokeStyle = PLANNED_STROKE;
      ctx.lineWidth = Math.max(1, 0.8 * pxPerMm);
      ctx.setLineDash([3 * pxPerMm, 2 * pxPerMm]);
      ctx.beginPath();
      ctx.moveTo(q[0], q[1]);
      ctx.lineTo(c[0], c[1]);
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.beginPath();
      ctx.arc(q[0], q[1], 2.5 * pxPerMm, 0, 2 * Math.PI);
      ctx.stroke();
    }
    // The body and its heading.
    const failedHere = failedNow && failure.robot === i;
    ctx.fillStyle = BODY_FILL;
    ctx.strokeStyle = failedHere ? FAILED_STROKE : BODY_STROKE;
    ctx.lineWidth = Math.max(1, (failedHere ? 1.5 : 0.8) * pxPerMm);
    ctx.beginPath();
    ctx.arc(c[0], c[1], radius, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    // The top LED, in the colour the program set (trace samples carry `led` once it is set).
    if (typeof p.led === "string" && /^#[0-9a-f]{6}$/i.test(p.led)) {
      ctx.fillStyle = p.led;
      ctx.beginPath();
      ctx.arc(c[0], c[1], 0.3 * radius, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
    }
    const nose = toPx(robotPoint(p, (trace.radius_mm ?? 15) * 0.95, 0));
    ctx.beginPath();
    ctx.moveTo(c[0], c[1]);
    ctx.lineTo(nose[0], nose[1]);
    ctx.stroke();
    // The line sensors, left to right: filled where one sees a line.
    const bits = String(p.line ?? "");
    const n = bits.length;
    const spacing = sensors.line_right_mm ? null : sensors.line_spacing_mm;
    for (let k = 0; k < n; k++) {
      const right = spacing === null ? sensors.line_right_mm[k] : (k - (n - 1) / 2) * spacing;
      const s = toPx(robotPoint(p, sensors.line_forward_mm, right));
      ctx.fillStyle = bits[k] === "1" ? "#f80" : "#fff";
      ctx.strokeStyle = "#333";
      ctx.lineWidth = Math.max(0.5, 0.3 * pxPerMm);
      ctx.beginPath();
      ctx.arc(s[0], s[1], 0.9 * pxPerMm, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
    }
    // The colour sensor, in the colour it reads.
    const cs = toPx(robotPoint(p, sensors.color_forward_mm, 0));
    ctx.fillStyle = COLOR_CSS[p.color] ?? "#888";
    ctx.strokeStyle = "#333";
    ctx.beginPath();
    ctx.arc(cs[0], cs[1], 1.6 * pxPerMm, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    // Its name and what it does.
    ctx.fillStyle = "rgba(30, 30, 30, 0.9)";
    ctx.font = `${Math.max(8, 4 * pxPerMm)}px system-ui, sans-serif`;
    ctx.textAlign = "center";
    ctx.fillText(`${robot.name} ${p.action ?? ""}`, c[0], c[1] - radius - 1.5 * pxPerMm);
  });
  if (failedNow) {
    const f = toPx([failure.x_mm, failure.y_mm]);
    const r = 6 * pxPerMm;
    ctx.strokeStyle = FAILED_STROKE;
    ctx.lineWidth = Math.max(1.5, 1.2 * pxPerMm);
    ctx.beginPath();
    ctx.moveTo(f[0] - r, f[1] - r);
    ctx.lineTo(f[0] + r, f[1] + r);
    ctx.moveTo(f[0] + r, f[1] - r);
    ctx.lineTo(f[0] - r, f[1] + r);
    ctx.stroke();
    ctx.fillStyle = FAILED_STROKE;
    ctx.textAlign = "left";
    const label = `${failure.class} (robot ${trace.robots[failure.robot]?.name ?? failure.robot}, t = ${failure.t_s.toFixed(2)} s)`;
    ctx.fillText(label, f[0] + r + 2, f[1] + r);
  }
  ctx.restore();
}

function sub(a, b) {
  return [a[0] - b[0], a[1] - b[1]];
}

// One more canvas over the page's two, redrawn every animation frame and whenever the page's
// API seeks or renders a time (so `ozomapf render` films the replay too).
export function attachReplay(show, api, doc = document) {
  const replay = show.replay;
  if (!replay || !replay.trace) return null;
  const canvas = doc.createElement("canvas");
  canvas.id = "replay-layer";
  canvas.setAttribute("aria-label", "the simulated robots");
  canvas.style.pointerEvents = "none";
  canvas.style.zIndex = "1";
  doc.body.appendChild(canvas);
  const ctx = canvas.getContext("2d");
  let lastT = null;

  function draw(force = false, at = null) {
    const t = at ?? api.state().t_s;
    const w = window.innerWidth;
    const h = window.innerHeight;
    const dpr = window.devicePixelRatio || 1;
    const pw = Math.max(1, Math.round(w * dpr));
    const ph = Math.max(1, Math.round(h * dpr));
    const resized = canvas.width !== pw || canvas.height !== ph;
    if (!force && !resized && t === lastT) return;
    lastT = t;
    if (resized) {
      canvas.width = pw;
      canvas.height = ph;
      canvas.style.width = `${w}px`;
      canvas.style.height = `${h}px`;
    }
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    const frame = api.frame();
    const planned = frame?.agents?.map((a) => a.p ?? null);
    drawReplay(ctx, replay.trace, t, (pt) => api.toScreen(pt).map((v) => v * dpr), {
      planned,
      outcome: replay.outcome,
    });
  }

  for (const name of ["seek", "renderAt", "reset", "seekBy", "setRotated", "toggleRotation"]) {
    const original = api[name];
    if (typeof original !== "function") continue;
    api[name] = (...args) => {
      const result = original(...args);
      draw(true, name === "renderAt" ? Number(args[0]) : null);
      return result;
    };
  }
  const loop = () => {
    draw();
    requestAnimationFrame(loop);
  };
  requestAnimationFrame(loop);
  draw(true);
  return { canvas, draw };
}
