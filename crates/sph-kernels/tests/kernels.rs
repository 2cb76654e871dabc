//! The kernels against their defining properties.

use approx::assert_relative_eq;
use sph_kernels::{CubicSpline, DVec2, Kernel, WendlandC2, WendlandQuintic1D};
use std::f64::consts::PI;

const H: f64 = 0.0133;

/// 8-point Gauss–Legendre nodes and weights on [-1, 1].
const GL8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

/// ∫_a^b f by composite 8-point Gauss–Legendre on `pieces` sub-intervals.
fn gauss(f: impl Fn(f64) -> f64, a: f64, b: f64, pieces: usize) -> f64 {
    let w = (b - a) / pieces as f64;
    (0..pieces)
        .map(|k| {
            let (lo, hi) = (a + k as f64 * w, a + (k + 1) as f64 * w);
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            GL8.iter()
                .map(|&(x, wt)| wt * f(mid + half * x))
                .sum::<f64>()
                * half
        })
        .sum()
}

/// Object-safe view of a kernel, so one test loops over all of them.
trait Radial {
    fn w(&self, r: f64) -> f64;
    fn dw(&self, r: f64) -> f64;
    fn wdw(&self, r: f64) -> (f64, f64);
    fn wdw32(&self, r: f32) -> (f32, f32);
    fn support(&self) -> f64;
}

impl<K: Kernel> Radial for K {
    fn w(&self, r: f64) -> f64 {
        self.value(r)
    }
    fn dw(&self, r: f64) -> f64 {
        self.derivative(r)
    }
    fn wdw(&self, r: f64) -> (f64, f64) {
        self.value_and_derivative(r)
    }
    fn wdw32(&self, r: f32) -> (f32, f32) {
        self.value_and_derivative_lanes(r)
    }
    fn support(&self) -> f64 {
        self.support_radius()
    }
}

