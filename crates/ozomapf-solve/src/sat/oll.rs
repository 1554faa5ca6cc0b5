//! Core-guided lower bounding (OLL: Andres, Kaufmann, Matheis and Schaub 2012; as in RC2, Ignatiev,
//! Morgado and Marques-Silva 2019) over the MDD-SAT formula of one horizon: minimise the sum of
//! the agents' delays without a global cardinality constraint.
//!
//! The objective is a sum of unary terms, each with outputs "value > b" falling in b: first the
//! agents' delays (the delay variables c(i, d_i + b) of [`super::encode`]), then one totalizer
//! per core (rustsat's, over the outputs the core named). Every term is assumed at its bound
//! (output b false). An unsatisfiable answer names a core, a set of terms of which at least one
//! exceeds its bound: the lower bound rises by one, every term of the core moves to its next
//! output, and a core of two or more terms adds a totalizer over their outputs, assumed at most
//! one (the OLL reformulation Σ s = 1 + Σ_{k ≥ 2} [Σ s ≥ k], valid under the core). A core that
//! names few agents is cheap to find, unlike the refutation of a global bound, and disjoint cores
//! raise the bound one each. A satisfiable answer meets the lower bound: optimal within the
//! formula's horizon.

use super::cnf::Cnf;
use super::encode::Encoding;
use super::glue::{sync_vars, to_batsat, to_rustsat, var_manager, Collector};
use batsat::{Lit, SolverInterface};
use rustsat::encodings::card::{BoundUpper, BoundUpperIncremental, Totalizer};
use std::collections::HashMap;

/// One unary term of the objective.
enum Term {
    /// An agent's delays, c(i, d_i + b) for b = 0, 1, ..
    Delay(Vec<Lit>),
    /// A totalizer over the outputs of a core's terms.
    Sum(Totalizer),
}

/// What the search ended with.
pub enum Answer {
    /// A model of delay sum `lower_bound` (the optimum within the horizon).
    Optimal,
    /// No plan within the horizon at all.
    Unsat,
    /// The lower bound passed the cap: every plan within the horizon costs more than it.
    Capped,
    /// Stopped at the deadline (or a call budget); the bound proven so far is kept.
    Stopped,
}

/// The search's state: the terms with their bounds and the lower bound on the delay sum.
pub struct Oll {
    terms: Vec<(Term, usize)>,
    /// Every plan within the horizon has at least this delay sum.
    pub lower_bound: u64,
    /// SAT calls made.
    pub calls: u64,
    /// The delay sum of a plan known to exist (hardening: each agent's delay capped by its bound plus the gap).
    pub upper_bound: Option<u64>,
}

/// Re-solves a core this many times on its own assumptions, keeping the smaller core (trimming).
const TRIM_ROUNDS: usize = 3;

impl Oll {
    pub fn new(enc: &Encoding) -> Oll {
        let terms = enc.delays().iter().map(|d| (Term::Delay(d.clone()), 0)).collect();
        Oll { terms, lower_bound: 0, calls: 0, upper_bound: None }
    }

    /// With an upper bound on the delay sum: no agent's delay may rise more above its bound
    /// than the gap between the bounds (each unit above it adds one to the reformulated
    /// objective), a hard clause kept by every plan within the upper bound.
    fn harden(&mut self, cnf: &mut Cnf) {
        let Some(ub) = self.upper_bound else { return };
        let gap = ub.saturating_sub(self.lower_bound) as usize;
        for (term, b) in &self.terms {
            if let Term::Delay(d) = term {
                if let Some(&c) = d.get(b + gap) {
                    cnf.clause(&[!c]);
                }
            }
        }
    }

    /// The assumption of term `t` at bound `b` (none: the term cannot exceed it).
    fn assumption(cnf: &mut Cnf, term: &mut Term, b: usize) -> Option<Lit> {
        match term {
            Term::Delay(d) => d.get(b).map(|&c| !c),
            Term::Sum(tot) => {
                let mut vm = var_manager(cnf);
                tot.encode_ub_change(b..=b, &mut Collector(cnf), &mut vm).expect("no memory limit in the collector");
                sync_vars(cnf, &vm);
                let lits = tot.enforce_ub(b).expect("encoded just now");
                debug_assert!(lits.len() <= 1, "a totalizer bounds by its one output");
                lits.first().map(|&l| to_batsat(l))
            }
        }
    }

    /// Runs until the optimum within the horizon, the deadline, `max_calls` SAT calls, or the
    /// lower bound passing `cap` ([`Answer::Capped`]).
    pub fn run(&mut self, cnf: &mut Cnf, max_calls: Option<u64>, cap: u64) -> Answer {
        loop {
            if max_calls.is_some_and(|n| self.calls >= n) {
                return Answer::Stopped;
            }
            if self.lower_bound > cap {
                return Answer::Capped;
            }
            let mut assume = Vec::new();
            let mut owner: HashMap<Lit, usize> = HashMap::new();
            for (t, (term, b)) in self.terms.iter_mut().enumerate() {
                if let Some(a) = Self::assumption(cnf, term, *b) {
                    assume.push(a);
                    owner.insert(a, t);
                }
            }
            self.calls += 1;
            match cnf.solve(&assume) {
                None => return Answer::Stopped,
                Some(true) => return Answer::Optimal,
                Some(false) => {}
            }
            let mut core = core_of(cnf, &owner);
            for _ in 0..TRIM_ROUNDS {
                if core.len() <= 1 {
                    break;
                }
                let lits: Vec<Lit> = core.iter().map(|&t| assume_of(&owner, t)).collect();
                self.calls += 1;
                match cnf.solve(&lits) {
                    Some(false) => {
                        let smaller = core_of(cnf, &owner);
                        if smaller.len() >= core.len() {
                            core = smaller;
                            break;
                        }
                        core = smaller;
                    }
                    None => return Answer::Stopped,
                    Some(true) => unreachable!("a subset of an unsatisfiable core's assumptions stays unsatisfiable"),
                }
            }
            if core.is_empty() {
                return Answer::Unsat;
            }
            self.lower_bound += 1;
            let outputs: Vec<rustsat::types::Lit> = core.iter().map(|&t| to_rustsat(!assume_of(&owner, t))).collect();
            for &t in &core {
                self.terms[t].1 += 1;
            }
            if outputs.len() > 1 {
                self.terms.push((Term::Sum(Totalizer::from(outputs)), 1));
            }
            self.harden(cnf);
        }
    }
}

fn assume_of(owner: &HashMap<Lit, usize>, t: usize) -> Lit {
    *owner.iter().find(|e| *e.1 == t).expect("every core term has its assumption").0
}

/// The terms whose assumptions the solver's final conflict names, in order.
fn core_of(cnf: &Cnf, owner: &HashMap<Lit, usize>) -> Vec<usize> {
    let mut core: Vec<usize> =
        cnf.solver.unsat_core().iter().filter_map(|l| owner.get(l).or_else(|| owner.get(&!*l)).copied()).collect();
    core.sort_unstable();
    core.dedup();
    core
}
