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

fn summary(dir: &Path) -> sph_cli::output::summary::Summary {
    sph_cli::output::summary::Summary::read(dir).expect("a readable summary.json")
}

fn field(file: &hdf5::File, name: &str) -> Vec<f64> {
    file.dataset(&format!("particles/{name}"))
        .unwrap()
        .read_raw()
        .unwrap()
}

/// The particle fields of two snapshots are the same bits (`when`: which
/// comparison, for the message).
fn assert_same_fields(x: &hdf5::File, y: &hdf5::File, when: &str) {
    for name in ["position", "velocity", "density", "pressure"] {
        let (p, q) = (field(x, name), field(y, name));
        assert_eq!(p.len(), q.len(), "{name} {when}");
        let same = p.iter().zip(&q).all(|(a, b)| a.to_bits() == b.to_bits());
        assert!(same, "{name} differs {when}");
    }
}

/// `summary.json`'s throughput is fluid particles × `per_step`
/// evaluations × steps over the wall time of every invocation.
fn assert_throughput(s: &sph_cli::output::summary::Summary, per_step: u64) {
    let rate = (per_step * s.steps) as f64 * s.fluid_particles as f64 / s.wall_seconds;
    approx::assert_relative_eq!(
        s.particle_evaluations_per_second,
        rate,
        max_relative = 1e-12
    );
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
    let half = summary(&b);
    run(&[
        "run",
        "--resume",
        b.to_str().unwrap(),
        "--t-end",
        "0.04",
        "--quiet",
    ]);
    // The summary counts both invocations: the first half's wall time and
    // list builds are carried over, and every step was timed once.
    let (whole, resumed) = (summary(&a), summary(&b));
    assert_eq!(resumed.steps, whole.steps);
    assert_eq!(resumed.timed_steps, Some(whole.steps));
    assert_eq!((half.invocations, resumed.invocations), (1, 2));
    assert!(resumed.wall_seconds > half.wall_seconds);
    assert!(resumed.neighbour_builds > half.neighbour_builds);
    // The phases are summed too, and stay inside the wall time.
    let (p_half, p_all) = (half.phase_seconds.unwrap(), resumed.phase_seconds.unwrap());
    assert!(p_all.fluid_rates > p_half.fluid_rates);
    assert!(p_all.neighbour_search > p_half.neighbour_search);
    assert!(p_all.total() <= resumed.wall_seconds);
    assert_throughput(&resumed, 4);

    let (fa, fb) = (last_snapshot(&a), last_snapshot(&b));
    let step = |f: &hdf5::File| f.attr("step").unwrap().read_scalar::<u64>().unwrap();
    assert_eq!(step(&fa), step(&fb), "same number of steps");
    assert!(step(&fa) > 100, "the run should be long enough to matter");
    assert_same_fields(&fa, &fb, "after the resume");
    let rows = |d: &Path| std::fs::read_to_string(d.join("probes.csv")).unwrap();
    assert_eq!(rows(&a), rows(&b), "probes.csv continues seamlessly");
    let xdmf = std::fs::read_to_string(b.join("snapshots.xdmf")).unwrap();
    assert_eq!(
        xdmf.matches("<Grid Name=\"t=").count(),
        3,
        "the index covers the snapshots of both parts"
    );

    // The same first half kept with only its last snapshot (what
    // validation/keep-records keeps of an unfinished run): the resume
    // continues from it, numbers the next snapshot after it, and ends on
    // the same bits.
    let c = tmp.path().join("c");
    run(&[
        "demo",
        "--t-end",
        "0.02",
        "--out",
        c.to_str().unwrap(),
        "--quiet",
        "--set",
        law,
    ]);
    std::fs::remove_file(c.join("snapshots/snap_000000.h5")).unwrap();
    run(&[
        "run",
        "--resume",
        c.to_str().unwrap(),
        "--t-end",
        "0.04",
        "--quiet",
    ]);
    assert!(!c.join("snapshots/snap_000000.h5").exists());
    let fc = hdf5::File::open(c.join("snapshots/snap_000002.h5")).unwrap();
    assert_eq!(step(&fa), step(&fc), "same number of steps");
    assert_same_fields(&fa, &fc, "after the resume from the last snapshot alone");
    assert_eq!(rows(&a), rows(&c), "probes.csv continues seamlessly");
    let xdmf = std::fs::read_to_string(c.join("snapshots.xdmf")).unwrap();
    assert_eq!(
        xdmf.matches("<Grid Name=\"t=").count(),
        2,
        "the index covers the snapshots on disk"
    );
}

