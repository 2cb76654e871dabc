//! What a run writes: snapshots, the XDMF index, probes and the summary.

pub mod probes;
pub mod snapshot;
pub mod summary;
pub mod xdmf;
