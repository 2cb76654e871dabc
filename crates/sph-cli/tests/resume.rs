//! A run of N steps equals N/2 steps, a resume, and N/2 more, bit for bit.

use std::path::Path;

fn run(args: &[&str]) {
    let mut all = vec!["sph-cli"];
    all.extend_from_slice(args);
    sph_cli::run(all).unwrap();
}

fn last_snapshot(dir: &Path) -> hdf5::File {
    let snaps = dir.join("snapshots");
    let n = (0..)
        .take_while(|k| snaps.join(format!("snap_{k:06}.h5")).is_file())
        .count();
    hdf5::File::open(snaps.join(format!("snap_{:06}.h5", n - 1))).unwrap()
}

fn field(file: &hdf5::File, name: &str) -> Vec<f64> {
    file.dataset(&format!("particles/{name}"))
        .unwrap()
        .read_raw()
        .unwrap()
}

#[test]
fn resumed_run_equals_uninterrupted_run_bit_for_bit() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    // The modified law, whose a_i memory must survive the restart too.
    let law = "bodies.0.force_law={\"Modified\":{\"phi\":1.1}}";
    run(&[
        "demo",
        "--t-end",
        "0.04",
        "--out",
        a.to_str().unwrap(),
        "--quiet",
        "--set",
        law,
    ]);
    run(&[
        "demo",
        "--t-end",
        "0.02",
        "--out",
        b.to_str().unwrap(),
        "--quiet",
        "--set",
        law,
    ]);
    run(&[
        "run",
        "--resume",
        b.to_str().unwrap(),
        "--t-end",
        "0.04",
        "--quiet",
    ]);

    let (fa, fb) = (last_snapshot(&a), last_snapshot(&b));
    let step = |f: &hdf5::File| f.attr("step").unwrap().read_scalar::<u64>().unwrap();
    assert_eq!(step(&fa), step(&fb), "same number of steps");
    assert!(step(&fa) > 100, "the run should be long enough to matter");
    for name in ["position", "velocity", "density", "pressure"] {
        let (x, y) = (field(&fa, name), field(&fb, name));
        assert_eq!(x.len(), y.len());
        let same = x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits());
        assert!(same, "{name} differs after the resume");
    }
    let rows = |d: &Path| std::fs::read_to_string(d.join("probes.csv")).unwrap();
    assert_eq!(rows(&a), rows(&b), "probes.csv continues seamlessly");
    let xdmf = std::fs::read_to_string(b.join("snapshots.xdmf")).unwrap();
    assert_eq!(
        xdmf.matches("<Grid Name=\"t=").count(),
        3,
        "the index covers the snapshots of both parts"
    );
}