/// The symplectic integrator through the command line: a resumed run
/// equals the uninterrupted one bit for bit, two evaluations a step, and
/// `summary.json`'s throughput counts two a step.
#[test]
fn a_symplectic_run_resumes_bit_for_bit_and_counts_two_evaluations_a_step() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let symplectic = "fluid.integrator=Symplectic";
    for (dir, t_end) in [(&a, "0.04"), (&b, "0.02")] {
        let dir = dir.to_str().unwrap();
        run(&[
            "demo", "--t-end", t_end, "--out", dir, "--quiet", "--set", symplectic,
        ]);
    }
    let b_dir = b.to_str().unwrap();
    run(&["run", "--resume", b_dir, "--t-end", "0.04", "--quiet"]);
    let (whole, resumed) = (summary(&a), summary(&b));
    assert_eq!(resumed.steps, whole.steps);
    assert_eq!(whole.evaluations, 2 * whole.steps);
    assert_throughput(&whole, 2);
    assert_same_fields(&last_snapshot(&a), &last_snapshot(&b), "after the resume");
    let rows = |d: &Path| std::fs::read_to_string(d.join("probes.csv")).unwrap();
    assert_eq!(rows(&a), rows(&b), "probes.csv continues seamlessly");
}

/// A validation runner into `out`, and the demo case's own spacing.
fn demo_runner(out: &Path) -> (sph_cli::validate::Runner, f64) {
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let runner = sph_cli::validate::Runner::new(out.to_path_buf(), stop);
    let path = sph_cli::case::find_case("demo", &sph_cli::cases_dir()).unwrap();
    let dx = sph_cli::case::load_case_file(&path).unwrap().0.fluid.dx;
    (runner, dx)
}

#[test]
fn a_validation_run_killed_part_way_is_continued_not_restarted() {
    let tmp = tempfile::tempdir().unwrap();
    let (runner, dx) = demo_runner(tmp.path());
    let case = runner.case("demo", dx, &["time.end=0.04"]).unwrap();
    let (whole, _) = runner.run("whole", &case).unwrap();

    // A run of the same case killed at t = 0.02 s: its snapshots and probes
    // so far, no summary.
    let killed = tmp.path().join("killed");
    let mut half = case.clone();
    half.time.end = 0.02;
    let opts = sph_cli::run::RunOptions {
        out: killed.clone(),
        quiet: true,
        resume: false,
        stop: std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false)),
    };
    sph_cli::run::run_case(&half, &opts).unwrap();
    let text = ron::ser::to_string_pretty(&case, ron::ser::PrettyConfig::default()).unwrap();
    std::fs::write(killed.join("case.ron"), text).unwrap();
    std::fs::remove_file(killed.join("summary.json")).unwrap();
    let first = std::fs::metadata(killed.join("snapshots/snap_000000.h5"))
        .unwrap()
        .modified()
        .unwrap();

    let (dir, summary) = runner.run("killed", &case).unwrap();
    assert_eq!(summary.exit_state, "completed");
    let again = std::fs::metadata(dir.join("snapshots/snap_000000.h5"))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(first, again, "the first part was kept, not rerun");
    let rows = |d: &Path| std::fs::read_to_string(d.join("probes.csv")).unwrap();
    assert_eq!(
        rows(&whole),
        rows(&dir),
        "the continued run equals the whole one"
    );
}

#[test]
fn a_kept_record_of_a_run_is_reused_and_a_stale_one_rerun() {
    // What validation/keep-records keeps of a completed run: case.ron,
    // summary.json and probes.csv, no snapshots.
    let tmp = tempfile::tempdir().unwrap();
    let (runner, dx) = demo_runner(tmp.path());
    let case = runner.case("demo", dx, &["time.end=0.01"]).unwrap();
    let (dir, first) = runner.run("run", &case).unwrap();
    let kept = tmp.path().join("kept");
    std::fs::create_dir(&kept).unwrap();
    for f in ["case.ron", "summary.json", "probes.csv"] {
        std::fs::copy(dir.join(f), kept.join(f)).unwrap();
    }
    let (again, summary) = runner.run("kept", &case).unwrap();
    assert_eq!(summary.steps, first.steps);
    assert_eq!(summary.wall_seconds, first.wall_seconds, "not rerun");
    assert!(!again.join("snapshots").exists());
    // The suite now runs a different case: the record is stale, so the run
    // is made afresh.
    let longer = runner.case("demo", dx, &["time.end=0.012"]).unwrap();
    let (rerun, summary) = runner.run("kept", &longer).unwrap();
    assert!(summary.steps > first.steps);
    assert!(rerun.join("snapshots").is_dir());
}
