//! Low-level heuristics: per agent, the true shortest distance from every state of the motion
//! model ([`StateGraph`]) to its goal vertex in any of the goal's states, ignoring other agents
//! (a perfect single-agent heuristic, computed once per agent by a backward BFS and reused by
//! every low-level search and MDD construction). On the plain grid a state is a vertex and this
//! is the BFS distance; with rotations it counts the turns too.

use crate::state_graph::StateGraph;
use ozomapf_core::VertexId;

/// Per-agent distance-to-goal tables.
#[derive(Clone, Debug)]
pub struct Heuristics {
    to_goal: Vec<Vec<u32>>,
}

impl Heuristics {
    pub fn new(graph: &StateGraph, goals: &[VertexId]) -> Heuristics {
        Heuristics { to_goal: goals.iter().map(|&g| graph.distances_to(g)).collect() }
    }

    /// Distances (steps) from every state to agent `agent`'s goal, `u32::MAX` where unreachable.
    pub fn table(&self, agent: usize) -> &[u32] {
        &self.to_goal[agent]
    }
}
