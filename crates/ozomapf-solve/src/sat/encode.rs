//! The MDD-SAT encoding (Surynek, Felner, Stern and Boyarski 2016, "Efficient SAT Approach to
//! Multi-Agent Path Finding Under the Sum of Costs Objective", ECAI) of "a plan of sum of costs at
//! most LB + Δ", LB the sum of the agents' distances, under either semantics.
//!
//! Every agent i with distance d_i gets the horizon H_i = d_i + Δ (no agent of a plan that cheap
//! costs more) and, at each time t ≤ T = max_i H_i, the vertices v of its time-expanded MDD:
//! dist(s_i, v) ≤ t and dist(v, g_i) ≤ H_i − t (only g_i from H_i on). A variable x(i, v, t) says
//! "agent i is at v at t". Clauses:
//!
//! - start: x(i, s_i, 0); moves: x(i, v, t) → ⋁ x(i, u, t + 1) over u = v and v's neighbours in
//!   the MDD; at most one vertex per agent and time (so each agent has exactly one path); implied
//!   by these but said outright, for propagation: at least one vertex per agent and time, and
//!   x(i, u, t + 1) → ⋁ x(i, v, t) over v = u and u's neighbours (every position is reached);
//! - vertex conflicts: at most one agent per (v, t), agents resting at their goal included (every
//!   agent is at its goal from H_i to T, and nobody moves after T);
//! - standard: a swap along an edge is forbidden: m(u→v, t) ← x(i, u, t) ∧ x(i, v, t + 1) for
//!   every agent, and ¬m(u→v, t) ∨ ¬m(v→u, t);
//! - m2u: occupied(v, t) ← x(j, v, t) for every agent j, and x(i, u, t) ∧ x(i, v, t + 1) →
//!   ¬occupied(v, t) for u ≠ v (nobody enters a vertex occupied the step before: this also rules
//!   out following and rotations; an agent at u is not at v, so it does not block itself);
//! - cost: c(i, t) for d_i ≤ t < H_i, "agent i's cost is more than t": ¬x(i, g_i, t) → c(i, t)
//!   and c(i, t + 1) → c(i, t), so agent i's cost is at most d_i + #{t : c(i, t)}; and, for the
//!   bottom-up search, at most Δ of all the c's are true (a sequential counter, [`super::card`];
//!   the core-guided search, [`super::oll`], bounds the c's by assumptions instead).
//!
//! Soundness: the paths read off a model obey every conflict rule of the semantics (each rule is
//! a clause over the variables on the paths), so the plan is valid with sum of costs ≤ LB + Δ.
//! Completeness: a valid plan costing at most LB + Δ has every agent within its MDD (its cost is
//! at most d_i + Δ, its position at t at most t from the start and at most cost − t from the
//! goal), and setting its positions, moves, occupancies and costs satisfies every clause. So the
//! least satisfiable Δ gives an optimal plan.

use super::card::{at_most_one, counter};
use super::cnf::Cnf;
use batsat::Lit;
use ozomapf_core::{Semantics, VertexId};
use std::collections::HashMap;

/// What the encoding needs of an instance: the graph and each agent's distances.
pub struct Problem<'a> {
    pub neighbours: &'a [Vec<VertexId>],
    pub starts: &'a [VertexId],
    pub goals: &'a [VertexId],
    /// Per agent, the distance of every vertex from its start and to its goal (u32::MAX where
    /// unreachable).
    pub from_start: &'a [Vec<u32>],
    pub to_goal: &'a [Vec<u32>],
    pub semantics: Semantics,
}

/// The formula for the MDDs of one Δ (the largest bound it answers for), with the variables to
/// read the paths from; the bound itself is an assumption, so one formula answers every Δ up
/// to it.
pub struct Encoding {
    pub cnf: Cnf,
    /// Per agent and time, the MDD's vertices and their variables.
    layers: Vec<Vec<Vec<(VertexId, Lit)>>>,
    /// at_least[j]: at least j + 1 of the delays are true (j up to `delta_max`).
    at_least: Vec<Lit>,
    /// Per agent i, c(i, d_i + j) for j < Δ_max (the delays, in time order).
    delays: Vec<Vec<Lit>>,
    /// The Δ the MDDs were built for; any Δ up to it can be asked.
    pub delta_max: u32,
}

/// Why building stopped.
pub enum OverBudget {
    /// The memory estimate reached `byte_limit`.
    Memory,
    /// The deadline passed.
    Time,
}

