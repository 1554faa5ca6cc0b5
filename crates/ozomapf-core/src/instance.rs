//! A MAPF instance: a grid, agents with a name, a start and a goal, and a title.

use crate::grid::{Cell, Grid};
use std::collections::BTreeMap;

/// One agent (robot).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Agent {
    pub name: String,
    pub start: Cell,
    pub goal: Cell,
}

/// A MAPF instance. Agents are kept in their input order, which is the order plans bind to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Instance {
    pub title: String,
    pub grid: Grid,
    pub agents: Vec<Agent>,
}

/// Why an instance is not well formed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum InstanceProblem {
    NoAgents,
    DuplicateName { name: String },
    OutsideMap { agent: String, what: &'static str, cell: Cell },
    OnBlocked { agent: String, what: &'static str, cell: Cell },
    SharedStart { a: String, b: String, cell: Cell },
    SharedGoal { a: String, b: String, cell: Cell },
}

impl std::fmt::Display for InstanceProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            InstanceProblem::NoAgents => write!(f, "the instance has no agents"),
            InstanceProblem::DuplicateName { name } => write!(f, "two agents are named '{name}'"),
            InstanceProblem::OutsideMap { agent, what, cell } => {
                write!(f, "agent '{agent}' has its {what} {cell} outside the map")
            }
            InstanceProblem::OnBlocked { agent, what, cell } => {
                write!(f, "agent '{agent}' has its {what} {cell} on a blocked tile")
            }
            InstanceProblem::SharedStart { a, b, cell } => {
                write!(f, "agents '{a}' and '{b}' share the start {cell}")
            }
            InstanceProblem::SharedGoal { a, b, cell } => {
                write!(f, "agents '{a}' and '{b}' share the goal {cell}")
            }
        }
    }
}

impl Instance {
    /// Checks that the instance is well formed: at least one agent, unique names, starts and
    /// goals on free tiles inside the map, no two agents with one start or one goal. Returns the
    /// first problem and the index of the agent concerned.
    pub fn check(&self) -> Result<(), (usize, InstanceProblem)> {
        if self.agents.is_empty() {
            return Err((0, InstanceProblem::NoAgents));
        }
        // Ordered maps: no hasher to seed (a solve of a few agents should not pay for one).
        let mut names: BTreeMap<&str, usize> = BTreeMap::new();
        let mut starts: BTreeMap<Cell, usize> = BTreeMap::new();
        let mut goals: BTreeMap<Cell, usize> = BTreeMap::new();
        for (i, a) in self.agents.iter().enumerate() {
            if names.insert(&a.name, i).is_some() {
                return Err((i, InstanceProblem::DuplicateName { name: a.name.clone() }));
            }
            for (what, cell) in [("start", a.start), ("goal", a.goal)] {
                if !self.grid.contains(cell) {
                    return Err((i, InstanceProblem::OutsideMap { agent: a.name.clone(), what, cell }));
                }
                if !self.grid.is_free(cell) {
                    return Err((i, InstanceProblem::OnBlocked { agent: a.name.clone(), what, cell }));
                }
            }
            if let Some(j) = starts.insert(a.start, i) {
                let (a, b) = (self.agents[j].name.clone(), a.name.clone());
                return Err((i, InstanceProblem::SharedStart { a, b, cell: self.agents[i].start }));
            }
            if let Some(j) = goals.insert(a.goal, i) {
                let (a, b) = (self.agents[j].name.clone(), a.name.clone());
                return Err((i, InstanceProblem::SharedGoal { a, b, cell: self.agents[i].goal }));
            }
        }
        Ok(())
    }

    /// Index of the agent with this name.
    pub fn agent_index(&self, name: &str) -> Option<usize> {
        self.agents.iter().position(|a| a.name == name)
    }

    /// Default agent name for the agent at 0-based index `i`: `a1`, `a2`, ...
    pub fn default_agent_name(i: usize) -> String {
        format!("a{}", i + 1)
    }

    /// Sum of each agent's shortest-path length alone: a lower bound on the sum of costs.
    /// Errs with the index of the first agent that cannot reach its goal at all.
    pub fn sum_of_individual_costs(&self) -> Result<u64, usize> {
        let mut total = 0u64;
        for (i, a) in self.agents.iter().enumerate() {
            let (Some(s), Some(g)) = (self.grid.vertex(a.start), self.grid.vertex(a.goal)) else {
                return Err(i);
            };
            let d = self.grid.bfs_distances(g)[s as usize];
            if d == u32::MAX {
                return Err(i);
            }
            total += d as u64;
        }
        Ok(total)
    }
}
