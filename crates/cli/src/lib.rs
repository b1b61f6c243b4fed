//! dispmix's wiring: case files, the HDF5 store, the stages as the pipeline runs them, figures,
//! benchmarks and the `dispmix` command line. The physics lives in the `flow`, `track`, `sd` and
//! `pbe` crates, which know nothing of files; this crate is the only one that does.

pub mod bench;
pub mod cache;
pub mod case;
pub mod commands;
pub mod error;
pub mod figures;
pub mod pipeline;
pub mod report;
pub mod stages;
pub mod store;

pub use commands::main_with_args;
pub use error::{ExitStatus, InputError};
pub use pipeline::{run_study, Verbosity};
