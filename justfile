# wavesph task runner: `cargo install just`, then `just <recipe>`.

# List the recipes.
default:
    @just --list

# Run a case by name (from cases/) or path, in release mode: `just run wedge --dx 0.004`.
run CASE *ARGS:
    cargo run --release -p sph-cli -- {{CASE}} {{ARGS}}

# The test suite, as CI runs it.
test:
    cargo test --workspace

# Criterion benchmarks (release profile). Results land in target/criterion.
bench *ARGS:
    cargo bench --workspace {{ARGS}}

# Long validation runs; they write their figures into docs/validation.md.
validate TIER="quick":
    validation/run {{TIER}}

# Formatting and clippy, warnings as errors.
lint:
    cargo fmt --all -- --check
    cargo clippy --workspace --all-targets -- -D warnings

# A bundled response sweep, published into docs/validation.md: `just sweep barge-roll quick`.
sweep NAME TIER="quick" *ARGS:
    validation/sweep.sh {{NAME}} {{TIER}} {{ARGS}}

# `sph-cli check`'s cost estimate against real runs, a table for docs/performance.md: `just check-cost full`.
check-cost TIER="quick":
    validation/check-cost.sh {{TIER}}
