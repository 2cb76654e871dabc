//! What a run writes: snapshots, the XDMF index, probes, line profiles and the summary.

pub mod lines;
pub mod lock;
pub mod probes;
pub mod snapshot;
pub mod summary;
pub mod xdmf;
