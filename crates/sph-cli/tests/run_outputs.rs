//! A run writes every output; a blow-up names where it happened and keeps the
//! last good snapshot.

use std::path::Path;

fn run(args: &[&str]) -> anyhow::Result<()> {
    let mut all = vec!["sph-cli"];
    all.extend_from_slice(args);
    sph_cli::run(all)
}

fn read_summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn a_run_writes_case_snapshots_xdmf_probes_and_summary() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("demo");
    run(&[
        "demo",
        "--t-end",
        "0.05",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--threads",
        "1",
    ])
    .unwrap();
    for f in [
        "case.ron",
        "snapshots.xdmf",
        "probes.csv",
        "summary.json",
        "snapshots/snap_000000.h5",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let summary = read_summary(&out);
    assert_eq!(summary["exit_state"], "completed");
    assert_eq!(summary["threads"], 1, "--threads is respected");
    let snapshots = summary["snapshots"].as_u64().unwrap() as usize;
    assert_eq!(snapshots, 4, "t = 0, 0.02, 0.04 and the end");
    // At least the first build; at most one a step.
    let builds = summary["neighbour_builds"].as_u64().unwrap();
    let steps = summary["steps"].as_u64().unwrap();
    assert!(
        (1..=steps).contains(&builds),
        "{builds} builds in {steps} steps"
    );
    // The core probes read before and after the time loop.
    for when in ["before", "after"] {
        let probes = summary["core_probes"][when].as_array().unwrap();
        assert_eq!(probes.len(), 1, "one a thread");
        for probe in ["latency_ns", "throughput_ns"] {
            let ns = probes[0][probe].as_f64().unwrap();
            assert!(ns > 0.0 && ns.is_finite(), "{when} {probe}: {ns}");
        }
    }
    if cfg!(target_os = "linux") {
        assert!(summary["cpu"].is_string(), "{}", summary["cpu"]);
    }
    // The demo takes the default gather; the plan names it.
    let pair_loop = summary["pair_loop"].as_str().unwrap_or_default();
    assert!(pair_loop.starts_with("gather in "), "{pair_loop:?}");
    // The resolved case reads back as a case.
    sph_cli::case::load_case_file(&out.join("case.ron")).unwrap();
    // The last snapshot holds every field, fluid first.
    let last = out.join(format!("snapshots/snap_{:06}.h5", snapshots - 1));
    let file = hdf5::File::open(&last).unwrap();
    let n = file.dataset("particles/id").unwrap().size();
    assert_eq!(
        file.dataset("particles/position").unwrap().shape(),
        vec![n, 2]
    );
    assert_eq!(
        file.dataset("particles/velocity").unwrap().shape(),
        vec![n, 2]
    );
    for name in ["kind", "body", "density", "pressure", "mass"] {
        assert_eq!(
            file.dataset(&format!("particles/{name}")).unwrap().size(),
            n,
            "{name}"
        );
    }
    let time: f64 = file.attr("time").unwrap().read_scalar().unwrap();
    assert!(
        (time - 0.05).abs() < 1e-3,
        "last snapshot at the end time, got {time}"
    );
    // The index lists every snapshot.
    let xdmf = std::fs::read_to_string(out.join("snapshots.xdmf")).unwrap();
    assert_eq!(xdmf.matches("<Grid Name=\"t=").count(), snapshots);
    // probes.csv: a header and one row per snapshot.
    let probes = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    assert_eq!(probes.lines().count(), 1 + snapshots);
    assert!(probes.starts_with("t,p_wall"));
}

#[test]
fn an_existing_run_is_not_overwritten_without_asking() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("again");
    let o = out.to_str().unwrap();
    run(&["demo", "--t-end", "0.02", "--out", o, "--quiet"]).unwrap();
    let err = run(&["demo", "--t-end", "0.02", "--out", o, "--quiet"])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("already holds a run") && err.contains("--resume"),
        "{err}"
    );
    run(&[
        "demo",
        "--t-end",
        "0.02",
        "--out",
        o,
        "--quiet",
        "--overwrite",
    ])
    .unwrap();
}

#[test]
fn a_blow_up_names_step_time_particle_and_keeps_the_last_snapshot() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("boom");
    // A fixed step a hundred times the stable one blows the run up.
    let err = run(&[
        "demo",
        "--t-end",
        "0.05",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--set",
        "fluid.time_step.fixed=0.002",
    ])
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("step ") && err.contains("t = ") && err.contains("particle "),
        "{err}"
    );
    assert!(err.contains("last good snapshot"), "{err}");
    let summary = read_summary(&out);
    assert_eq!(summary["exit_state"], "failed");
    assert!(out.join("snapshots/snap_000000.h5").is_file());
    assert!(
        std::fs::read_dir(out.join("snapshots")).unwrap().all(|e| !e
            .unwrap()
            .path()
            .to_string_lossy()
            .ends_with(".tmp")),
        "no half-written snapshot is left"
    );
}

#[test]
fn a_stop_request_writes_a_final_snapshot_and_can_be_resumed() {
    use std::sync::Arc;
    use std::sync::atomic::AtomicBool;
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("stopped");
    // Set before the run: it stops after its first snapshot, as Ctrl-C would.
    let stop = Arc::new(AtomicBool::new(true));
    let err = sph_cli::run_until(
        [
            "sph-cli",
            "demo",
            "--t-end",
            "0.05",
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ],
        stop,
    )
    .unwrap_err();
    // An interruption is an error (the process exits 130 or 143) that says
    // how to continue.
    let interrupted = err
        .downcast_ref::<sph_cli::Interrupted>()
        .expect("an Interrupted error");
    assert!(interrupted.to_string().contains("sph-cli run --resume"));
    let summary = read_summary(&out);
    assert_eq!(summary["exit_state"], "interrupted");
    assert!(out.join("snapshots/snap_000000.h5").is_file());
    run(&["run", "--resume", out.to_str().unwrap(), "--quiet"]).unwrap();
    assert_eq!(read_summary(&out)["exit_state"], "completed");
}

