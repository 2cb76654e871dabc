//! # sph-waves
//!
//! The numerical wave flume: a piston wave maker driven by the Biésel
//! transfer function, the Yoon–Choi sponge layer (paper Eq. 19–21), wave
//! gauges and the Goda–Suzuki reflection analysis.
//!
//! It stands on [`sph_bodies`]: the paddle is a prescribed-motion body.

pub use sph_bodies as bodies;