fn kernels() -> [(&'static str, Box<dyn Radial>); 2] {
    [
        ("cubic spline", Box::new(CubicSpline::new(H))),
        ("Wendland C2", Box::new(WendlandC2::new(H))),
    ]
}

/// Radial quadrature: 2π ∫ W(r) r dr, split at q = 1 where the cubic spline
/// changes piece. Each piece is a polynomial of degree ≤ 6 in r, so 8-point
/// Gauss–Legendre is exact up to rounding.
#[test]
fn kernels_integrate_to_one_radially() {
    for (name, k) in kernels() {
        let f = |r: f64| 2.0 * PI * r * k.w(r);
        let integral = gauss(f, 0.0, H, 4) + gauss(f, H, 2.0 * H, 4);
        assert!((integral - 1.0).abs() < 1e-6, "{name}: ∫W dA = {integral}");
    }
}

/// Cartesian tensor-product quadrature over the square [-2h, 2h]², which
/// does not know about the radial pieces: it checks the normalisation
/// constant α_d independently of the radial form. 200 × 200 panels resolve
/// the kinks of W'' at q = 1 and q = 2 well below 1e-6.
#[test]
fn kernels_integrate_to_one_on_a_cartesian_grid() {
    for (name, k) in kernels() {
        let r = k.support();
        let integral = gauss(
            |y| gauss(|x| k.w((x * x + y * y).sqrt()), -r, r, 200),
            -r,
            r,
            200,
        );
        assert!((integral - 1.0).abs() < 1e-6, "{name}: ∫W dA = {integral}");
    }
}

/// ∇W against a central difference of W in x and y, at radii that avoid the
/// piece joints, where the second derivative jumps.
#[test]
fn gradient_matches_finite_difference() {
    let c = CubicSpline::new(H);
    let w = WendlandC2::new(H);
    check_gradient(&c);
    check_gradient(&w);
}

fn check_gradient<K: Kernel>(k: &K) {
    let eps = 1e-7 * H;
    let scale = k.value(0.0) / H; // typical size of |∇W|
    for n in 1..40 {
        let q = 0.05 * n as f64 + 0.013;
        if (q - 1.0).abs() < 0.02 || q >= 2.0 {
            continue;
        }
        let angle = 0.7 * n as f64;
        let r = DVec2::new(angle.cos(), angle.sin()) * q * H;
        let grad = k.gradient(r, r.length());
        let w_at = |p: DVec2| k.value(p.length());
        let fd = DVec2::new(
            (w_at(r + DVec2::X * eps) - w_at(r - DVec2::X * eps)) / (2.0 * eps),
            (w_at(r + DVec2::Y * eps) - w_at(r - DVec2::Y * eps)) / (2.0 * eps),
        );
        assert!(
            (grad - fd).length() < 1e-6 * scale,
            "{k:?} at q = {q}: analytic {grad}, finite difference {fd}"
        );
    }
    assert_eq!(k.gradient(DVec2::ZERO, 0.0), DVec2::ZERO, "no self-force");
    // The fused evaluation agrees with the separate ones.
    for n in 0..=250 {
        let r = 0.01 * n as f64 * H;
        let (w, dw) = k.value_and_derivative(r);
        assert!(
            (w - k.value(r)).abs() <= 1e-12 * k.value(0.0),
            "{k:?}: W({r})"
        );
        assert!(
            (dw - k.derivative(r)).abs() <= 1e-12 * scale,
            "{k:?}: W′({r})"
        );
    }
}

#[test]
fn kernels_are_non_negative_with_support_exactly_two_h() {
    for (name, k) in kernels() {
        let (w, dw, support) = (|r| k.w(r), |r| k.dw(r), k.support());
        assert_eq!(support, 2.0 * H, "{name}");
        for n in 0..=4000 {
            let r = support * n as f64 / 4000.0;
            assert!(w(r) >= 0.0, "{name}: W({r}) < 0");
        }
        let below = support * (1.0 - 1e-6);
        assert!(w(below) > 0.0, "{name}: W vanishes before 2h");
        assert!(dw(below) < 0.0, "{name}: W' vanishes before 2h");
        for r in [
            support,
            support * (1.0 + 1e-12),
            1.5 * support,
            1e3 * support,
        ] {
            assert_eq!(w(r), 0.0, "{name}: W({r}) ≠ 0 beyond 2h");
            assert_eq!(dw(r), 0.0, "{name}: W'({r}) ≠ 0 beyond 2h");
            assert_eq!(k.wdw(r), (0.0, 0.0), "{name}: fused (W, W')({r}) ≠ 0");
        }
    }
}

/// The `f32` form is the `f64` one to single-precision rounding: both
/// evaluated at the same (`f32`) radius, `W` within 1e-6 W(0) and `W′`
/// within 1e-6 max|W′|. The polynomial takes about ten roundings of at most
/// half an `f32` ulp (6e-8) of its largest term each, so 1e-6 is a little
/// above the worst case; a wrong coefficient or piece is off by 1e-2 or more.
/// Beyond the support both are exactly zero, as the pair loop needs.
#[test]
fn f32_forms_equal_the_f64_ones_to_rounding() {
    for (name, k) in kernels() {
        let w0 = k.w(0.0);
        let dw_max = (0..=4000)
            .map(|n| k.dw(k.support() * n as f64 / 4000.0).abs())
            .fold(0.0, f64::max);
        let mut worst = (0.0f64, 0.0f64);
        for n in 0..=5000 {
            let r = (1.25 * k.support() * n as f64 / 5000.0) as f32;
            let (w, dw) = k.wdw(f64::from(r));
            let (w32, dw32) = k.wdw32(r);
            worst.0 = worst.0.max((f64::from(w32) - w).abs() / w0);
            worst.1 = worst.1.max((f64::from(dw32) - dw).abs() / dw_max);
            if f64::from(r) >= k.support() {
                assert_eq!((w32, dw32), (0.0, 0.0), "{name}: f32 form at {r}");
            }
        }
        assert!(worst.0 < 1e-6 && worst.1 < 1e-6, "{name}: {worst:?}");
        eprintln!("{name}: worst f32 error {worst:?}");
    }
}

/// W and W′ have the same limits from both sides of q = 1 and q = 2.
#[test]
fn kernels_are_continuous_at_joints() {
    let d = 1e-10 * H;
    for (name, k) in kernels() {
        let (w, dw) = (|r| k.w(r), |r| k.dw(r));
        let w_scale = w(0.0);
        let dw_scale = w_scale / H;
        for q in [1.0, 2.0] {
            let r = q * H;
            assert!(
                (w(r - d) - w(r + d)).abs() < 1e-8 * w_scale,
                "{name}: W jumps at q = {q}"
            );
            assert!(
                (w(r - d) - w(r)).abs() < 1e-8 * w_scale,
                "{name}: W(q = {q}) is not its limit"
            );
            assert!(
                (dw(r - d) - dw(r + d)).abs() < 1e-8 * dw_scale,
                "{name}: W′ jumps at q = {q}"
            );
        }
    }
}

#[test]
fn cubic_spline_has_the_papers_normalisation() {
    let c = CubicSpline::new(H);
    assert_relative_eq!(
        c.value(0.0),
        10.0 / (7.0 * PI * H * H),
        max_relative = 1e-15
    );
    // Eq. 6 at q = 1: α_d (1 − 3/2 + 3/4) = α_d / 4.
    assert_relative_eq!(
        c.value(H),
        10.0 / (7.0 * PI * H * H) / 4.0,
        max_relative = 1e-14
    );
}

#[test]
fn wendland_quintic_1d_matches_eq_15() {
    let k = WendlandQuintic1D::new(H);
    assert_eq!(WendlandQuintic1D::of_q(0.0), 1.0, "K(0) = 1");
    assert_eq!(WendlandQuintic1D::of_q(2.0), 0.0, "K(2) = 0");
    assert_eq!(WendlandQuintic1D::derivative_of_q(2.0), 0.0, "K′(2) = 0");
    assert_eq!(WendlandQuintic1D::derivative_of_q(0.0), 0.0, "K′(0) = 0");
    assert_eq!(k.value(2.0 * H), 0.0);
    assert_eq!(k.support_radius(), 2.0 * H);
    // K′ against a central difference, and K monotone on [0, 2].
    let eps = 1e-7;
    let mut prev = f64::INFINITY;
    for n in 1..200 {
        let q = 0.01 * n as f64;
        let fd =
            (WendlandQuintic1D::of_q(q + eps) - WendlandQuintic1D::of_q(q - eps)) / (2.0 * eps);
        assert!(
            (WendlandQuintic1D::derivative_of_q(q) - fd).abs() < 1e-7,
            "K′ wrong at q = {q}"
        );
        let v = WendlandQuintic1D::of_q(q);
        assert!(
            v < prev && v > 0.0,
            "K not positive and decreasing at q = {q}"
        );
        prev = v;
    }
    // One interior value by hand: q = 1 gives (1 + 5/2 + 2)·1⁵/32 = 5.5/32.
    assert_relative_eq!(k.value(H), 5.5 / 32.0, max_relative = 1e-15);
}
