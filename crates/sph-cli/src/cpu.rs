//! Which processor a run or a bench ran on, for `summary.json`.
//!
//! Cloud machines name processor generations alike: on this project's
//! machine "Intel(R) Xeon(R) Processor @ 2.00GHz" was a Skylake-SP and,
//! by its larger L2 cache, a later generation that ran the same binary
//! about twice as fast (docs/perf-log/2026-12.md, step 18). So the family, model
//! and stepping go with the name.

/// The processor as `/proc/cpuinfo` describes its first core: "NAME
/// (family F, model M, stepping S)"; none where that file is missing or
/// names none of these.
pub fn description() -> Option<String> {
    let text = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    describe(&text)
}

/// [`description`] from the text of a `/proc/cpuinfo`.
fn describe(cpuinfo: &str) -> Option<String> {
    // The first core's block ends at the first blank line.
    let first = cpuinfo.split("\n\n").next()?;
    let field = |name: &str| {
        first.lines().find_map(|line| {
            let (key, value) = line.split_once(':')?;
            (key.trim() == name).then(|| value.trim().to_string())
        })
    };
    let name = field("model name");
    let ids: Vec<String> = [
        ("family", "cpu family"),
        ("model", "model"),
        ("stepping", "stepping"),
    ]
    .iter()
    .filter_map(|&(label, key)| field(key).map(|v| format!("{label} {v}")))
    .collect();
    match (name, ids.is_empty()) {
        (None, true) => None,
        (Some(name), true) => Some(name),
        (None, false) => Some(ids.join(", ")),
        (Some(name), false) => Some(format!("{name} ({})", ids.join(", "))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_cores_name_family_model_and_stepping() {
        let text = "processor\t: 0\nvendor_id\t: GenuineIntel\ncpu family\t: 6\nmodel\t\t: 85\n\
                    model name\t: Intel(R) Xeon(R) Processor @ 2.00GHz\nstepping\t: 4\n\n\
                    processor\t: 1\nmodel name\t: Other\n";
        assert_eq!(
            describe(text).as_deref(),
            Some("Intel(R) Xeon(R) Processor @ 2.00GHz (family 6, model 85, stepping 4)")
        );
        // An ARM cpuinfo has none of these fields.
        assert_eq!(describe("processor\t: 0\nBogoMIPS\t: 48.00\n"), None);
        assert_eq!(
            describe("model name\t: X\n").as_deref(),
            Some("X"),
            "a name without ids"
        );
    }
}
