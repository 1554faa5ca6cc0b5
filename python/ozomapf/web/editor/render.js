// Drawing the instance as SVG, in tile units (tile (x, y) covers [x, x+1] x [y, y+1]).

import { agentColor } from "../common/agent-colors.js";
import { borderSegment } from "./geometry.js";

const SVG_NS = "http://www.w3.org/2000/svg";
export const MARGIN = 0.25;

function el(name, attrs = {}, text = null) {
  const node = document.createElementNS(SVG_NS, name);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, String(v));
  if (text !== null) node.textContent = text;
  return node;
}

/** Redraws the whole instance into `svg`; `selected` is the selected agent's index. */
export function draw(svg, inst, selected) {
  svg.replaceChildren();
  svg.setAttribute("viewBox", `${-MARGIN} ${-MARGIN} ${inst.width + 2 * MARGIN} ${inst.height + 2 * MARGIN}`);
  const tiles = el("g", { class: "tiles" });
  const blocked = new Set(inst.blocked.map(([x, y]) => `${x},${y}`));
  for (let y = 0; y < inst.height; y += 1) {
    for (let x = 0; x < inst.width; x += 1) {
      const isBlocked = blocked.has(`${x},${y}`);
      tiles.append(el("rect", { x, y, width: 1, height: 1, class: isBlocked ? "tile blocked" : "tile", "data-x": x, "data-y": y }));
    }
  }
  svg.append(tiles);
  svg.append(el("rect", { x: 0, y: 0, width: inst.width, height: inst.height, class: "perimeter" }));

  const walls = el("g", { class: "walls" });
  for (const [a, b] of inst.walls) {
    const [x1, y1, x2, y2] = borderSegment(a, b);
    walls.append(el("line", { x1, y1, x2, y2, class: "wall" }));
  }
  svg.append(walls);

  const markers = el("g", { class: "markers" });
  inst.agents.forEach((agent, i) => {
    const color = agentColor(i);
    const cls = i === selected ? " selected" : "";
    if (agent.goal) {
      const [x, y] = agent.goal;
      const g = el("g", { class: `goal${cls}`, "data-agent": agent.name });
      g.append(el("rect", { x: x + 0.1, y: y + 0.1, width: 0.8, height: 0.8, rx: 0.1, stroke: color, class: "goal-frame" }));
      g.append(el("text", { x: x + 0.5, y: y + 0.82, fill: color, class: "goal-label" }, `▼ ${agent.name}`));
      markers.append(g);
    }
    if (agent.start) {
      const [x, y] = agent.start;
      const g = el("g", { class: `start${cls}`, "data-agent": agent.name });
      g.append(el("circle", { cx: x + 0.5, cy: y + 0.42, r: 0.25, fill: color, class: "start-disk" }));
      g.append(el("text", { x: x + 0.5, y: y + 0.42, class: "start-label" }, agent.name));
      markers.append(g);
    }
  });
  svg.append(markers);
  svg.append(el("g", { class: "hover" }));
}

/** Shows where a click would act: a tile, a border, or nothing. */
export function drawHover(svg, hover) {
  const layer = svg.querySelector("g.hover");
  if (!layer) return;
  layer.replaceChildren();
  if (!hover) return;
  if (hover.kind === "tile") {
    const [x, y] = hover.tile;
    layer.append(el("rect", { x: x + 0.03, y: y + 0.03, width: 0.94, height: 0.94, class: "hover-tile" }));
  } else if (hover.kind === "border") {
    const [x1, y1, x2, y2] = borderSegment(hover.a, hover.b);
    layer.append(el("line", { x1, y1, x2, y2, class: "hover-wall" }));
  }
}

/** A pointer event's position in tile units. */
export function pointerToGrid(svg, event) {
  const point = svg.createSVGPoint();
  point.x = event.clientX;
  point.y = event.clientY;
  const p = point.matrixTransform(svg.getScreenCTM().inverse());
  return [p.x, p.y];
}
