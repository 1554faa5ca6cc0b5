//! Plans the robots cannot be relied on to follow: two U-turns one time step apart (a robot goes
//! to a tile and back, then out again at once: its path reads A B A B). The digital twin found
//! that the robot can lose the line there (`crates/ozomapf-sim/tests/property.rs`, about one
//! random m2u plan in 2,000, with the noise off; docs/twin.md). The compiler warns of them
//! (`show.tight_uturns`), as it warns of robots that would touch (`show.clearance`). The solvers'
//! smoothing turns a step off and straight back into a wait where that is conflict-free, so their
//! own plans rarely have them.

use ozomapf_core::Cell;
use serde::{Deserialize, Serialize};

/// An agent whose path turns back at step `t` (on `tile`) and again at step `t + 1`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TightUturnWarning {
    pub agent: String,
    /// The step of the first U-turn, and when the plan reaches it.
    pub t: usize,
    pub t_s: f64,
    /// The tile of the first U-turn.
    pub tile: Cell,
    pub message: String,
}

/// The tight U-turns of every agent's path (cells per time step), ordered by time, then agent.
pub fn check<P: AsRef<[Cell]>>(names: &[&str], paths: &[P], step_s: f64) -> Vec<TightUturnWarning> {
    // A U-turn at step t: out of the tile at t - 1 into another and straight back.
    let uturn = |p: &[Cell], t: usize| t >= 1 && t + 1 < p.len() && p[t - 1] == p[t + 1] && p[t] != p[t - 1];
    let mut out = Vec::new();
    for (name, p) in names.iter().zip(paths) {
        let p = p.as_ref();
        for t in 1..p.len() {
            if uturn(p, t) && uturn(p, t + 1) {
                let message = format!(
                    "agent '{name}' turns back at {} (step {t}) and again at {} one step later: a robot can lose \
                     the line on two U-turns in a row (wait a step between them)",
                    p[t],
                    p[t + 1]
                );
                out.push(TightUturnWarning { agent: name.to_string(), t, t_s: t as f64 * step_s, tile: p[t], message });
            }
        }
    }
    out.sort_by(|a, b| a.t.cmp(&b.t).then_with(|| a.agent.cmp(&b.agent)));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(xs: &[i32]) -> Vec<Cell> {
        xs.iter().map(|&x| Cell::new(x, 0)).collect()
    }

    #[test]
    fn warns_of_two_uturns_in_a_row_only() {
        let paths = vec![
            path(&[0, 1, 0, 1, 1, 2]), // the twin's counterexample: U-turns at steps 1 and 2
            path(&[0, 1, 0, 0, 1, 2]), // a wait between the two U-turns
            path(&[0, 1, 2, 1, 0]),    // one U-turn
            path(&[3, 3, 4, 3, 4, 3]), // three in a row: warned at steps 2 and 3
        ];
        let w = check(&["a", "b", "c", "d"], &paths, 1.5);
        let got: Vec<(&str, usize)> = w.iter().map(|w| (w.agent.as_str(), w.t)).collect();
        assert_eq!(got, vec![("a", 1), ("d", 2), ("d", 3)]);
        assert_eq!((w[0].tile, w[0].t_s), (Cell::new(1, 0), 1.5));
        assert!(w[0].message.contains("agent 'a' turns back at"), "{}", w[0].message);
    }
}
