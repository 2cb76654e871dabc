//! `sph-cli sweep`: a tiny sweep runs end to end and reports a failed run
//! beside the others; the cluster scripts it emits are valid bash and map
//! each array index to the plan's run; bad input is refused before
//! anything runs.

use std::path::Path;
use std::process::Command;

const EXE: &str = env!("CARGO_BIN_EXE_sph-cli");

fn csv_rows(path: &Path) -> Vec<Vec<String>> {
    // Values are quoted only where they may hold commas (the status and the
    // swept values); a plain split suffices for the columns read here,
    // which come before the status.
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| {
            l.split(',')
                .map(|s| s.trim_matches('"').to_string())
                .collect()
        })
        .collect()
}

/// Breakwater B at dx = 0.03 m for 1.5 s (the ramp only: the figures are a
/// pipeline's, not physics), two periods, and a time step of 0.05 s that
/// blows up at its first step. The blown-up runs are reported with their
/// error; the others finish and give finite figures.
#[test]
fn a_sweep_runs_every_point_and_reports_the_failed_ones() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sweep");
    let err = sph_cli::run([
        "sph-cli",
        "sweep",
        "breakwater-b",
        "--dx",
        "0.03",
        "--t-end",
        "1.5",
        "--periods",
        "1.0,1.2",
        "--set-list",
        "fluid.time_step.fixed=null,0.05",
        "--jobs",
        "2",
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap_err();
    assert!(
        format!("{err:#}").contains("2 of 4 runs have no figures"),
        "{err:#}"
    );
    let rows = csv_rows(&out.join("sweep.csv"));
    let header = &rows[0];
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (status, rao, period) = (col("status"), col("heave_rao"), col("period"));
    assert_eq!(rows.len(), 5, "a header and four points");
    for row in &rows[1..] {
        let failing = row[2] == "0.05";
        // The status is last and may hold commas.
        let row = {
            let mut r = row[..status].to_vec();
            r.push(row[status..].join(","));
            r
        };
        if failing {
            assert!(row[status].starts_with("failed:"), "{row:?}");
            assert!(row[status].contains("non-positive density"), "{row:?}");
        } else {
            assert_eq!(row[status], "ok", "{row:?}");
            assert!(row[rao].parse::<f64>().unwrap().is_finite(), "{row:?}");
        }
    }
    assert_eq!(rows[1][period], "1");
    assert_eq!(rows[3][period], "1.2");
    for f in [
        "report.md",
        "heave_amplitude.svg",
        "heave_phase.svg",
        "coefficients.svg",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    // Collecting again rebuilds the same points from the runs on disk.
    let before = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let again = sph_cli::run(["sph-cli", "sweep", "--collect", out.to_str().unwrap()]);
    assert!(again.is_err(), "the failed runs are still reported");
    assert_eq!(
        std::fs::read_to_string(out.join("sweep.csv")).unwrap(),
        before
    );
}

/// The emitted Slurm array and command list are valid bash, and task `i`
/// of each runs the plan's run `i` (a dry run prints its index and folder).
#[test]
fn the_emitted_cluster_scripts_map_each_index_to_its_run() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("cluster");
    let o = out.to_str().unwrap();
    // The binary itself, so that the scripts name it.
    for emit in ["slurm", "list"] {
        let status = Command::new(EXE)
            .args(["sweep", "barge", "--periods", "0.9,1.2", "--law"])
            .args(["pressure,modified-relative", "--emit", emit, "--out", o])
            .status()
            .unwrap();
        assert!(status.success(), "--emit {emit}");
    }
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    let labels: Vec<String> = plan["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["label"].as_str().unwrap().to_string())
        .collect();
    // Two periods: two twins and two laws each.
    assert_eq!(labels.len(), 6, "{labels:?}");
    let script = out.join("sweep.slurm");
    let text = std::fs::read_to_string(&script).unwrap();
    assert!(text.contains("#SBATCH --array=0-5"), "{text}");
    let syntax = Command::new("bash")
        .arg("-n")
        .arg(&script)
        .status()
        .unwrap();
    assert!(syntax.success(), "bash -n sweep.slurm");
    for (i, label) in labels.iter().enumerate() {
        let o = Command::new("bash")
            .arg(&script)
            .arg("--dry-run")
            .env("SLURM_ARRAY_TASK_ID", i.to_string())
            .env("SPH_CLI", EXE)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let printed = String::from_utf8_lossy(&o.stdout);
        let mut words = printed.split_whitespace();
        assert_eq!(words.next(), Some(i.to_string().as_str()));
        assert_eq!(words.next(), Some(label.as_str()), "task {i}");
    }
    // Without an array index the script refuses to start.
    let o = Command::new("bash")
        .arg(&script)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env("SPH_CLI", EXE)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let list = std::fs::read_to_string(out.join("sweep.commands")).unwrap();
    let lines: Vec<&str> = list.lines().collect();
    assert_eq!(lines.len(), labels.len());
    for (i, line) in lines.iter().enumerate() {
        let syntax = Command::new("bash")
            .arg("-n")
            .arg("-c")
            .arg(line)
            .status()
            .unwrap();
        assert!(syntax.success(), "{line}");
        // The line's own program is this build's binary; run it dry.
        let o = Command::new("bash")
            .arg("-c")
            .arg(format!("{line} --dry-run"))
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{line}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let printed = String::from_utf8_lossy(&o.stdout);
        assert!(
            printed.starts_with(&format!("{i} {} ", labels[i])),
            "{printed}"
        );
    }
}

/// An unknown path, a value that does not fit, an unknown law and more
/// than 1,000 runs are refused before a folder is made.
#[test]
fn bad_sweeps_are_refused_before_anything_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("bad");
    let o = out.to_str().unwrap();
    let many: String = (1..=1001).map(|k| format!("{},", 20 + k)).collect();
    let many = format!("fluid.c0={}", many.trim_end_matches(','));
    for (args, expected) in [
        (
            vec!["--set-list", "bodies.7.mass=1,2"],
            "--set-list bodies.7.mass",
        ),
        (vec!["--set-list", "fluid.speed=1,2"], "no field `speed`"),
        (
            vec!["--set-list", "bodies.1.mass=10,heavy"],
            "value `heavy`",
        ),
        (
            vec!["--periods", "1.0", "--law", "stiff"],
            "--law stiff: not one of",
        ),
        (vec!["--set-list", many.as_str()], "need --yes"),
        (vec!["--set-list", "fluid.c0"], "must look like"),
        (vec![], "nothing to sweep"),
    ] {
        let mut argv = vec!["sph-cli", "sweep", "barge", "--out", o];
        argv.extend(args);
        let err = sph_cli::run(argv.clone()).unwrap_err();
        assert!(format!("{err:#}").contains(expected), "{argv:?}: {err:#}");
        assert!(!out.exists(), "{argv:?} made {o}");
    }
}
