//! Errors of the boundary and body layer.

use thiserror::Error;

/// What can go wrong when walls and bodies are built.
#[derive(Debug, Error)]
pub enum BodyError {
    /// A shape cannot make boundary particles.
    #[error("body `{body}`: invalid shape: {reason}")]
    InvalidShape {
        /// The body's name.
        body: String,
        /// What is wrong.
        reason: String,
    },
    /// A body's mass or inertia is unusable.
    #[error("body `{body}`: {reason}")]
    InvalidBody {
        /// The body's name.
        body: String,
        /// What is wrong.
        reason: String,
    },
    /// A boundary setting is out of range.
    #[error("invalid boundary setting `{field}`: {reason}")]
    InvalidSetting {
        /// The setting.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
}
