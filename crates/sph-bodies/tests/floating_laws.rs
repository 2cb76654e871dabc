//! Every force law floats a hull at its design draught in the wave flume's
//! scheme (Wendland C2 at h = 2 dx, the hydrostatic Shepard filter,
//! `Pressure` tank walls), and its keel gauge is quiet in still water
//! (issue 40, items 2, 3 and 5, at a coarse resolution). The paper's
//! resolutions are `validation/floating.sh` (docs/validation.md).

use sph_bodies::force_law::Eq17Acceleration;
use sph_bodies::still_float::{Scheme, StillFloat, StillFloatResult, mean_std};
use sph_bodies::{Dof, ForceLaw};

/// Spacing: 5 spacings per draught, the coarse end of what floats a hull.
const DX: f64 = 0.02;
const DRAUGHT: f64 = 0.1;

fn float(law: ForceLaw) -> StillFloatResult {
    StillFloat {
        dx: DX,
        beam: 0.3,
        height: 0.2,
        bilge_radius: 0.0,
        draught: DRAUGHT,
        kg: 0.06,
        gyradius: 0.105,
        depth: 0.4,
        dof: Dof::Heave,
        law,
        // The rule of docs/bodies.md for the repulsive laws.
        alpha: None,
        scheme: Scheme::Flume,
        c0: 20.0,
        // Damps the settling so that 1 s of it is enough; statics do not
        // depend on it.
        viscosity: sph_bodies::fluid::Viscosity::Artificial { alpha: 0.1 },
    }
    .run(2.0, 1.0)
    .unwrap()
}

/// Draught within `0.2 dx` of the design (4% at 5 spacings) for every law
/// that keeps statics (measured: `Pressure` −1.4%, unmodified +2.5%,
/// relative +3.5%; at dx = 0.01 m −0.5%, +1.2% and +1.5%, so the error
/// is about 0.1–0.2 dx and falls with dx). The printed Eq. 17 loads the
/// hull with the weight of the water within 2h of it on every side, so it
/// floats deeper than its own relative form (measured +8.6%): that is
/// asserted, so that a change of the printed form shows. The keel gauge's
/// standard deviation is below issue 40's 2% of ρgT for every law that
/// keeps statics (measured 0.7–0.9%); the printed form's is 2.6%, a failure
/// of issue 40's check that docs/validation.md publishes, held here to 4%
/// so that a change shows.
#[test]
fn every_law_floats_at_its_draught_with_a_quiet_keel_gauge() {
    let rgt = 1000.0 * 9.81 * DRAUGHT;
    let laws = [
        ("pressure", ForceLaw::Pressure),
        ("unmodified", ForceLaw::Unmodified),
        ("modified-relative", ForceLaw::modified_relative(1.1)),
        (
            "modified-relative-consistent",
            ForceLaw::ModifiedRelative {
                phi: 1.1,
                acceleration: Eq17Acceleration::Consistent,
            },
        ),
        ("modified-as-printed", ForceLaw::modified(1.1)),
    ];
    let mut draughts = Vec::new();
    for (name, law) in laws {
        let r = float(law);
        let (t, _) = mean_std(&r.draught);
        let (p, sp) = mean_std(&r.keel_pressure);
        let err = t / DRAUGHT - 1.0;
        println!(
            "{name}: draught {t:.5} m ({:+.2}%), keel gauge {p:.0} Pa, std {sp:.1} Pa ({:.2}% of ρgT)",
            100.0 * err,
            100.0 * sp / rgt
        );
        assert!(r.draught.len() > 10 && r.keel_pressure.len() > 10, "{name}");
        let printed = matches!(law, ForceLaw::ModifiedAsPrinted { .. });
        let quiet = if printed { 0.04 } else { 0.02 };
        assert!(sp < quiet * rgt, "{name}: keel gauge std {sp:.1} Pa");
        if !printed {
            assert!(
                (t - DRAUGHT).abs() < 0.2 * DX,
                "{name}: draught {t:.5} m against {DRAUGHT}"
            );
        }
        draughts.push(t);
    }
    let (relative, printed) = (draughts[2], draughts[4]);
    assert!(
        printed > relative + 0.05 * DX,
        "the printed Eq. 17 should float deeper than the relative form: {printed:.5} against {relative:.5}"
    );
}
