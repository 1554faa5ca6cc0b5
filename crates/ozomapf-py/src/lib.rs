//! The Python module `ozomapf._core`: a thin binding of the Rust core. Each file converts
//! Python values to the core's, calls the core, and converts back; no algorithms live here.
//! The Python package `ozomapf` (python/ozomapf/) wraps it in the public API.

use pyo3::prelude::*;

/// The Rust side's allocator: mimalloc (Leijen, Zorn and de Moura 2019), whose per-thread free
/// lists make the many small allocations of a solve cheaper than the system allocator does
/// inside the Python process (measured: README, "Solver performance").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

pub mod closed_loop;
pub mod closed_loop_source;
pub mod controlled;
pub mod desync;
pub mod errors;
pub mod formats;
pub mod model;
pub mod program;
pub mod show;
pub mod sim;
pub mod solve;
pub mod validate;

pub use model::{PyAgent, PyInstance, PyPlan};

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", ozomapf_core::VERSION)?;
    m.add("DEFAULT_MEMORY_LIMIT_MIB", ozomapf_solve::DEFAULT_MEMORY_LIMIT_MIB)?;
    closed_loop::register(m)?;
    closed_loop_source::register(m)?;
    controlled::register(m)?;
    desync::register(m)?;
    errors::register(m)?;
    model::register(m)?;
    formats::register(m)?;
    program::register(m)?;
    show::register(m)?;
    sim::register(m)?;
    solve::register(m)?;
    validate::register(m)?;
    Ok(())
}
