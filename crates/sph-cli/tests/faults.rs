//! Fault injection: a run stopped by SIGINT, SIGTERM or SIGKILL at several
//! points, then resumed, ends with the same snapshots, dataset by dataset
//! and bit for bit, and the same `probes.csv`, byte for byte, as a run that
//! was never stopped; a snapshot write that fails leaves the last good
//! snapshot and a `summary.json` that says what failed.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

const EXE: &str = env!("CARGO_BIN_EXE_sph-cli");

/// The case: the demo dam break at dx = 0.005 m (800 particles, about
/// 4,000 steps, 16 snapshots), on one thread.
fn args(out: &Path) -> Vec<String> {
    [
        "demo",
        "--dx",
        "0.005",
        "--threads",
        "1",
        "--quiet",
        "--out",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([out.display().to_string()])
    .collect()
}

fn snapshot_names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir.join("snapshots"))
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("snap_") && n.ends_with(".h5"))
        .collect();
    names.sort();
    names
}

/// Every dataset of every group, and the file's scalar attributes, as bits.
fn contents(path: &Path) -> Vec<(String, Vec<u64>)> {
    let file = hdf5::File::open(path).unwrap();
    let mut out = Vec::new();
    for name in ["time", "step", "evaluations", "dt", "fluid_count"] {
        if let Ok(a) = file.attr(name) {
            let v: f64 = a
                .read_scalar::<f64>()
                .unwrap_or_else(|_| a.read_scalar::<u64>().map(|u| u as f64).unwrap());
            out.push((format!("@{name}"), vec![v.to_bits()]));
        }
    }
    let mut groups = vec![file.as_group().unwrap()];
    while let Some(g) = groups.pop() {
        for ds in g.datasets().unwrap() {
            let bits: Vec<u64> = match ds.read_raw::<f64>() {
                Ok(v) => v.iter().map(|x| x.to_bits()).collect(),
                Err(_) => ds
                    .read_raw::<u32>()
                    .map(|v| v.iter().map(|&x| u64::from(x)).collect())
                    .unwrap_or_default(),
            };
            out.push((ds.name(), bits));
        }
        groups.extend(g.groups().unwrap());
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

fn assert_same_run(reference: &Path, resumed: &Path, what: &str) {
    let (a, b) = (snapshot_names(reference), snapshot_names(resumed));
    assert_eq!(a, b, "{what}: snapshot numbering");
    for name in &a {
        let (x, y) = (
            contents(&reference.join("snapshots").join(name)),
            contents(&resumed.join("snapshots").join(name)),
        );
        assert_eq!(x.len(), y.len(), "{what}: {name}: datasets");
        for ((nx, vx), (ny, vy)) in x.iter().zip(&y) {
            assert_eq!(nx, ny, "{what}: {name}");
            assert!(vx == vy, "{what}: {name}: dataset {nx} differs");
        }
    }
    let (p, q) = (
        std::fs::read(reference.join("probes.csv")).unwrap(),
        std::fs::read(resumed.join("probes.csv")).unwrap(),
    );
    assert!(p == q, "{what}: probes.csv differs");
    assert!(
        !resumed.join("snapshots/checkpoint.h5").exists(),
        "{what}: a checkpoint left behind"
    );
    let s = sph_cli::output::summary::Summary::read(resumed).unwrap();
    assert_eq!(s.exit_state, "completed", "{what}");
}

/// `sph-cli run --resume out` on one thread, as the runs here are made.
fn resume(out: &Path) -> std::process::Output {
    Command::new(EXE)
        .args(["run", "--resume"])
        .arg(out)
        .args(["--threads", "1", "--quiet"])
        .output()
        .unwrap()
}

/// Starts the run, sends `signal` after `delay`, and waits for the process.
fn stopped_run(out: &Path, signal: &str, delay: Duration) -> std::process::ExitStatus {
    let mut child = Command::new(EXE).args(args(out)).spawn().unwrap();
    std::thread::sleep(delay);
    let pid = child.id().to_string();
    Command::new("kill")
        .args([format!("-{signal}"), pid])
        .status()
        .unwrap();
    child.wait().unwrap()
}

#[test]
fn a_run_stopped_any_way_resumes_bit_for_bit() {
    let tmp = tempfile::tempdir().unwrap();
    let reference = tmp.path().join("reference");
    let started = Instant::now();
    let ok = Command::new(EXE).args(args(&reference)).status().unwrap();
    assert!(ok.success());
    let wall = started.elapsed();
    // Stops between neighbour rebuilds, whose checkpoint keeps the list.
    let mut kept_lists = 0;
    for (signal, code) in [("INT", Some(130)), ("TERM", Some(143)), ("KILL", None)] {
        let mut resumed_runs = 0;
        for fraction in [0.25, 0.5, 0.8] {
            let what = format!("SIG{signal} at {:.0}% of the run", 100.0 * fraction);
            let out = tmp.path().join(format!("{signal}-{fraction}"));
            let status = stopped_run(&out, signal, wall.mul_f64(fraction));
            if status.success() {
                // The signal came after the run had finished: nothing to test.
                eprintln!("{what}: the run had finished");
                continue;
            }
            assert_eq!(status.code(), code, "{what}: exit status {status:?}");
            if code.is_some() {
                let s = sph_cli::output::summary::Summary::read(&out).unwrap();
                assert_eq!(s.exit_state, "interrupted", "{what}");
                let checkpoint = out.join("snapshots/checkpoint.h5");
                if checkpoint.exists()
                    && hdf5::File::open(&checkpoint)
                        .unwrap()
                        .dataset("state/neighbour_reference")
                        .is_ok()
                {
                    kept_lists += 1;
                }
            }
            if snapshot_names(&out).is_empty() {
                // Killed before the first snapshot: nothing to resume.
                continue;
            }
            assert!(resume(&out).status.success(), "{what}: resume");
            assert_same_run(&reference, &out, &what);
            resumed_runs += 1;
        }
        // The test compares something for each signal.
        assert!(
            resumed_runs > 0,
            "SIG{signal}: no stop landed inside the run"
        );
    }
    // A stop lands between rebuilds far more often than on one (the demo
    // rebuilds every few steps): the exact resumption from a kept list
    // was tested.
    assert!(kept_lists > 0, "no stop landed between neighbour rebuilds");
}

/// The fourth snapshot's write fails (as on a full disk): the run stops
/// with an error that names the file, keeps snapshots 0–2 intact with no
/// partial file beside them, and writes a `summary.json` that records the
/// failure; once the disk is "freed", --resume completes it bit for bit.
#[test]
fn a_failed_snapshot_write_keeps_the_last_good_state() {
    let tmp = tempfile::tempdir().unwrap();
    let reference = tmp.path().join("reference");
    assert!(
        Command::new(EXE)
            .args(args(&reference))
            .status()
            .unwrap()
            .success()
    );
    let out = tmp.path().join("full-disk");
    let o = Command::new(EXE)
        .args(args(&out))
        .env("WAVESPH_FAIL_SNAPSHOT_AFTER", "3")
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("snap_000003.h5.tmp"), "{err}");
    assert!(err.contains("No space left on device"), "{err}");
    assert_eq!(
        snapshot_names(&out),
        ["snap_000000.h5", "snap_000001.h5", "snap_000002.h5"]
    );
    let leftovers: Vec<_> = std::fs::read_dir(out.join("snapshots"))
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    let s = sph_cli::output::summary::Summary::read(&out).unwrap();
    assert_eq!(s.exit_state, "failed");
    assert!(s.error.unwrap().contains("No space left on device"));
    assert!(resume(&out).status.success());
    assert_same_run(&reference, &out, "after a failed write");
}

/// A second process on a running run's folder is refused with the first
/// one's PID; once the first is killed its lock is stale and a resume takes
/// the folder over.
#[test]
fn one_process_a_run_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("shared");
    let mut first = Command::new(EXE)
        .args(args(&out))
        .args(["--t-end", "10"])
        .spawn()
        .unwrap();
    let lock = out.join(".lock");
    let pid = first.id().to_string();
    let deadline = Instant::now() + Duration::from_secs(30);
    while std::fs::read_to_string(&lock).map_or(true, |t| t.trim() != pid) {
        assert!(
            Instant::now() < deadline,
            "the first run never took the folder"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    for extra in [&["--overwrite"][..], &[]] {
        let o = Command::new(EXE)
            .args(args(&out))
            .args(extra)
            .output()
            .unwrap();
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(&format!("in use by another wavesph process (PID {pid})")),
            "{err}"
        );
    }
    let o = Command::new(EXE)
        .args(["run", "--resume"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&o.stderr).contains(&format!("PID {pid}")));
    first.kill().unwrap();
    first.wait().unwrap();
    let o = Command::new(EXE)
        .args(["run", "--resume"])
        .arg(&out)
        .args(["--t-end", "0.05", "--quiet"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// `sph-cli ARGS` as a child process. The runs of this file are all made so:
/// a snapshot written in this process while another test here forks a
/// child would leave the child holding HDF5's lock on it (the library's
/// descriptors are inherited), and the next open here would fail.
fn cli(args: &[&str]) -> std::process::Output {
    Command::new(EXE).args(args).output().unwrap()
}

/// `--resume` refuses an override that changes the physics, naming the
/// field, and a case name that is not the run's; it allows a later
/// `--t-end`, which it writes into case.ron and resume.log.
#[test]
fn a_resume_refuses_to_change_the_physics() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let o = out.to_str().unwrap();
    let made = cli(&["demo", "--t-end", "0.04", "--quiet", "--out", o]);
    assert!(made.status.success(), "{made:?}");
    let refused = |argv: &[&str], expected: &str| {
        let r = cli(argv);
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert!(
            !r.status.success() && stderr.contains(expected),
            "{argv:?}: {stderr}"
        );
    };
    for (extra, expected) in [
        (vec!["--dx", "0.02"], "fluid.dx (0.01 → 0.02)"),
        (vec!["--set", "fluid.c0=25"], "fluid.c0 (20.0 → 25.0)"),
        (
            vec!["--t-end", "0.02"],
            "not later than the run's present time",
        ),
    ] {
        let mut argv = vec!["run", "--resume", o];
        argv.extend(extra);
        refused(&argv, expected);
    }
    refused(
        &["run", "dambreak", "--resume", o],
        "continues its own case `demo`",
    );
    // Nothing refused changed the run.
    let case = std::fs::read_to_string(out.join("case.ron")).unwrap();
    assert!(case.contains("end: 0.04"), "{case}");
    let resumed = cli(&["run", "--resume", o, "--t-end", "0.06", "--quiet"]);
    assert!(resumed.status.success(), "{resumed:?}");
    let case = std::fs::read_to_string(out.join("case.ron")).unwrap();
    assert!(case.contains("end: 0.06"), "{case}");
    let log = std::fs::read_to_string(out.join("resume.log")).unwrap();
    assert!(log.contains("--t-end 0.06 (was 0.04)"), "{log}");
    let s = sph_cli::output::summary::Summary::read(&out).unwrap();
    assert!(s.simulated_time >= 0.06 && s.exit_state == "completed");
}

/// A run killed part way whose last snapshot is then damaged (cut short,
/// as by a failing disk) resumes from the one before, says so, keeps the
/// damaged file aside, and still ends bit for bit as the uninterrupted run.
#[test]
fn a_damaged_last_snapshot_is_named_and_skipped() {
    let tmp = tempfile::tempdir().unwrap();
    let reference = tmp.path().join("reference");
    let ok = Command::new(EXE).args(args(&reference)).status().unwrap();
    assert!(ok.success());
    let out = tmp.path().join("damaged");
    // Killed once it has written four snapshots (of 16), however fast the
    // machine is.
    let mut child = Command::new(EXE).args(args(&out)).spawn().unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    let written = |out: &Path| {
        std::fs::read_dir(out.join("snapshots")).map_or(0, |_| snapshot_names(out).len())
    };
    while written(&out) < 4 {
        assert!(Instant::now() < deadline, "no snapshots written");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    let status = child.wait().unwrap();
    assert!(!status.success(), "killed before the end");
    let names = snapshot_names(&out);
    assert!(names.len() >= 2, "{names:?}");
    let last = out.join("snapshots").join(names.last().unwrap());
    let bytes = std::fs::read(&last).unwrap();
    std::fs::write(&last, &bytes[..bytes.len() / 3]).unwrap();
    let o = resume(&out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("cannot be read back"), "{err}");
    assert!(err.contains(names.last().unwrap().as_str()), "{err}");
    assert!(last.with_extension("h5.damaged").exists());
    assert_same_run(&reference, &out, "after a damaged snapshot");
}
