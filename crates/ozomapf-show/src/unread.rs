//! Stretches of a path where the robot reads no speed: the reflex program re-reads its line's
//! colour (and so its speed) at every bar, so between two bars it drives at the speed it read
//! last. A robot must read at least once every [`READ_DISTANCE_TILES`] tiles of travel, or a
//! small error in its speed (a curve it takes slower, a slip) grows unchecked: the compiler warns
//! where a path has a longer stretch from its start to its goal without a bar
//! (`show.unread_stretches`), as it warns of tight U-turns. With the default bars (three a tile,
//! on the arcs of runs of turns too) the longest stretch is 58 mm (1.1 tiles), across a single
//! turn between two straight tiles.

use crate::segment::Bar;
use serde::{Deserialize, Serialize};

/// The longest stretch without a bar the compiler accepts, in tiles of travel (arc length).
pub const READ_DISTANCE_TILES: f64 = 1.25;

/// A stretch of an agent's path, from its start or a bar to the next bar or its goal, longer
/// than [`READ_DISTANCE_TILES`] tiles (65 mm with 52 mm tiles).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UnreadStretch {
    pub agent: String,
    /// Arc lengths of the stretch (from the start centre, 0, or a bar, to a bar or the goal
    /// centre) and its length.
    pub from_s_mm: f64,
    pub to_s_mm: f64,
    pub length_mm: f64,
    pub message: String,
}

/// The unread stretches of one agent whose path runs from arc length 0 (its start centre) to
/// `goal_s_mm` (its goal centre) with these bars (in arc-length order).
pub fn check(agent: &str, bars: &[Bar], goal_s_mm: f64, tile_mm: f64) -> Vec<UnreadStretch> {
    let limit = READ_DISTANCE_TILES * tile_mm;
    let mut reads: Vec<f64> = vec![0.0];
    reads.extend(bars.iter().map(|b| b.s_mm).filter(|s| *s > 0.0 && *s < goal_s_mm));
    reads.push(goal_s_mm);
    reads
        .windows(2)
        .filter(|w| w[1] - w[0] > limit + 1e-9)
        .map(|w| {
            let length_mm = w[1] - w[0];
            UnreadStretch {
                agent: agent.to_string(),
                from_s_mm: w[0],
                to_s_mm: w[1],
                length_mm,
                message: format!(
                    "agent '{agent}' drives {length_mm:.0} mm ({:.1} tiles) from {:.0} mm to {:.0} mm along its path \
                     without a bar: it reads no speed there (more bars: bars.per_tile)",
                    length_mm / tile_mm,
                    w[0],
                    w[1]
                ),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bar(s_mm: f64) -> Bar {
        Bar { s_mm, at: [0.0, 0.0], angle_deg: 0.0, width_mm: 25.0, thickness_mm: 5.0 }
    }

    #[test]
    fn stretches_longer_than_a_tile_are_found() {
        assert!(check("a", &[bar(30.0), bar(90.0)], 104.0, 52.0).is_empty());
        let w = check("a", &[bar(30.0), bar(100.0)], 104.0, 52.0);
        assert_eq!(w.len(), 1);
        assert_eq!((w[0].from_s_mm, w[0].to_s_mm, w[0].length_mm), (30.0, 100.0, 70.0));
        assert!(w[0].message.contains("agent 'a' drives 70 mm"), "{}", w[0].message);
        // No bars at all: the whole way; bars outside the way (the lead-in) do not count.
        let w = check("b", &[bar(-10.0)], 156.0, 52.0);
        assert_eq!((w.len(), w[0].from_s_mm, w[0].to_s_mm), (1, 0.0, 156.0));
        // An agent that does not move has nothing to read.
        assert!(check("c", &[], 0.0, 52.0).is_empty());
    }
}
