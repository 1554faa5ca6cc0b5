// Draws the agents of one frame (slice.js) in one of three modes, all from show data:
// - "robot": the paper's colored segments with curves, artificial intersections (bars) and U-turn
//   codes, exactly the pieces of the frame (docs/show.md, "Rule for the page");
// - "sharp": the animated segment as one black line with sharp turns (each arc drawn as the
//   corner through its tile centre), no bars or codes;
// - "full": every agent's whole path at once (the paper's Fig. 8), each agent in its own color
//   (common/agent-colors.js, the editor's colors) and in its own lane (fullPlanLanes), so that
//   paths that share tiles can be told apart.
// The context is already set to show millimetres (view.js).

import { agentColor } from "../common/agent-colors.js";
import { rgb } from "./draw-map.js";
import { slicePath } from "./slice.js";

const RAD = Math.PI / 180;

function tracePiece(ctx, piece) {
  if (piece.kind === "arc") {
    const a0 = piece.start_deg * RAD;
    const a1 = (piece.start_deg + piece.sweep_deg) * RAD;
    ctx.moveTo(piece.center[0] + piece.radius_mm * Math.cos(a0), piece.center[1] + piece.radius_mm * Math.sin(a0));
    ctx.arc(piece.center[0], piece.center[1], piece.radius_mm, a0, a1, piece.sweep_deg < 0);
  } else {
    ctx.moveTo(piece.from[0], piece.from[1]);
    ctx.lineTo(piece.to[0], piece.to[1]);
  }
}

// The sharp corner of a whole arc primitive: the tile centre (start + end - arc centre).
function cornerOf(prim) {
  const a0 = prim.start_deg * RAD;
  const a1 = (prim.start_deg + prim.sweep_deg) * RAD;
  const r = prim.radius_mm;
  const [cx, cy] = prim.center;
  const p0 = [cx + r * Math.cos(a0), cy + r * Math.sin(a0)];
  const p1 = [cx + r * Math.cos(a1), cy + r * Math.sin(a1)];
  return { p0, p1, corner: [p0[0] + p1[0] - cx, p0[1] + p1[1] - cy] };
}

// A piece cut from an arc, drawn along the two legs of the arc's corner: the fraction of the arc
// length maps to the same fraction of the corner's length (both legs are equally long).
function traceSharp(ctx, piece) {
  if (piece.kind !== "arc") {
    tracePiece(ctx, piece);
    return;
  }
  const src = piece.source;
  const { p0, p1, corner } = cornerOf(src);
  const span = src.s1_mm - src.s0_mm;
  const at = (s) => {
    const f = span > 0 ? (s - src.s0_mm) / span : 0;
    const [a, b, g] = f <= 0.5 ? [p0, corner, f * 2] : [corner, p1, f * 2 - 1];
    return [a[0] + (b[0] - a[0]) * g, a[1] + (b[1] - a[1]) * g];
  };
  const q0 = at(piece.s0_mm);
  const q1 = at(piece.s1_mm);
  const f0 = span > 0 ? (piece.s0_mm - src.s0_mm) / span : 0;
  const f1 = span > 0 ? (piece.s1_mm - src.s0_mm) / span : 0;
  ctx.moveTo(q0[0], q0[1]);
  if (f0 < 0.5 && f1 > 0.5) ctx.lineTo(corner[0], corner[1]);
  ctx.lineTo(q1[0], q1[1]);
}

// Color strings by color array: the frame's colors are the show's own arrays, so each is turned
// into a CSS string once.
const cssColors = new WeakMap();
function css(c) {
  let text = cssColors.get(c);
  if (text === undefined) {
    text = rgb(c);
    cssColors.set(c, text);
  }
  return text;
}

function traceBar(ctx, bar) {
  const a = bar.angle_deg * RAD;
  const c = Math.cos(a);
  const s = Math.sin(a);
  const [x, y] = bar.at;
  const u = bar.width_mm / 2;
  const v = bar.thickness_mm / 2;
  // The rectangle's corners: at + rotate(angle) (+-u, +-v).
  ctx.moveTo(x + c * u - s * v, y + s * u + c * v);
  ctx.lineTo(x - c * u - s * v, y - s * u + c * v);
  ctx.lineTo(x - c * u + s * v, y - s * u - c * v);
  ctx.lineTo(x + c * u + s * v, y + s * u - c * v);
  ctx.closePath();
}

