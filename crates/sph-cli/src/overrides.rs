//! `--set path=value`: change any field of a case from the command line.

use crate::case::Case;
use anyhow::{Context, Result, anyhow, bail};
use serde_json::Value;

/// Applies `path=value` to the case. The path is dot-separated field names
/// and list indices (`fluid.c0`, `bodies.1.mass`); the value is JSON
/// (`30`, `true`, `"Unmodified"`, `{"Modified":{"phi":1.2}}`, `[0.1,0.2]`).
pub fn apply_set(case: &Case, assignment: &str) -> Result<Case> {
    let (path, raw) = assignment
        .split_once('=')
        .ok_or_else(|| anyhow!("--set `{assignment}` must look like path.to.field=value"))?;
    let json: Option<Value> = serde_json::from_str(raw.trim()).ok();
    let as_text = json.is_none();
    let value: Value = match json {
        Some(v) => v,
        None => serde_json::from_str(&format!("\"{}\"", raw.trim()))
            .with_context(|| format!("--set {path}: cannot read the value `{raw}`"))?,
    };
    let mut tree = serde_json::to_value(case)?;
    let mut node = &mut tree;
    let mut walked = Vec::new();
    for key in path.split('.') {
        let here = if walked.is_empty() {
            "the case".to_string()
        } else {
            format!("`{}`", walked.join("."))
        };
        node = match node {
            Value::Object(map) => {
                let known: Vec<String> = map.keys().cloned().collect();
                map.get_mut(key).ok_or_else(|| {
                    anyhow!(
                        "--set {path}: {here} has no field `{key}`; it has {}",
                        known.join(", ")
                    )
                })?
            }
            Value::Array(items) => {
                let len = items.len();
                let index: usize = key.parse().map_err(|_| {
                    anyhow!("--set {path}: {here} is a list; `{key}` is not an index")
                })?;
                items.get_mut(index).ok_or_else(|| {
                    anyhow!("--set {path}: {here} has {len} entries, no index {index}")
                })?
            }
            _ => bail!(
                "--set {path}: {here} is a value, not a struct or list; `{key}` cannot follow it"
            ),
        };
        walked.push(key);
    }
    *node = value;
    serde_json::from_value(tree).map_err(|e| {
        // The field's wants, without serde's "invalid type: string …" for a
        // bare word that was read as text.
        let wants = e
            .to_string()
            .split_once("expected ")
            .map_or_else(|| e.to_string(), |(_, w)| format!("expected {w}"));
        if as_text {
            anyhow!(
                "--set {path}={raw}: `{}` is not a value `{path}` takes ({wants}); values are \
                 JSON: a number, true/false, \"text\", [a, list] or {{\"Variant\": {{…}}}}",
                raw.trim()
            )
        } else {
            anyhow!("--set {path}={raw}: not a value `{path}` takes: {e}")
        }
    })
}

/// The dot paths of the fields in which `b` differs from `a` (leaves of
/// their serialised trees), in order.
pub fn differences(a: &Case, b: &Case) -> Result<Vec<String>> {
    fn walk(a: &Value, b: &Value, path: &str, out: &mut Vec<String>) {
        match (a, b) {
            (Value::Object(x), Value::Object(y)) => {
                for (k, va) in x {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    match y.get(k) {
                        Some(vb) => walk(va, vb, &p, out),
                        None => out.push(p),
                    }
                }
                for k in y.keys().filter(|k| !x.contains_key(*k)) {
                    out.push(format!("{path}.{k}"));
                }
            }
            (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
                for (i, (va, vb)) in x.iter().zip(y).enumerate() {
                    walk(va, vb, &format!("{path}.{i}"), out);
                }
            }
            _ if a != b => out.push(format!("{path} ({a} → {b})")),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(
        &serde_json::to_value(a)?,
        &serde_json::to_value(b)?,
        "",
        &mut out,
    );
    Ok(out)
}
