// What to do when the map does not fit the screen (docs/display.md, "When the map does not fit"):
// turn it by 90 degrees, or shrink the profile with `--scale F`, but only to a scale that still
// works: a robot still fits on a tile (a tile at least the robot's diameter, 2 x robot.radius_mm)
// and the scaled profile is valid (bars no wider than a tile, the line narrower than one, the
// sensor lead at most half a tile; what `Profile::check` in crates/ozomapf-show asks of the sizes
// that do not scale with the tile). Below that scale the map needs several screens, which
// ozomapf cannot do yet (arenas across screens are issue 17).

// A shown profile that `--scale F` made is named "<name> x<F>" (cli/display.py).
const SCALED_NAME = / x([0-9.]+(?:e[+-]?[0-9]+)?)$/;

// The factor the show's profile already carries relative to the one `--scale` applies to.
export function appliedScale(profile) {
  const m = SCALED_NAME.exec(profile?.name ?? "");
  const f = m ? Number(m[1]) : 1;
  return Number.isFinite(f) && f > 0 ? f : 1;
}

// The smallest tile (mm) a profile works with, and why.
export function smallestTile(profile, tileMm) {
  const robotMm = 2 * (profile?.robot?.radius_mm ?? 15);
  const needs = [
    { mm: robotMm, why: `a robot (${robotMm.toFixed(0)} mm) fits on a tile` },
    { mm: profile?.bars?.width_mm ?? 0, why: "the bars are no wider than a tile" },
    { mm: (profile?.display?.line_mm ?? 0) * 1.001, why: "the line is narrower than a tile" },
    { mm: 2 * (profile?.path?.stop_lead_mm ?? 0), why: "the sensor lead is at most half a tile" },
  ];
  const worst = needs.reduce((a, b) => (b.mm > a.mm ? b : a));
  return { tileMm: Math.min(worst.mm, tileMm), robotMm, why: worst.why };
}

const floor2 = (x) => Math.floor(x * 100 + 1e-9) / 100;
const ceil2 = (x) => Math.ceil(x * 100 - 1e-9) / 100;

// The advice for a layout (view.js) of the show: {kind: "fits"}, {kind: "rotate"},
// {kind: "scale", scale, rotate, tileMm} with `scale` the --scale value to give, or
// {kind: "screens", minScale, tileMm, widthMm, heightMm, screens: [nx, ny], robotMm}.
export function fitAdvice(show, lay, rotated) {
  if (lay.fits) return { kind: "fits" };
  const otherFits = rotated ? lay.fitStraight >= 1 - 1e-9 : lay.fitRotated >= 1 - 1e-9;
  if (otherFits) return { kind: "rotate" };
  const tile = show.display.tile_mm;
  const prior = appliedScale(show.profile);
  const smallest = smallestTile(show.profile, tile);
  // In factors of the profile --scale applies to (the show's tile is prior x its tile).
  const minScale = ceil2((prior * smallest.tileMm) / tile);
  // Whether the better way round is not the current one.
  const rotate = (lay.fitRotated > lay.fitStraight) !== Boolean(rotated);
  const best = Math.max(lay.fitStraight, lay.fitRotated);
  const scale = floor2(prior * best);
  if (scale >= minScale && scale > 0) {
    return { kind: "scale", scale, rotate, tileMm: (tile * scale) / prior };
  }
  const k = minScale / prior;
  const widthMm = show.display.width_mm * k;
  const heightMm = show.display.height_mm * k;
  const screenW = lay.cssWidth / lay.pxPerMm;
  const screenH = lay.cssHeight / lay.pxPerMm;
  const straight = [Math.ceil(widthMm / screenW - 1e-9), Math.ceil(heightMm / screenH - 1e-9)];
  const turned = [Math.ceil(heightMm / screenW - 1e-9), Math.ceil(widthMm / screenH - 1e-9)];
  const screens = straight[0] * straight[1] <= turned[0] * turned[1] ? straight : turned;
  return {
    kind: "screens",
    minScale,
    tileMm: tile * k,
    widthMm,
    heightMm,
    screens,
    robotMm: smallest.robotMm,
    why: smallest.why,
  };
}
