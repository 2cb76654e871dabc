//! The Markdown report and the asserted checks.

/// One asserted comparison: `value` must lie within `[lo, hi]`.
#[derive(Debug, Clone)]
pub struct Check {
    /// What is compared.
    pub what: String,
    /// The measured value.
    pub value: f64,
    /// Lower bound (inclusive).
    pub lo: f64,
    /// Upper bound (inclusive).
    pub hi: f64,
    /// Why the bounds are what they are.
    pub why: String,
}

impl Check {
    /// `value <= hi`.
    pub fn at_most(what: impl Into<String>, value: f64, hi: f64, why: impl Into<String>) -> Self {
        Self {
            what: what.into(),
            value,
            lo: f64::NEG_INFINITY,
            hi,
            why: why.into(),
        }
    }

    /// `lo <= value <= hi`.
    pub fn within(
        what: impl Into<String>,
        value: f64,
        (lo, hi): (f64, f64),
        why: impl Into<String>,
    ) -> Self {
        Self {
            what: what.into(),
            value,
            lo,
            hi,
            why: why.into(),
        }
    }

    /// A run that did not complete (a blow-up): always a failure, with the
    /// error as its reason.
    pub fn completed(what: impl Into<String>, error: &anyhow::Error) -> Self {
        Self::within(
            what,
            f64::NAN,
            (1.0, 1.0),
            format!("the run must complete: {error:#}"),
        )
    }

    /// Whether it holds (a NaN never does).
    pub fn passed(&self) -> bool {
        self.value >= self.lo && self.value <= self.hi
    }

    fn bounds(&self) -> String {
        match (self.lo.is_finite(), self.hi.is_finite()) {
            (true, true) => format!("[{}, {}]", fmt(self.lo), fmt(self.hi)),
            (false, true) => format!("≤ {}", fmt(self.hi)),
            (true, false) => format!("≥ {}", fmt(self.lo)),
            (false, false) => "any".into(),
        }
    }
}

/// A number for a table: 4 significant digits.
pub fn fmt(v: f64) -> String {
    if v.is_nan() {
        // No value: a theory past its range (Wagner after the chines wet).
        return "–".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        let digits = if a == 0.0 {
            0
        } else {
            (3 - a.log10().floor() as i32).max(0) as usize
        };
        format!("{v:.digits$}")
    }
}

/// A Markdown table.
pub fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut s = format!("| {} |\n", header.join(" | "));
    s += &format!("|{}\n", "---|".repeat(header.len()));
    for r in rows {
        s += &format!("| {} |\n", r.join(" | "));
    }
    s
}

/// The checks as a table with a pass/FAIL column.
pub fn checks_table(checks: &[Check]) -> String {
    let rows: Vec<Vec<String>> = checks
        .iter()
        .map(|c| {
            vec![
                c.what.clone(),
                fmt(c.value),
                c.bounds(),
                if c.passed() { "pass" } else { "**FAIL**" }.into(),
                c.why.clone(),
            ]
        })
        .collect();
    table(
        &[
            "check",
            "measured",
            "allowed",
            "result",
            "why this tolerance",
        ],
        &rows,
    )
}

/// Max and RMS of `|a − b|` over pairs.
pub fn max_rms(errors: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut max, mut sum, mut n) = (0.0f64, 0.0, 0usize);
    for e in errors {
        max = max.max(e.abs());
        sum += e * e;
        n += 1;
    }
    (max, (sum / n.max(1) as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nan_fails_and_bounds_are_inclusive() {
        let blew_up = Check::completed("run", &anyhow::anyhow!("particle 7 left the domain"));
        assert!(!blew_up.passed() && blew_up.why.contains("particle 7 left the domain"));
        assert!(!Check::at_most("x", f64::NAN, 1.0, "").passed());
        assert!(Check::at_most("x", 1.0, 1.0, "").passed());
        assert!(Check::within("x", 0.5, (0.5, 0.6), "").passed());
        assert!(!Check::within("x", 0.61, (0.5, 0.6), "").passed());
    }

    #[test]
    fn max_and_rms_of_known_errors() {
        let (max, rms) = max_rms([3.0, -4.0].into_iter());
        assert_eq!(max, 4.0);
        assert!((rms - (12.5f64).sqrt()).abs() < 1e-15);
    }
}
