//! How much memory a case will take, estimated from its geometry before
//! anything is allocated, against what the machine has free.

use crate::case::Case;

/// Bytes a particle takes in a run: above the 465–836 B that `sph-cli
/// check` measures on the bundled cases (docs/performance.md), so the
/// estimate errs high.
pub const BYTES_PER_PARTICLE: f64 = 1000.0;

/// The particle count the case will make: its fill area over `dx²`, and
/// each body's outline over the boundary spacing `dx/β`, times its rows.
pub fn estimated_particles(case: &Case) -> f64 {
    let dx = case.fluid.dx;
    let fluid: f64 = case
        .fill
        .iter()
        .map(|f| ((f.max.x - f.min.x) * (f.max.y - f.min.y)).max(0.0) / (dx * dx))
        .sum();
    let ds = dx / case.boundary.beta;
    let boundary: f64 = case
        .bodies
        .iter()
        .map(|b| {
            let (points, closed) = b.shape.outline();
            let mut length: f64 = points.windows(2).map(|w| (w[1] - w[0]).length()).sum();
            if closed && points.len() > 2 {
                length += (points[0] - points[points.len() - 1]).length();
            }
            length / ds * b.layers as f64
        })
        .sum();
    fluid + boundary
}

/// The memory the system can give without swapping (Linux `MemAvailable`),
/// bytes; `None` where it cannot be read.
pub fn available_bytes() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// An error when the case would need more memory than is available: its
/// estimate, and the flag that runs it anyway.
pub fn refuse_if_too_large(case: &Case, allow: bool) -> anyhow::Result<()> {
    let particles = estimated_particles(case);
    let needed = particles * BYTES_PER_PARTICLE;
    let Some(available) = available_bytes() else {
        return Ok(());
    };
    if needed > available && !allow {
        anyhow::bail!(
            "{} at dx = {} m would make about {:.3e} particles and need about {} of memory; \
             this machine has {} available. Use a larger dx, or --allow-large to try anyway",
            case.name,
            case.fluid.dx,
            particles,
            bytes(needed),
            bytes(available)
        );
    }
    Ok(())
}

/// `1.2 GB`, `350 MB`.
pub fn bytes(b: f64) -> String {
    if b >= 1e12 {
        format!("{:.1} TB", b / 1e12)
    } else if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else {
        format!("{:.0} MB", b / 1e6)
    }
}

/// A duration for people: `3 h 47 min`, `4 min 10 s`, `12.3 s`, or days.
pub fn duration(seconds: f64) -> String {
    if !seconds.is_finite() {
        return format!("{seconds} s");
    }
    let s = seconds.max(0.0);
    if s < 60.0 {
        format!("{s:.1} s")
    } else if s < 3600.0 {
        format!("{} min {} s", (s / 60.0).floor(), (s % 60.0).round())
    } else if s < 86400.0 {
        format!(
            "{} h {} min",
            (s / 3600.0).floor(),
            ((s % 3600.0) / 60.0).round()
        )
    } else {
        format!("{:.1} days", s / 86400.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_in_the_largest_sensible_unit() {
        assert_eq!(duration(12.34), "12.3 s");
        assert_eq!(duration(250.0), "4 min 10 s");
        assert_eq!(duration(13663.0), "3 h 48 min");
        assert_eq!(duration(773796.0), "9.0 days");
    }

    /// The estimate against the particles a bundled case really makes:
    /// within 10% (the fill lattice's edges and the bodies cut out of it).
    #[test]
    fn the_estimate_matches_the_particles_built() {
        for name in ["dambreak", "wedge", "barge"] {
            let path = crate::case::find_case(name, &crate::cases_dir()).unwrap();
            let (mut case, _) = crate::case::load_case_file(&path).unwrap();
            case.fluid.dx *= 2.0;
            let built = crate::case::build(&case).unwrap();
            let real =
                (built.solver.particles().len() + built.flume.bodies.particles().len()) as f64;
            let est = estimated_particles(&case);
            assert!(
                (est / real - 1.0).abs() < 0.1,
                "{name}: {est} estimated, {real} built"
            );
        }
    }
}
