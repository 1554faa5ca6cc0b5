//! The SAT solver behind the encoding (batsat, a MiniSat in Rust) with a deadline and a count of
//! what the formula holds, for the memory budget.

use batsat::{lbool, Callbacks, Lit, SolverInterface, SolverOpts};
use std::cell::Cell;
use std::time::Instant;

/// Stops the SAT search at the deadline (checked every 64 calls of the solver's `stop`).
pub struct Deadline {
    at: Option<Instant>,
    calls: Cell<u32>,
    hit: Cell<bool>,
}

impl Callbacks for Deadline {
    fn stop(&self) -> bool {
        let Some(at) = self.at else { return false };
        let c = self.calls.get().wrapping_add(1);
        self.calls.set(c);
        if c.is_multiple_of(64) && Instant::now() >= at {
            self.hit.set(true);
        }
        self.hit.get()
    }
}

/// A formula being built straight into the solver.
pub struct Cnf {
    pub solver: batsat::Solver<Deadline>,
    /// Literals added so far (the memory estimate counts them).
    pub literals: u64,
    pub clauses: u64,
}

/// Bytes the solver holds per literal of an input clause and per variable, as estimated for the
/// memory budget (clause storage with its header and two watches, learnt clauses of about the
/// same size again; per variable its assignment, activity, reason, level, heap slot and watch
/// lists).
pub const BYTES_PER_LITERAL: u64 = 16;
pub const BYTES_PER_VARIABLE: u64 = 96;

impl Cnf {
    pub fn new(deadline: Option<Instant>) -> Cnf {
        let cb = Deadline { at: deadline, calls: Cell::new(0), hit: Cell::new(false) };
        // Geometric restarts (x1.5) rather than Luby's: on the dense family's hardest instances
        // the cores came faster in each of five side-by-side runs (docs/solvers.md).
        let opts = SolverOpts { luby_restart: false, restart_inc: 1.5, ..SolverOpts::default() };
        Cnf { solver: batsat::Solver::new(opts, cb), literals: 0, clauses: 0 }
    }

    pub fn new_lit(&mut self) -> Lit {
        Lit::new(self.solver.new_var_default(), true)
    }

    pub fn clause(&mut self, lits: &[Lit]) {
        self.literals += lits.len() as u64;
        self.clauses += 1;
        let mut c = lits.to_vec();
        self.solver.add_clause_reuse(&mut c);
    }

    /// The estimated bytes of the formula and the solver's state.
    pub fn bytes(&self) -> u64 {
        self.literals * BYTES_PER_LITERAL + self.solver.num_vars() as u64 * BYTES_PER_VARIABLE
    }

    /// While building: stops when the memory estimate passes `byte_limit` or the deadline has
    /// passed.
    pub fn within(&self, byte_limit: u64) -> Result<(), super::encode::OverBudget> {
        if self.bytes() > byte_limit {
            return Err(super::encode::OverBudget::Memory);
        }
        if self.solver.cb().at.is_some_and(|at| Instant::now() >= at) {
            return Err(super::encode::OverBudget::Time);
        }
        Ok(())
    }

    /// Solves under `assumptions`: `Some(true)` satisfiable, `Some(false)` not, `None` stopped
    /// at the deadline.
    pub fn solve(&mut self, assumptions: &[Lit]) -> Option<bool> {
        let r = self.solver.solve_limited(assumptions);
        if r == lbool::TRUE {
            Some(true)
        } else if r == lbool::FALSE {
            Some(false)
        } else {
            None
        }
    }

    pub fn value(&self, l: Lit) -> bool {
        self.solver.value_lit(l) == lbool::TRUE
    }

    pub fn conflicts(&self) -> u64 {
        self.solver.num_conflicts()
    }
}