// Draws items in their order, one path per run of consecutive items of the same color (the same
// picture as one path per item: only same-colored neighbours share a path).
function drawRuns(ctx, items, trace, paint) {
  let current = null;
  for (const item of items) {
    const color = css(item.rgb);
    if (color !== current) {
      if (current !== null) paint(ctx, current);
      current = color;
      ctx.beginPath();
    }
    trace(ctx, item);
  }
  if (current !== null) paint(ctx, current);
}

const strokeWith = (ctx, color) => {
  ctx.strokeStyle = color;
  ctx.stroke();
};
const fillWith = (ctx, color) => {
  ctx.fillStyle = color;
  ctx.fill();
};
const traceCode = (ctx, u) => {
  ctx.moveTo(u.at[0] + u.radius_mm, u.at[1]);
  ctx.arc(u.at[0], u.at[1], u.radius_mm, 0, 2 * Math.PI);
};

function drawRobot(ctx, agent, lineMm) {
  ctx.lineWidth = lineMm;
  ctx.lineCap = "butt";
  ctx.lineJoin = "miter";
  // Pieces, then bars, then codes: the frame's `order` (it lists them in that order already).
  drawRuns(ctx, agent.pieces, tracePiece, strokeWith);
  drawRuns(ctx, agent.bars, traceBar, fillWith);
  drawRuns(ctx, agent.uturns, traceCode, fillWith);
}

function drawSharp(ctx, agent, lineMm, color) {
  if (agent.pieces.length === 0) return;
  ctx.lineWidth = lineMm;
  ctx.lineCap = "butt";
  ctx.lineJoin = "miter";
  ctx.strokeStyle = css(color);
  ctx.beginPath();
  for (const piece of agent.pieces) traceSharp(ctx, piece);
  ctx.stroke();
}

// The full plan's lanes: agents' paths often share tiles (in the snake all six run the same
// corridor), so agent i's whole path is drawn shifted by (d, d) mm, d = (i - (n - 1) / 2) x lane:
// paths along a row move apart vertically, along a column horizontally, all within 0.4 tile of
// the tile centre line. One entry per show agent: {name, color, offset_mm, width_mm}.
export function fullPlanLanes(show) {
  const n = show.agents.length;
  const lineMm = show.display.line_mm;
  const lane = Math.min(1.2 * lineMm, (0.8 * show.display.tile_mm) / Math.max(n, 1));
  const widthMm = Math.max(Math.min(lineMm, 0.85 * lane), 0.8);
  return show.agents.map((agent, i) => ({
    name: agent.name,
    color: agentColor(i),
    offset_mm: (i - (n - 1) / 2) * lane,
    width_mm: widthMm,
  }));
}

function drawFull(ctx, showAgent, lane) {
  ctx.save();
  ctx.translate(lane.offset_mm, lane.offset_mm);
  ctx.lineWidth = lane.width_mm;
  ctx.lineCap = "butt";
  ctx.lineJoin = "miter";
  ctx.strokeStyle = lane.color;
  ctx.beginPath();
  for (const piece of slicePath(showAgent.path, showAgent.s_min_mm, showAgent.s_max_mm)) tracePiece(ctx, piece);
  ctx.stroke();
  ctx.restore();
}

export function drawAgents(ctx, show, frame, mode) {
  const lineMm = show.display.line_mm;
  const lanes = mode === "full" ? fullPlanLanes(show) : null;
  frame.agents.forEach((agent, i) => {
    if (mode === "full") {
      drawFull(ctx, show.agents[i], lanes[i]);
    } else if (mode === "sharp") {
      drawSharp(ctx, agent, lineMm, show.colors.middle);
    } else {
      drawRobot(ctx, agent, lineMm);
    }
  });
}

// The countdown number and the full-screen start flash (device-pixel context, identity transform
// for the flash; the number is drawn in show millimetres at timeline.countdown.at).
export function drawFlash(ctx, color) {
  ctx.save();
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = rgb(color);
  ctx.fillRect(0, 0, ctx.canvas.width, ctx.canvas.height);
  ctx.restore();
}

export function drawCountdown(ctx, countdown, number) {
  if (!countdown) return;
  ctx.fillStyle = rgb(countdown.rgb);
  ctx.font = `bold ${countdown.size_mm}px system-ui, sans-serif`;
  ctx.textAlign = "center";
  ctx.textBaseline = "middle";
  ctx.fillText(String(number), countdown.at[0], countdown.at[1]);
}
