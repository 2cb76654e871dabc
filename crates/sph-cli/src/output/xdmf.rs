//! The XDMF index that lets ParaView open the HDF5 snapshots as a time series.

use anyhow::{Context, Result};
use std::fmt::Write as _;
use std::path::Path;

/// One snapshot as the index needs it.
#[derive(Debug, Clone)]
pub struct Entry {
    /// Simulated time.
    pub time: f64,
    /// File name inside `snapshots/`.
    pub file: String,
    /// Number of particles.
    pub count: usize,
}

/// Writes `snapshots.xdmf` (XDMF 3, a temporal collection of polyvertex
/// grids with XY geometry) next to `snapshots/`, atomically.
pub fn write_xdmf(run_dir: &Path, entries: &[Entry]) -> Result<()> {
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n");
    x.push_str(
        "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
    );
    for e in entries {
        let (n, f) = (e.count, &e.file);
        let item = |path: &str, dims: &str, ty: &str, prec: u8| {
            format!(
                "<DataItem Dimensions=\"{dims}\" NumberType=\"{ty}\" Precision=\"{prec}\" Format=\"HDF\">snapshots/{f}:/particles/{path}</DataItem>"
            )
        };
        let _ = writeln!(x, "      <Grid Name=\"t={}\" GridType=\"Uniform\">", e.time);
        let _ = writeln!(x, "        <Time Value=\"{}\"/>", e.time);
        // One vertex a particle, with its connectivity as a data item
        // (meshio reads the topology only from one).
        let _ = writeln!(
            x,
            "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{n}\" NodesPerElement=\"1\">{}</Topology>",
            item("vertex", &format!("{n} 1"), "UInt", 4)
        );
        let _ = writeln!(
            x,
            "        <Geometry GeometryType=\"XY\">{}</Geometry>",
            item("position", &format!("{n} 2"), "Float", 8)
        );
        for (name, ty, prec) in [
            ("density", "Float", 8),
            ("pressure", "Float", 8),
            ("mass", "Float", 8),
            ("id", "UInt", 4),
            ("kind", "UChar", 1),
            ("body", "Int", 4),
        ] {
            let _ = writeln!(
                x,
                "        <Attribute Name=\"{name}\" AttributeType=\"Scalar\" Center=\"Node\">{}</Attribute>",
                item(name, &n.to_string(), ty, prec)
            );
        }
        // The positions again as data, for readers of a time series that
        // take the geometry from its first grid only (meshio).
        for name in ["velocity", "position"] {
            let _ = writeln!(
                x,
                "        <Attribute Name=\"{name}\" AttributeType=\"Vector\" Center=\"Node\">{}</Attribute>",
                item(name, &format!("{n} 2"), "Float", 8)
            );
        }
        x.push_str("      </Grid>\n");
    }
    x.push_str("    </Grid>\n  </Domain>\n</Xdmf>\n");
    let path = run_dir.join("snapshots.xdmf");
    let tmp = run_dir.join("snapshots.xdmf.tmp");
    std::fs::write(&tmp, x).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, &path).with_context(|| format!("renaming to {}", path.display()))?;
    Ok(())
}
