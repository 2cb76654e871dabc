//! # sph-cli
//!
//! The wavesph command line. [`run`] is the whole program, so that tests can
//! drive it without spawning a process.

use anyhow::Result;
use clap::Parser;

pub use sph_waves as waves;

/// wavesph: a 2D WCSPH solver for waves hitting structures.
#[derive(Debug, Parser)]
#[command(name = "sph-cli", version = version_line())]
pub struct Cli {}

fn version_line() -> String {
    format!("{} (HDF5 {})", env!("CARGO_PKG_VERSION"), hdf5_version())
}

/// The version of the HDF5 C library wavesph is linked against.
pub fn hdf5_version() -> String {
    let (major, minor, release) = hdf5::library_version();
    format!("{major}.{minor}.{release}")
}

/// Runs the program with the given arguments (the first is the program name).
pub fn run<I, T>(args: I) -> Result<()>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let _cli = Cli::try_parse_from(args)?;
    Ok(())
}