#[test]
fn line_probes_and_a_finer_probe_interval_are_written() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("tank");
    // A still tank: hydrostatic water at rest, so the line reads zero
    // velocity and a pressure that grows with depth.
    run(&[
        "tank",
        "--t-end",
        "0.02",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--set",
        "time.output_interval=0.01",
        "--set",
        "time.probe_interval=0.005",
        "--set",
        r#"probes=[{"Line":{"name":"column","from":[0.1,0.02],"to":[0.1,0.1],"points":5}}]"#,
    ])
    .unwrap();
    let probes = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    // t = 0, 0.005, 0.01, 0.015, 0.02: every probe interval, snapshots or not.
    assert_eq!(probes.lines().count(), 1 + 5, "{probes}");
    let lines = std::fs::read_to_string(out.join("lines/column.csv")).unwrap();
    let rows: Vec<Vec<f64>> = lines
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(lines.lines().next(), Some("t,s,x,y,u,v,p"));
    assert_eq!(rows.len(), 5 * 5, "5 points at 5 times");
    let last = &rows[20..];
    for w in last.windows(2) {
        assert!(w[1][1] > w[0][1], "s grows along the line");
        assert!(w[1][6] < w[0][6], "pressure falls going up");
    }
    // The water settles against the walls in its first acoustic periods
    // (about 5 cm/s here); "at rest" means small next to √(g d) = 1.4 m/s.
    for r in last {
        assert!(r[4].abs() < 0.1 && r[5].abs() < 0.1, "water at rest: {r:?}");
    }
}

/// `snapshots.xdmf` against the XDMF model: every topology, geometry and
/// attribute holds exactly one data item, the polyvertex topology's
/// included (which meshio needs), and every data item's HDF path names a
/// dataset of the stated dimensions in the snapshot it points into.
#[test]
fn the_xdmf_index_names_datasets_of_the_stated_shape() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("demo");
    sph_cli::run([
        "sph-cli",
        "demo",
        "--t-end",
        "0.04",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap();
    let xdmf = std::fs::read_to_string(out.join("snapshots.xdmf")).unwrap();
    let grids = xdmf.matches("<Grid Name=\"t=").count();
    assert!(grids >= 2, "{xdmf}");
    for element in ["Topology", "Geometry", "Attribute"] {
        let opened = xdmf.matches(&format!("<{element} ")).count();
        let closed = xdmf.matches(&format!("</{element}>")).count();
        assert_eq!(opened, closed, "every {element} has content");
        assert!(opened >= grids, "{element} in every grid");
        // Exactly one DataItem inside each.
        for body in xdmf.split(&format!("<{element} ")).skip(1) {
            let inner = body.split(&format!("</{element}>")).next().unwrap();
            assert_eq!(inner.matches("<DataItem ").count(), 1, "{element}: {inner}");
        }
    }
    let mut items = 0;
    for part in xdmf.split("<DataItem ").skip(1) {
        let (attrs, rest) = part.split_once('>').unwrap();
        let path = rest.split("</DataItem>").next().unwrap();
        let dims: Vec<usize> = attrs
            .split("Dimensions=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .split_whitespace()
            .map(|d| d.parse().unwrap())
            .collect();
        assert!(attrs.contains("Format=\"HDF\""), "{attrs}");
        let (file, dataset) = path.split_once(':').unwrap();
        let h5 = hdf5::File::open(out.join(file)).unwrap();
        let shape = h5.dataset(dataset).unwrap().shape();
        let elements: usize = shape.iter().product();
        assert_eq!(
            elements,
            dims.iter().product::<usize>(),
            "{path}: {shape:?} vs {dims:?}"
        );
        assert_eq!(shape[0], dims[0], "{path}");
        items += 1;
    }
    assert_eq!(
        items,
        grids * 10,
        "topology, geometry and 8 attributes a grid"
    );
}

/// The `Density` probe at t = 0 in the still tank: the fill is hydrostatic,
/// so the largest `ρ/ρ0 − 1` is the Tait equation's at the deepest particle,
/// `(1 + γ g d / c0²)^(1/γ) − 1` with `d` its depth (0.2 m of water, the
/// first row dx/2 above the floor), and the smallest the same at the
/// shallowest, dx/2 under the surface.
#[test]
fn the_density_probe_reads_the_hydrostatic_extremes_of_a_still_tank() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("tank");
    run(&[
        "tank",
        "--t-end",
        "0.001",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--set",
        r#"probes=[{"Density":{"name":"rho"}}]"#,
    ])
    .unwrap();
    let probes = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let mut lines = probes.lines();
    assert_eq!(lines.next(), Some("t,rho.max,rho.min"));
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let (g, c0, gamma, dx) = (9.81, 20.0, 7.0, 0.01);
    let tait = |d: f64| (1.0 + gamma * g * d / (c0 * c0)).powf(1.0 / gamma) - 1.0;
    approx::assert_relative_eq!(first[1], tait(0.2 - 0.5 * dx), max_relative = 1e-9);
    approx::assert_relative_eq!(first[2], tait(0.5 * dx), max_relative = 1e-9);
}
