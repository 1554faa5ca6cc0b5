//! Glue between rustsat's encodings (its totalizer, for the core-guided search [`super::oll`])
//! and the batsat solver the formula lives in: rustsat variable i is batsat variable i, clauses
//! go straight into the solver, and the solver gets the variables an encoding used afterwards.

use super::cnf::Cnf;
use batsat::{SolverInterface, Var};
use rustsat::encodings::CollectClauses;
use rustsat::instances::BasicVarManager;
use rustsat::types::{Clause, Lit as RLit, Var as RVar};

/// The batsat literal of a rustsat literal (same variable index).
pub fn to_batsat(l: RLit) -> batsat::Lit {
    batsat::Lit::new(Var::unsafe_from_idx(l.var().idx32()), !l.is_neg())
}

/// The rustsat literal of a batsat literal.
pub fn to_rustsat(l: batsat::Lit) -> RLit {
    RLit::new(l.var().idx(), !l.sign())
}

/// A variable manager that continues after the solver's variables.
pub fn var_manager(cnf: &Cnf) -> BasicVarManager {
    BasicVarManager::from_next_free(RVar::new(cnf.solver.num_vars()))
}

/// Gives the solver every variable `vm` handed out (call after each encoding step).
pub fn sync_vars(cnf: &mut Cnf, vm: &BasicVarManager) {
    use rustsat::instances::ManageVars;
    while cnf.solver.num_vars() < vm.n_used() {
        cnf.new_lit();
    }
}

/// rustsat's clause collector writing into `Cnf` (creating the variables a clause names first).
pub struct Collector<'a>(pub &'a mut Cnf);

impl CollectClauses for Collector<'_> {
    fn n_clauses(&self) -> usize {
        self.0.clauses as usize
    }

    fn extend_clauses<T>(&mut self, cl_iter: T) -> Result<(), rustsat::OutOfMemory>
    where
        T: IntoIterator<Item = Clause>,
    {
        for cl in cl_iter {
            let lits: Vec<batsat::Lit> = cl.iter().map(|&l| to_batsat(l)).collect();
            if let Some(top) = lits.iter().map(|l| l.var().idx()).max() {
                while self.0.solver.num_vars() <= top {
                    self.0.new_lit();
                }
            }
            self.0.clause(&lits);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_keep_their_variable_and_sign() {
        let mut cnf = Cnf::new(None);
        for _ in 0..5 {
            let l = cnf.new_lit();
            assert_eq!(to_batsat(to_rustsat(l)), l);
            assert_eq!(to_batsat(to_rustsat(!l)), !l);
            assert_ne!(to_batsat(to_rustsat(l)), !l);
        }
    }
}
