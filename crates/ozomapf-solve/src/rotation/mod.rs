//! Rotation-aware planning: agents have a heading, and each time step an agent moves one tile
//! forward, turns 90 degrees left or right on the spot, or waits (the model of the paper's
//! section 5, after Barták et al. 2018, where each action is one timed robot primitive).
//!
//! - [`solve_rotations`]: the one CBS of [`crate::cbs`] (ICBS, CG, target reasoning) over the
//!   (tile, heading) states of [`states`], optimal in sum-of-costs, for standard and
//!   move-to-unoccupied semantics ([`solve`]).
//! - [`brute_force::optimal_cost`]: an independent Dijkstra over joint (tile, heading) states,
//!   for tests. The two share no code.
//!
//! Costs are those of [`ozomapf_core::validate()`] (turns count like waits: an agent's cost is
//! the time it reaches its goal tile for the last time, in any heading); conflicts are on tiles
//! only, as the validator checks them. The goal has no heading. Headings follow
//! [`ozomapf_core::rotation`]: `Dir::Right` = +x, `Dir::Down` = +y.
//!
//! Start headings ([`StartHeadings`]): fixed for every agent, per agent, or free: the solver
//! picks each agent's best start heading (the robot is placed facing it, as the prototype's
//! placement arrows show).

pub mod brute_force;
pub mod solve;
pub mod states;

pub use solve::{solve_rotations, solve_rotations_with};

use ozomapf_core::{Dir, Instance};

/// How the agents face at t = 0.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum StartHeadings {
    /// Each agent starts in whichever heading gives the cheapest plan.
    #[default]
    Free,
    /// Every agent starts facing this way.
    All(Dir),
    /// Agent i starts facing entry i (as many entries as agents).
    PerAgent(Vec<Dir>),
}

impl StartHeadings {
    /// The start headings allowed for agent `i`: one, or all four when free. Empty when a
    /// per-agent list is too short.
    pub fn allowed(&self, i: usize) -> Vec<Dir> {
        match self {
            StartHeadings::Free => Dir::ALL.to_vec(),
            StartHeadings::All(d) => vec![*d],
            StartHeadings::PerAgent(v) => v.get(i).map(|d| vec![*d]).unwrap_or_default(),
        }
    }

    /// A problem with these start headings for this instance (a per-agent list of the wrong
    /// length).
    pub fn check(&self, instance: &Instance) -> Result<(), String> {
        match self {
            StartHeadings::PerAgent(v) if v.len() != instance.agents.len() => {
                Err(format!("{} start headings for {} agents", v.len(), instance.agents.len()))
            }
            _ => Ok(()),
        }
    }
}
