//! The stages as the pipeline runs them: each turns a case section and upstream files into its
//! results.

pub mod dem;
pub mod flow;
pub mod fpt;
pub mod pbe;
pub mod track;
