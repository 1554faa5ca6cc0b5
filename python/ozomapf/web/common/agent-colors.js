// One color per agent, the same on every page: the editor's start disks and goal frames, and the
// display's full-plan mode (each robot's whole path in its own color; the robot mode keeps the
// paper's blue, black and red). Ten well-separated colors dark enough on white, then hues a
// golden angle apart.

const PALETTE = ["#d93025", "#1a73e8", "#188038", "#e37400", "#9334e6", "#00838f", "#c2185b", "#5d4037", "#3949ab", "#827717"];
const GOLDEN_ANGLE_DEG = 137.508;

export function agentColor(index) {
  if (index < PALETTE.length) return PALETTE[index];
  const hue = ((index - PALETTE.length) * GOLDEN_ANGLE_DEG) % 360;
  return `hsl(${hue.toFixed(1)}, 70%, 38%)`;
}