impl OverBudget {
    /// The reason a solve stopped here reports, with the bound proven so far.
    pub fn reason(&self, lower_bound: u64) -> crate::outcome::NoPlanReason {
        match self {
            OverBudget::Memory => crate::outcome::NoPlanReason::MemoryLimit { lower_bound },
            OverBudget::Time => crate::outcome::NoPlanReason::TimeLimit { lower_bound },
        }
    }
}

impl Problem<'_> {
    fn distance(&self, i: usize) -> u32 {
        self.from_start[i][self.goals[i] as usize]
    }

    /// The vertices of agent i's MDD at time t with horizon h.
    fn layer(&self, i: usize, t: u32, h: u32) -> Vec<VertexId> {
        if t >= h {
            return vec![self.goals[i]];
        }
        (0..self.neighbours.len() as VertexId)
            .filter(|&v| {
                let (a, b) = (self.from_start[i][v as usize], self.to_goal[i][v as usize]);
                a <= t && b <= h - t
            })
            .collect()
    }

    /// Builds the formula for `delta` into a fresh solver (deadline `cnf`'s), or stops when the
    /// memory estimate passes `byte_limit`. With `global`, the counter over all delays for
    /// [`Encoding::solve`]; without, the delays alone (the core-guided search, [`super::oll`]).
    pub fn encode(&self, delta: u32, mut cnf: Cnf, byte_limit: u64, global: bool) -> Result<Encoding, OverBudget> {
        let k = self.starts.len();
        let horizon: Vec<u32> = (0..k).map(|i| self.distance(i) + delta).collect();
        let t_max = horizon.iter().copied().max().unwrap_or(0);
        let mut layers: Vec<Vec<Vec<(VertexId, Lit)>>> = Vec::with_capacity(k);
        for (i, &h) in horizon.iter().enumerate() {
            let mut agent = Vec::with_capacity(t_max as usize + 1);
            for t in 0..=t_max {
                let layer: Vec<(VertexId, Lit)> = self.layer(i, t, h).into_iter().map(|v| (v, cnf.new_lit())).collect();
                agent.push(layer);
            }
            layers.push(agent);
        }
        let lookup = |layer: &[(VertexId, Lit)], v: VertexId| -> Option<Lit> {
            layer.binary_search_by_key(&v, |e| e.0).ok().map(|j| layer[j].1)
        };
        let mut costs: Vec<Lit> = Vec::new();
        let mut delays: Vec<Vec<Lit>> = Vec::with_capacity(k);
        for (i, agent) in layers.iter().enumerate() {
            cnf.clause(&[agent[0][0].1]);
            for t in 0..=t_max as usize {
                let here = &agent[t];
                let xs: Vec<Lit> = here.iter().map(|e| e.1).collect();
                at_most_one(&mut cnf, &xs);
                if t < t_max as usize {
                    let next = &agent[t + 1];
                    for &(v, x) in here {
                        let mut c = vec![!x];
                        c.extend(lookup(next, v));
                        c.extend(self.neighbours[v as usize].iter().filter_map(|&u| lookup(next, u)));
                        cnf.clause(&c);
                    }
                    // Implied, said outright for propagation: every vertex at t + 1 is reached from
                    // itself or a neighbour at t, and each time has a vertex.
                    for &(u, y) in next {
                        let mut c = vec![!y];
                        c.extend(lookup(here, u));
                        c.extend(self.neighbours[u as usize].iter().filter_map(|&v| lookup(here, v)));
                        cnf.clause(&c);
                    }
                    cnf.clause(&xs);
                }
            }
            // Cost: c(i, t) for d_i <= t < H_i, falling in t.
            let g = self.goals[i];
            let mut later: Option<Lit> = None;
            let mut mine = Vec::new();
            for t in (self.distance(i)..horizon[i]).rev() {
                let c = cnf.new_lit();
                let at_goal = lookup(&agent[t as usize], g).expect("the goal is in the MDD from d_i on");
                cnf.clause(&[at_goal, c]);
                if let Some(l) = later {
                    cnf.clause(&[!l, c]);
                }
                later = Some(c);
                costs.push(c);
                mine.push(c);
            }
            mine.reverse();
            delays.push(mine);
            cnf.within(byte_limit)?;
        }
        // "At least j + 1 delays" for j <= Δ; the bound is assumed per query.
        let at_least = if global { counter(&mut cnf, &costs, delta as usize + 1) } else { Vec::new() };
        // Per (v, t): the agents that may be there.
        for t in 0..=t_max as usize {
            let mut at: HashMap<VertexId, Vec<Lit>> = HashMap::new();
            for agent in &layers {
                for &(v, x) in &agent[t] {
                    at.entry(v).or_default().push(x);
                }
            }
            let mut vertices: Vec<VertexId> = at.keys().copied().collect();
            vertices.sort_unstable();
            for v in &vertices {
                at_most_one(&mut cnf, &at[v]);
            }
            if t == t_max as usize {
                break;
            }
            match self.semantics {
                Semantics::Standard => self.no_swaps(&mut cnf, &layers, t, &lookup),
                Semantics::M2u => self.enter_free(&mut cnf, &layers, t, &at, &lookup),
            }
            cnf.within(byte_limit)?;
        }
        Ok(Encoding { cnf, layers, at_least, delays, delta_max: delta })
    }

    /// Standard semantics: no two agents swap along an edge between t and t + 1.
    fn no_swaps(
        &self,
        cnf: &mut Cnf,
        layers: &[Vec<Vec<(VertexId, Lit)>>],
        t: usize,
        lookup: &impl Fn(&[(VertexId, Lit)], VertexId) -> Option<Lit>,
    ) {
        let mut moves: HashMap<(VertexId, VertexId), Lit> = HashMap::new();
        for agent in layers {
            for &(u, x) in &agent[t] {
                for &v in &self.neighbours[u as usize] {
                    if let Some(y) = lookup(&agent[t + 1], v) {
                        let m = *moves.entry((u, v)).or_insert_with(|| cnf.new_lit());
                        cnf.clause(&[!x, !y, m]);
                    }
                }
            }
        }
        let mut pairs: Vec<(VertexId, VertexId)> = moves.keys().copied().filter(|&(u, v)| u < v).collect();
        pairs.sort_unstable();
        for (u, v) in pairs {
            if let Some(&back) = moves.get(&(v, u)) {
                cnf.clause(&[!moves[&(u, v)], !back]);
            }
        }
    }

    /// m2u: nobody enters at t + 1 a vertex that an agent occupies at t.
    fn enter_free(
        &self,
        cnf: &mut Cnf,
        layers: &[Vec<Vec<(VertexId, Lit)>>],
        t: usize,
        at: &HashMap<VertexId, Vec<Lit>>,
        lookup: &impl Fn(&[(VertexId, Lit)], VertexId) -> Option<Lit>,
    ) {
        let mut occupied: HashMap<VertexId, Lit> = HashMap::new();
        let mut vertices: Vec<VertexId> = at.keys().copied().collect();
        vertices.sort_unstable();
        for v in vertices {
            let o = cnf.new_lit();
            for &x in &at[&v] {
                cnf.clause(&[!x, o]);
            }
            occupied.insert(v, o);
        }
        for agent in layers {
            for &(u, x) in &agent[t] {
                for &v in &self.neighbours[u as usize] {
                    if let (Some(y), Some(&o)) = (lookup(&agent[t + 1], v), occupied.get(&v)) {
                        cnf.clause(&[!x, !y, !o]);
                    }
                }
            }
        }
    }
}

