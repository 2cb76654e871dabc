//! A sweep for someone else's scheduler: a Slurm job array, or one command
//! a line for GNU parallel or xargs. Each task runs one planned run by its
//! index (`sph-cli sweep --run-index I DIR`); `sph-cli sweep --collect DIR`
//! then builds the report.

use super::plan::Plan;
use std::path::Path;

/// Quotes `s` for a POSIX shell.
pub fn shell_quote(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// One line a run: `sph-cli sweep --run-index I --threads T DIR`.
pub fn command_list(plan: &Plan, exe: &str, dir: &Path, threads: usize) -> String {
    (0..plan.runs.len())
        .map(|i| {
            format!(
                "{} sweep --run-index {i} --threads {threads} {}\n",
                shell_quote(exe),
                shell_quote(&dir.display().to_string())
            )
        })
        .collect()
}

/// A Slurm job-array script: task `i` runs the plan's run `i` on
/// `threads` cores. Arguments after the script's name are passed to
/// `sph-cli` (`--dry-run` to print what a task would run).
pub fn slurm_script(plan: &Plan, exe: &str, dir: &Path, threads: usize) -> String {
    let n = plan.runs.len();
    let dir = shell_quote(&dir.display().to_string());
    format!(
        "#!/usr/bin/env bash\n\
         # The sweep of `{case}` ({n} runs), one run per array task.\n\
         # Submit: sbatch {dir}/sweep.slurm; then: sph-cli sweep --collect {dir}\n\
         #SBATCH --job-name=wavesph-{case}\n\
         #SBATCH --array=0-{last}\n\
         #SBATCH --cpus-per-task={threads}\n\
         #SBATCH --output={dir}/slurm-%A_%a.out\n\
         set -euo pipefail\n\
         : \"${{SLURM_ARRAY_TASK_ID:?run this script with sbatch, or set SLURM_ARRAY_TASK_ID}}\"\n\
         SPH_CLI=\"${{SPH_CLI:-{exe}}}\"\n\
         exec \"$SPH_CLI\" sweep --run-index \"$SLURM_ARRAY_TASK_ID\" \
         --threads \"${{SLURM_CPUS_PER_TASK:-{threads}}}\" \"$@\" {dir}\n",
        case = plan.case,
        last = n.saturating_sub(1),
        exe = double_quoted(exe),
    )
}

/// `s` escaped for the inside of a double-quoted shell word.
fn double_quoted(s: &str) -> String {
    s.chars()
        .flat_map(|c| match c {
            '"' | '$' | '`' | '\\' => vec!['\\', c],
            c => vec![c],
        })
        .collect()
}
