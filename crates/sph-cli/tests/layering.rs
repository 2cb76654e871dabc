//! The workspace's layering rule, read from `cargo metadata`: a crate may
//! depend only on crates strictly below it in
//! kernels < fluid < bodies < waves < cli. Normal, dev and build
//! dependencies all count.

use serde_json::Value;
use std::process::Command;

/// The layers, lowest first.
const LAYERS: [&str; 5] = [
    "sph-kernels",
    "sph-fluid",
    "sph-bodies",
    "sph-waves",
    "sph-cli",
];

fn layer(name: &str) -> Option<usize> {
    LAYERS.iter().position(|&l| l == name)
}

/// Every breach of the layering rule in a `cargo metadata` document.
fn layering_violations(metadata: &Value) -> Vec<String> {
    let mut violations = Vec::new();
    let members: Vec<&Value> = metadata["packages"]
        .as_array()
        .map(|p| p.iter().collect())
        .unwrap_or_default();
    for package in members {
        let name = package["name"].as_str().unwrap_or("?");
        let Some(own) = layer(name) else {
            violations.push(format!(
                "workspace crate `{name}` has no layer; add it to LAYERS"
            ));
            continue;
        };
        for dep in package["dependencies"].as_array().into_iter().flatten() {
            let dep_name = dep["name"].as_str().unwrap_or("?");
            let kind = dep["kind"].as_str().unwrap_or("normal");
            if let Some(theirs) = layer(dep_name)
                && theirs >= own
            {
                violations.push(format!(
                    "`{name}` (layer {own}) has a {kind} dependency on `{dep_name}` (layer {theirs})"
                ));
            }
        }
    }
    violations
}

fn workspace_metadata() -> Value {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let manifest = concat!(env!("CARGO_MANIFEST_DIR"), "/../../Cargo.toml");
    let out = Command::new(cargo)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
            "--manifest-path",
            manifest,
        ])
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON")
}

#[test]
fn workspace_crates_depend_only_downwards() {
    let metadata = workspace_metadata();
    let names: Vec<&str> = metadata["packages"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|p| p["name"].as_str())
        .collect();
    for l in LAYERS {
        assert!(
            names.contains(&l),
            "crate `{l}` is missing from the workspace"
        );
    }
    let violations = layering_violations(&metadata);
    assert!(
        violations.is_empty(),
        "layering broken:\n{}",
        violations.join("\n")
    );
}

#[test]
fn each_crate_is_wired_to_the_one_below() {
    let metadata = workspace_metadata();
    for package in metadata["packages"].as_array().unwrap() {
        let name = package["name"].as_str().unwrap();
        let Some(own) = layer(name).filter(|&l| l > 0) else {
            continue;
        };
        let below = LAYERS[own - 1];
        let wired = package["dependencies"]
            .as_array()
            .unwrap()
            .iter()
            .any(|d| d["name"] == below && d["kind"].is_null());
        assert!(wired, "`{name}` should depend on `{below}`");
    }
}

fn synthetic(deps: &[(&str, &str, Option<&str>)]) -> Value {
    let packages: Vec<Value> = LAYERS
        .iter()
        .map(|&name| {
            let dependencies: Vec<Value> = deps
                .iter()
                .filter(|(from, _, _)| *from == name)
                .map(|(_, to, kind)| serde_json::json!({ "name": to, "kind": kind }))
                .collect();
            serde_json::json!({ "name": name, "dependencies": dependencies })
        })
        .collect();
    serde_json::json!({ "packages": packages })
}

/// The checker itself: it accepts the intended graph and rejects an upward
/// edge of any kind, an edge within a layer, and an unlisted crate.
#[test]
fn checker_rejects_upward_and_sideways_edges() {
    let good = synthetic(&[
        ("sph-fluid", "sph-kernels", None),
        ("sph-bodies", "sph-fluid", None),
        ("sph-cli", "sph-kernels", Some("dev")),
        ("sph-cli", "serde_json", Some("dev")),
    ]);
    assert!(layering_violations(&good).is_empty());

    let upward = synthetic(&[("sph-fluid", "sph-bodies", None)]);
    assert_eq!(layering_violations(&upward).len(), 1);
    let upward_dev = synthetic(&[("sph-kernels", "sph-cli", Some("dev"))]);
    assert_eq!(layering_violations(&upward_dev).len(), 1);
    let upward_build = synthetic(&[("sph-waves", "sph-cli", Some("build"))]);
    assert_eq!(layering_violations(&upward_build).len(), 1);
    let sideways = synthetic(&[("sph-bodies", "sph-bodies", None)]);
    assert_eq!(layering_violations(&sideways).len(), 1);

    let mut unknown = synthetic(&[]);
    unknown["packages"]
        .as_array_mut()
        .unwrap()
        .push(serde_json::json!({ "name": "sph-extra", "dependencies": [] }));
    assert_eq!(layering_violations(&unknown).len(), 1);
}
