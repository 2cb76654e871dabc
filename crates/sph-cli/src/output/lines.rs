//! `lines/<name>.csv`: the line probes' profiles, one block of rows per
//! output time (columns `t, s, x, y, u, v, p`).

use crate::case::Probe;
use crate::output::probes::{keep_rows_up_to, write_row};
use anyhow::{Context, Result};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

const HEADER: &str = "t,s,x,y,u,v,p";

/// The open files of a run's line probes, in the case's order.
pub struct LineFiles(Vec<BufWriter<File>>);

fn paths(dir: &Path, probes: &[Probe]) -> Vec<PathBuf> {
    probes
        .iter()
        .filter_map(|p| match p {
            Probe::Line(l) => Some(dir.join("lines").join(format!("{}.csv", l.name))),
            _ => None,
        })
        .collect()
}

impl LineFiles {
    /// New, empty files (header only) for a fresh run.
    pub fn create(dir: &Path, probes: &[Probe]) -> Result<Self> {
        let paths = paths(dir, probes);
        if !paths.is_empty() {
            std::fs::create_dir_all(dir.join("lines"))?;
        }
        let mut files = Vec::with_capacity(paths.len());
        for path in paths {
            let mut f = BufWriter::new(
                File::create(&path).with_context(|| format!("creating {}", path.display()))?,
            );
            writeln!(f, "{HEADER}")?;
            files.push(f);
        }
        Ok(Self(files))
    }

    /// The files of a run resumed at time `t`: rows written after `t` (by
    /// the interrupted run, past its last snapshot) are dropped.
    pub fn resume(dir: &Path, probes: &[Probe], t: f64) -> Result<Self> {
        let paths = paths(dir, probes);
        if !paths.is_empty() {
            std::fs::create_dir_all(dir.join("lines"))?;
        }
        let mut files = Vec::with_capacity(paths.len());
        for path in paths {
            if path.is_file() {
                keep_rows_up_to(&path, t)?;
            } else {
                std::fs::write(&path, format!("{HEADER}\n"))?;
            }
            let f = std::fs::OpenOptions::new().append(true).open(&path)?;
            files.push(BufWriter::new(f));
        }
        Ok(Self(files))
    }

    /// Appends one output time's profiles.
    pub fn write(&mut self, lines: &[Vec<[f64; 7]>]) -> Result<()> {
        for (file, rows) in self.0.iter_mut().zip(lines) {
            for row in rows {
                write_row(file, row)?;
            }
            file.flush()?;
        }
        Ok(())
    }
}
