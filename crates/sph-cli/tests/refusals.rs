//! Nonsense input is an error or a warning, with words that say what and
//! where, before anything is written.

use std::process::Command;

const EXE: &str = env!("CARGO_BIN_EXE_sph-cli");

fn stderr_of(args: &[&str]) -> (bool, String) {
    let o = Command::new(EXE).args(args).output().unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn nonsense_cases_are_refused_with_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("x");
    let o = out.to_str().unwrap();
    for (args, expected) in [
        (vec!["demo", "--dx", "5"], "no fluid particles: at dx = 5 m"),
        // A bundled case is named by its place in the repository, with the
        // line and column, not by the folder the binary was built in.
        (
            vec!["demo", "--dx", "-0.01"],
            "cases/demo.ron:7:13: field `fluid.dx`: must be finite and positive, got -0.01",
        ),
        (
            vec!["demo", "--set", "name=\"../../x\""],
            "field `name`: `../../x` is not a plain name",
        ),
        (
            vec!["demo", "--set", "name=\"/tmp/abs\""],
            "is not a plain name",
        ),
        (vec!["demo", "--set", "name=\"\""], "is not a plain name"),
        (
            vec![
                "barge",
                "--dx",
                "0.02",
                "--set",
                r#"fill=[{"min":[0,0],"max":[8.46,0.9]}]"#,
            ],
            "crosses the wall `flume`",
        ),
        (
            vec!["breakwater-a", "--set", "paddle.stroke.Target.gain=0"],
            "field `paddle.stroke`: needs positive height, period and depth and a positive gain",
        ),
    ] {
        let mut argv = args.clone();
        argv.extend(["--out", o, "--quiet"]);
        let (ok, err) = stderr_of(&argv);
        assert!(!ok, "{args:?}");
        assert!(err.contains(expected), "{args:?}: {err}");
        let snapshots = std::fs::read_dir(out.join("snapshots")).map_or(0, |d| d.count());
        assert_eq!(snapshots, 0, "{args:?} wrote a snapshot");
    }
}

/// `--set` is applied before the file's values are checked, so it can fix
/// a bad one; the error, when there is one, quotes the value in use.
#[test]
fn an_override_can_fix_a_bad_file() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("bad.ron");
    std::fs::write(
        &path,
        "Case(name: \"bad\", domain: (min: (0, 0), max: (0.3, 0.3)),\n\
         fluid: (dx: -0.01),\n\
         fill: [(min: (0, 0), max: (0.1, 0.1))],\n\
         time: (end: 0.01, output_interval: 0.01))",
    )
    .unwrap();
    let p = path.to_str().unwrap();
    let (ok, err) = stderr_of(&["check", p]);
    assert!(!ok && err.contains("bad.ron:2:"), "{err}");
    assert!(err.contains("got -0.01"), "{err}");
    let (ok, err) = stderr_of(&["check", p, "--set", "fluid.dx=-0.02"]);
    assert!(!ok && err.contains("got -0.02"), "the value in use: {err}");
    let (ok, err) = stderr_of(&["check", p, "--dx", "0.02"]);
    assert!(ok, "{err}");
}

/// Warnings, and the run goes on: more threads than cores are capped, and
/// a sound speed far below the flow's speed scale is named.
#[test]
fn doubtful_settings_are_warned_about() {
    let tmp = tempfile::tempdir().unwrap();
    let o = tmp.path().join("w");
    let o = o.to_str().unwrap();
    let (ok, err) = stderr_of(&[
        "demo",
        "--t-end",
        "0.002",
        "--threads",
        "1000",
        "--quiet",
        "--out",
        o,
        "--set",
        "fluid.c0=5",
    ]);
    assert!(ok, "{err}");
    assert!(
        err.contains("--threads 1000 is more than this machine's"),
        "{err}"
    );
    assert!(err.contains("warning: c0 = 5 m/s is below 5 ×"), "{err}");
}

/// A case far beyond the machine's memory is refused from its geometry,
/// before any allocation, with the estimate and the flag that overrides.
#[test]
fn a_case_too_large_for_the_machine_is_refused_before_allocating() {
    for cmd in ["check", "run"] {
        let (ok, err) = stderr_of(&[cmd, "dambreak", "--dx", "1e-5"]);
        assert!(!ok);
        assert!(err.contains("would make about 5.00"), "{err}");
        assert!(
            err.contains("TB of memory") && err.contains("--allow-large"),
            "{err}"
        );
    }
}
