//! # sph-waves
//!
//! The numerical wave flume: a piston wave maker driven by the Biésel
//! transfer function, the Yoon–Choi sponge layer (paper Eq. 19–21), wave
//! gauges and the Goda–Suzuki reflection analysis.
//!
//! It stands on [`sph_bodies`]: the paddle is a prescribed-motion body.
//!
//! | piece | where |
//! |---|---|
//! | dispersion relation (Newton) | [`dispersion::wavenumber`], [`dispersion::LinearWave`] |
//! | Biésel piston transfer function | [`dispersion::piston_height_over_stroke`] |
//! | piston paddle with a smooth ramp | [`paddle::PistonPaddle`] |
//! | Goda–Suzuki two-gauge analysis | [`reflection::goda_suzuki`], [`reflection::harmonic_fit`] |
//! | sponge layer, Eq. 19–21 | [`sponge::SpongeLayer`] |
//! | Stokes drift flux, generation set-down | [`mean_flow::stokes_volume_flux`], [`mean_flow::generation_set_down`] |
//! | free-surface gauge | [`gauge::surface_height`] |
//! | walls, bodies and sponges as one coupling | [`flume::Flume`] |

pub mod dispersion;
pub mod flume;
pub mod gauge;
pub mod mean_flow;
pub mod paddle;
pub mod reflection;
pub mod sponge;

pub use sph_bodies as bodies;
