//! Reading a case: from a name or a path, with errors that say where.

use super::Case;
use std::fmt;
use std::path::{Path, PathBuf};

/// A case file that cannot be used, located as precisely as we can.
#[derive(Debug)]
pub struct CaseError {
    /// The file.
    pub file: PathBuf,
    /// 1-based line and column, where known.
    pub position: Option<(usize, usize)>,
    /// The field at fault, where known (`fluid.dx`).
    pub field: Option<String>,
    /// What is wrong.
    pub message: String,
}

/// How a case file is named in messages: a bundled case as
/// `cases/<name>.ron`, not by the folder it was built in; any
/// other file by its path as given.
pub fn shown(file: &Path) -> String {
    let bundled = crate::cases_dir().canonicalize().ok().and_then(|dir| {
        let full = file.canonicalize().ok()?;
        let rel = full.strip_prefix(&dir).ok()?.to_path_buf();
        Some(format!("cases/{}", rel.display()))
    });
    bundled.unwrap_or_else(|| file.display().to_string())
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", shown(&self.file))?;
        if let Some((line, col)) = self.position {
            write!(f, ":{line}:{col}")?;
        }
        write!(f, ": ")?;
        if let Some(field) = &self.field {
            write!(f, "field `{field}`: ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for CaseError {}

/// The names of the bundled cases in `dir`.
pub fn known_cases(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "ron") {
                Some(p.file_stem()?.to_string_lossy().into_owned())
            } else {
                None
            }
        })
        .collect();
    names.sort();
    names
}

/// A case name in `cases_dir` or a path to a file.
pub fn find_case(name_or_path: &str, cases_dir: &Path) -> Result<PathBuf, String> {
    let as_path = Path::new(name_or_path);
    if as_path.is_file() {
        return Ok(as_path.to_path_buf());
    }
    let bundled = cases_dir.join(format!("{name_or_path}.ron"));
    if bundled.is_file() {
        return Ok(bundled);
    }
    Err(format!(
        "no case `{name_or_path}`: not a file, and not one of the bundled cases in {}: {}",
        cases_dir.display(),
        known_cases(cases_dir).join(", ")
    ))
}

/// Reads and checks a case file.
pub fn load_case_file(path: &Path) -> Result<(Case, String), CaseError> {
    let (case, text) = load_unchecked(path)?;
    check_case(&case, &text, path)?;
    Ok((case, text))
}

/// Reads a case file without checking its values, so that command-line
/// overrides can fix them first; [`check_case`] checks them after.
pub fn load_unchecked(path: &Path) -> Result<(Case, String), CaseError> {
    let text = std::fs::read_to_string(path).map_err(|e| CaseError {
        file: path.to_path_buf(),
        position: None,
        field: None,
        message: format!("cannot read it: {e}"),
    })?;
    let case = parse_unchecked(&text, path)?;
    Ok((case, text))
}

/// Checks a case's values ([`super::build::check`]); the error names the
/// field and, where it appears in `text`, its line and column in `file`.
pub fn check_case(case: &Case, text: &str, file: &Path) -> Result<(), CaseError> {
    super::build::check(case).map_err(|(field, message)| CaseError {
        file: file.to_path_buf(),
        position: field_position(text, &field),
        field: Some(field),
        message,
    })
}

/// Parses and checks case text; `file` names it in errors.
pub fn parse_case(text: &str, file: &Path) -> Result<Case, CaseError> {
    let case = parse_unchecked(text, file)?;
    check_case(&case, text, file)?;
    Ok(case)
}

/// Parses case text into its types, without checking the values.
fn parse_unchecked(text: &str, file: &Path) -> Result<Case, CaseError> {
    let case: Case = ron::from_str(text).map_err(|e| {
        let field = match &e.code {
            ron::error::Error::NoSuchStructField { found, outer, .. } => Some(
                outer
                    .as_ref()
                    .map_or(found.clone(), |o| format!("{o}.{found}")),
            ),
            ron::error::Error::MissingStructField { field, outer } => Some(
                outer
                    .as_ref()
                    .map_or(field.to_string(), |o| format!("{o}.{field}")),
            ),
            _ => field_before(text, e.span.start.line, e.span.start.col),
        };
        CaseError {
            file: file.to_path_buf(),
            position: Some((e.span.start.line, e.span.start.col)),
            field,
            message: e.code.to_string(),
        }
    })?;
    Ok(case)
}

/// The name of the field whose value starts at (line, col): the last
/// `name:` before that position.
fn field_before(text: &str, line: usize, col: usize) -> Option<String> {
    let mut before = String::new();
    for (i, l) in text.lines().enumerate().take(line) {
        if i + 1 == line {
            before.push_str(&l.chars().take(col.saturating_sub(1)).collect::<String>());
        } else {
            before.push_str(l);
            before.push('\n');
        }
    }
    let colon = before.rfind(':')?;
    let name: String = before[..colon]
        .chars()
        .rev()
        .skip_while(|c| c.is_whitespace())
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    (!name.is_empty()).then_some(name)
}

/// Where a field's last path segment first appears as `name:` in the text.
fn field_position(text: &str, field: &str) -> Option<(usize, usize)> {
    let key = field.rsplit('.').next()?.split('[').next()?;
    let needle = format!("{key}:");
    text.lines().enumerate().find_map(|(i, line)| {
        let col = line.find(&needle)?;
        let before = line[..col].chars().last();
        (before.is_none_or(|c| !c.is_alphanumeric() && c != '_')).then_some((i + 1, col + 1))
    })
}