impl Encoding {
    /// Whether a plan of sum of costs at most LB + `delta` exists (`delta` ≤ `delta_max`);
    /// `None` at the deadline. Learnt clauses carry over from one query to the next.
    pub fn solve(&mut self, delta: u32) -> Option<bool> {
        debug_assert!(delta <= self.delta_max);
        let mut assume: Vec<Lit> = self.at_least.get(delta as usize).map(|&r| !r).into_iter().collect();
        // Implied by the bound, but said outright (it propagates at once): no agent is delayed
        // more than Δ, i.e. each is at its goal from d_i + Δ on.
        assume.extend(self.delays.iter().filter_map(|d| d.get(delta as usize)).map(|&c| !c));
        self.cnf.solve(&assume)
    }

    /// The agents' paths in a model (one vertex per time), each ending at its last arrival.
    pub fn paths(&self) -> Vec<Vec<VertexId>> {
        self.layers
            .iter()
            .map(|agent| {
                let mut p: Vec<VertexId> = agent
                    .iter()
                    .map(|layer| layer.iter().find(|e| self.cnf.value(e.1)).expect("one vertex per time").0)
                    .collect();
                while p.len() > 1 && p[p.len() - 1] == p[p.len() - 2] {
                    p.pop();
                }
                p
            })
            .collect()
    }

    /// Per agent, its delay variables c(i, d_i + j), j = 0, 1, .. (each implies the one before).
    pub fn delays(&self) -> &[Vec<Lit>] {
        &self.delays
    }

    pub fn variables(&self) -> u64 {
        use batsat::SolverInterface;
        self.cnf.solver.num_vars() as u64
    }
}
