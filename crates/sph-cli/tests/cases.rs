//! Every bundled case parses and checks; bad case files give errors that
//! name the file, the line and column, and the field, and never panic.

use sph_cli::case::{find_case, known_cases, load_case_file, parse_case};
use sph_cli::cases_dir;
use std::path::Path;

#[test]
fn every_bundled_case_parses_and_checks() {
    let names = known_cases(&cases_dir());
    for required in ["tank", "dambreak", "wedge", "demo"] {
        assert!(
            names.iter().any(|n| n == required),
            "cases/{required}.ron is missing"
        );
    }
    for name in names {
        let path = cases_dir().join(format!("{name}.ron"));
        let (case, _) = load_case_file(&path).unwrap_or_else(|e| panic!("{e}"));
        sph_cli::case::build(&case).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

const GOOD: &str = r#"Case(
    name: "t",
    domain: (min: (-0.05, -0.05), max: (0.45, 0.4)),
    fluid: (dx: 0.01, c0: 20.0),
    fill: [(min: (0.0, 0.0), max: (0.1, 0.2))],
    bodies: [
        (name: "tank", shape: Box(min: (0.0, 0.0), max: (0.4, 0.35)), motion: Fixed, surface: SolidOutside),
    ],
    time: (end: 0.1, output_interval: 0.02),
)"#;

fn error_of(text: &str) -> String {
    parse_case(text, Path::new("bad.ron"))
        .expect_err("should be rejected")
        .to_string()
}

#[test]
fn the_reference_case_is_good() {
    parse_case(GOOD, Path::new("good.ron")).unwrap();
}

#[test]
fn unknown_field_is_named_with_its_place() {
    let e = error_of(&GOOD.replace("c0: 20.0", "c0: 20.0, sound: 3.0"));
    assert!(e.starts_with("bad.ron:4:"), "{e}");
    assert!(e.contains("sound"), "{e}");
}

#[test]
fn missing_field_is_named() {
    let e = error_of(&GOOD.replace("    time: (end: 0.1, output_interval: 0.02),\n", ""));
    assert!(e.contains("bad.ron:") && e.contains("time"), "{e}");
}

#[test]
fn wrong_type_is_located() {
    let e = error_of(&GOOD.replace("dx: 0.01", "dx: \"fine\""));
    assert!(
        e.starts_with("bad.ron:4:") && e.contains("field `dx`"),
        "{e}"
    );
}

#[test]
fn zero_or_negative_dx_is_rejected() {
    for bad in ["dx: 0.0", "dx: -0.01"] {
        let e = error_of(&GOOD.replace("dx: 0.01", bad));
        assert!(
            e.contains("bad.ron:4:") && e.contains("field `fluid.dx`"),
            "{e}"
        );
    }
}

#[test]
fn a_repulsion_kernel_wider_than_the_fluids_is_rejected() {
    let case = GOOD.replace(
        "    fill:",
        "    boundary: (repulsion_h_over_dx: Some(2.0)),\n    fill:",
    );
    let e = error_of(&case);
    assert!(
        e.starts_with("bad.ron:5:")
            && e.contains("field `boundary.repulsion_h_over_dx`")
            && e.contains("at most"),
        "{e}"
    );
    let ok = case.replace("Some(2.0)", "Some(1.0)");
    parse_case(&ok, Path::new("good.ron")).unwrap();
}

#[test]
fn fluid_outside_the_domain_is_rejected() {
    let e = error_of(&GOOD.replace("max: (0.1, 0.2))]", "max: (0.1, 0.5))]"));
    assert!(
        e.contains("field `fill[0]`") && e.contains("outside the domain"),
        "{e}"
    );
}

#[test]
fn body_overlapping_a_wall_is_rejected() {
    let text = GOOD.replace(
        "surface: SolidOutside),",
        "surface: SolidOutside),\n        (name: \"box\", shape: Box(min: (0.35, 0.1), max: (0.45, 0.2)), motion: Heave, mass: 1.0),",
    );
    let e = error_of(&text);
    assert!(
        e.contains("bodies[1].shape") && e.contains("overlaps the fixed wall `tank`"),
        "{e}"
    );
}

#[test]
fn pressure_walls_need_rows_to_fill_the_kernel_and_no_dynamics() {
    let thin = GOOD.replace(
        "motion: Fixed, surface: SolidOutside)",
        "motion: Fixed, force_law: Pressure, surface: SolidOutside)",
    );
    let e = error_of(&thin);
    assert!(
        e.contains("bodies[0].layers") && e.contains("at least 3"),
        "{e}"
    );
    parse_case(
        &thin.replace(
            "surface: SolidOutside)",
            "surface: SolidOutside, layers: 3)",
        ),
        Path::new("good.ron"),
    )
    .unwrap();
    // A wider kernel reaches further into the wall: at h = 2 dx its support
    // is 4 dx, which three rows (to 2.5 dx behind the wall) do not fill.
    let wide = thin
        .replace("dx: 0.01, c0: 20.0", "dx: 0.01, c0: 20.0, h_over_dx: 2.0")
        .replace(
            "surface: SolidOutside)",
            "surface: SolidOutside, layers: 3)",
        );
    let e = error_of(&wide);
    assert!(
        e.contains("bodies[0].layers") && e.contains("at least 4") && e.contains("4.00 dx"),
        "{e}"
    );
    parse_case(
        &wide.replace("layers: 3)", "layers: 4)"),
        Path::new("good.ron"),
    )
    .unwrap();
    let floating = GOOD.replace(
        "surface: SolidOutside),",
        "surface: SolidOutside),\n        (name: \"box\", shape: Box(min: (0.15, 0.25), max: (0.25, 0.3)), motion: Heave, mass: 1.0, force_law: Pressure, surface: SolidInside, layers: 3),",
    );
    // A floating body may carry the fluid's pressure too, with the same
    // rows as a wall: 2 rows are refused, 3 (h = 1.33 dx) accepted.
    parse_case(&floating, Path::new("good.ron")).unwrap();
    let e = error_of(&floating.replace("SolidInside, layers: 3", "SolidInside, layers: 2"));
    assert!(
        e.contains("bodies[1].layers") && e.contains("at least 3"),
        "{e}"
    );
}

#[test]
fn a_density_floor_outside_zero_to_one_is_rejected() {
    for bad in ["0.0", "1.0", "-0.5", "NaN"] {
        let text = GOOD.replace("c0: 20.0", &format!("c0: 20.0, density_floor: Some({bad})"));
        let e = error_of(&text);
        assert!(
            e.contains("bad.ron:4:") && e.contains("field `fluid.density_floor`"),
            "{bad}: {e}"
        );
    }
    let good = GOOD.replace("c0: 20.0", "c0: 20.0, density_floor: Some(0.7)");
    parse_case(&good, Path::new("good.ron")).unwrap();
}

#[test]
fn nan_is_rejected() {
    let e = error_of(&GOOD.replace("c0: 20.0", "c0: NaN"));
    assert!(
        e.contains("field `fluid.c0`") && e.contains("bad.ron:4:"),
        "{e}"
    );
}

#[test]
fn unknown_case_name_lists_the_known_ones() {
    let e = find_case("no-such-case", &cases_dir()).unwrap_err();
    assert!(
        e.contains("no-such-case") && e.contains("wedge") && e.contains("dambreak"),
        "{e}"
    );
}

#[test]
fn set_with_a_path_that_does_not_exist_is_an_error() {
    let case = parse_case(GOOD, Path::new("good.ron")).unwrap();
    let e = sph_cli::overrides::apply_set(&case, "fluid.sound=3")
        .unwrap_err()
        .to_string();
    assert!(e.contains("no field `sound`") && e.contains("c0"), "{e}");
    let e = sph_cli::overrides::apply_set(&case, "bodies.7.mass=3")
        .unwrap_err()
        .to_string();
    assert!(e.contains("no index 7"), "{e}");
    let ok = sph_cli::overrides::apply_set(&case, "fluid.c0=33").unwrap();
    assert_eq!(ok.fluid.c0, 33.0);
    let law = sph_cli::overrides::apply_set(&case, "bodies.0.force_law=\"Unmodified\"").unwrap();
    assert_eq!(law.bodies[0].force_law, sph_waves_law());
}

fn sph_waves_law() -> sph_cli::waves::bodies::ForceLaw {
    sph_cli::waves::bodies::ForceLaw::Unmodified
}

/// Eq. 17's `a_i` is a field of the modified law; left out, it is the
/// previous evaluation's, and a misspelt choice names the field's line.
#[test]
fn the_modified_laws_acceleration_is_a_case_field() {
    use sph_cli::waves::bodies::ForceLaw;
    use sph_cli::waves::bodies::force_law::Eq17Acceleration;
    let with = |law: &str| {
        GOOD.replace(
            "motion: Fixed, surface: SolidOutside)",
            &format!("motion: Fixed, force_law: {law}, surface: SolidOutside)"),
        )
    };
    let law_of = |text: &str| parse_case(text, Path::new("good.ron")).unwrap().bodies[0].force_law;
    assert_eq!(law_of(&with("Modified(phi: 1.2)")), ForceLaw::modified(1.2));
    assert_eq!(
        law_of(&with("Modified(phi: 1.2, acceleration: Consistent)")),
        ForceLaw::ModifiedAsPrinted {
            phi: 1.2,
            acceleration: Eq17Acceleration::Consistent
        }
    );
    // `Modified` is the printed form's old name; both read the same.
    assert_eq!(
        law_of(&with("ModifiedAsPrinted(phi: 1.2)")),
        ForceLaw::modified(1.2)
    );
    assert_eq!(
        law_of(&with(
            "ModifiedRelative(phi: 1.1, acceleration: Consistent)"
        )),
        ForceLaw::ModifiedRelative {
            phi: 1.1,
            acceleration: Eq17Acceleration::Consistent
        }
    );
    let e = error_of(&with("Modified(phi: 1.2, acceleration: Current)"));
    assert!(e.contains("bad.ron:7:") && e.contains("Current"), "{e}");
}
