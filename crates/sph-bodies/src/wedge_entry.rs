//! Momentum theory for a 2D wedge dropped on calm water (the reference for
//! the paper's Section 4.2), from touch-down until the chine wets.
//!
//! A wedge of deadrise β, mass M per metre and keel penetration ζ below the
//! undisturbed surface wets a half-width `c = k ζ / tan β`: `k = 1` for von
//! Kármán (no pile-up) and `k = π/2` for Wagner (the water piles up along
//! the face). Its added mass is that of a flat plate of width 2c,
//! `m_a = ½ π ρ c²` ([`added_mass`]). With down positive and the
//! hydrostatic buoyancy of the submerged triangle `ρ g ζ²/tan β`, the
//! momentum of wedge and entrained water obeys
//!
//! `d/dt [(M + m_a) V] = M g − ρ g ζ² / tan β`,  `dζ/dt = V`
//!
//! ([`EntryTheory::rates`]), integrated here with RK4. The deceleration is
//! `a = (dP/dt − V dm_a/dt)/(M + m_a)` with `dm_a/dt = π ρ c k V / tan β`.
//! The theory holds until `c` reaches the half-width: `ζ = B tan β / (2k)`.

use std::f64::consts::PI;

/// How the wetted half-width follows the penetration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wetting {
    /// `c = ζ / tan β` (von Kármán 1929).
    VonKarman,
    /// `c = (π/2) ζ / tan β` (Wagner 1932).
    Wagner,
}

impl Wetting {
    /// The factor `k` in `c = k ζ / tan β`.
    pub fn factor(self) -> f64 {
        match self {
            Self::VonKarman => 1.0,
            Self::Wagner => 0.5 * PI,
        }
    }
}

/// A wedge entry problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EntryTheory {
    /// Deadrise angle β, rad.
    pub deadrise: f64,
    /// Full width B at the chines, m.
    pub width: f64,
    /// Mass per metre, kg/m.
    pub mass: f64,
    /// Water density, kg/m³.
    pub rho: f64,
    /// Gravity, m/s² (0 for the classical, gravity-free theory).
    pub g: f64,
    /// Wetting model.
    pub wetting: Wetting,
}

/// One instant of the theory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EntryState {
    /// Time since touch-down, s.
    pub t: f64,
    /// Keel penetration, m (down positive).
    pub depth: f64,
    /// Downward velocity, m/s.
    pub velocity: f64,
    /// Downward acceleration, m/s² (negative while the water decelerates it).
    pub acceleration: f64,
    /// Wetted half-width c, m.
    pub half_width: f64,
}

/// The added mass per metre of a flat plate of half-width `c`,
/// `m_a = ½ π ρ c²` (von Kármán 1929).
pub fn added_mass(rho: f64, c: f64) -> f64 {
    0.5 * PI * rho * c * c
}

/// Wagner's peak pressure on a wedge entering at speed `v`:
/// `p = ½ ρ V² π² / (4 tan² β)`, Pa, at the spray root.
pub fn wagner_peak_pressure(rho: f64, v: f64, deadrise: f64) -> f64 {
    0.5 * rho * v * v * PI * PI / (4.0 * deadrise.tan().powi(2))
}

impl EntryTheory {
    /// Wetted half-width at penetration `depth`.
    pub fn half_width(&self, depth: f64) -> f64 {
        self.wetting.factor() * depth.max(0.0) / self.deadrise.tan()
    }

    /// The penetration at which the chines wet, `B tan β / (2k)`.
    pub fn chine_depth(&self) -> f64 {
        0.5 * self.width * self.deadrise.tan() / self.wetting.factor()
    }

    /// The penetration at which the wetted half-width reaches `c`.
    pub fn depth_at_half_width(&self, c: f64) -> f64 {
        c * self.deadrise.tan() / self.wetting.factor()
    }

    /// The rates `(dζ/dt, dP/dt)` and the velocity at state (ζ, P), with
    /// `P = (M + m_a) V`.
    pub fn rates(&self, depth: f64, momentum: f64) -> (f64, f64, f64) {
        let m = self.mass + added_mass(self.rho, self.half_width(depth));
        let v = momentum / m;
        let buoyancy = self.rho * self.g * depth.max(0.0).powi(2) / self.deadrise.tan();
        (v, self.mass * self.g - buoyancy, v)
    }

    fn state(&self, t: f64, depth: f64, momentum: f64) -> EntryState {
        let c = self.half_width(depth);
        let (_, dp, v) = self.rates(depth, momentum);
        let k = self.wetting.factor();
        let dma = PI * self.rho * c * k * v / self.deadrise.tan();
        let m = self.mass + added_mass(self.rho, c);
        EntryState {
            t,
            depth,
            velocity: v,
            acceleration: (dp - v * dma) / m,
            half_width: c,
        }
    }

    /// The entry from touch-down at speed `v0` (down positive), sampled every
    /// `dt` until the chines wet or `t_end`, whichever is first. RK4 on
    /// (ζ, P); the last sample is at the chine-wetting time (to within dt).
    pub fn solve(&self, v0: f64, dt: f64, t_end: f64) -> Vec<EntryState> {
        let (mut t, mut z, mut p) = (0.0, 0.0, self.mass * v0);
        let chine = self.chine_depth();
        let mut out = vec![self.state(t, z, p)];
        let f = |z: f64, p: f64| {
            let (dz, dp, _) = self.rates(z, p);
            (dz, dp)
        };
        while t < t_end && z < chine {
            let (k1z, k1p) = f(z, p);
            let (k2z, k2p) = f(z + 0.5 * dt * k1z, p + 0.5 * dt * k1p);
            let (k3z, k3p) = f(z + 0.5 * dt * k2z, p + 0.5 * dt * k2p);
            let (k4z, k4p) = f(z + dt * k3z, p + dt * k3p);
            z += dt / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z);
            p += dt / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
            t += dt;
            out.push(self.state(t, z, p));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn wedge(wetting: Wetting, g: f64) -> EntryTheory {
        EntryTheory {
            deadrise: 10f64.to_radians(),
            width: 0.6,
            mass: 60.0,
            rho: 1000.0,
            g,
            wetting,
        }
    }

    #[test]
    fn without_gravity_momentum_is_conserved_and_depth_solves_the_cubic() {
        // (M + ½πρ k² ζ²/tan²β) V = M V0 integrates to
        // M ζ + ½πρ k² ζ³ / (3 tan²β) = M V0 t: check the RK4 path against it.
        for wetting in [Wetting::VonKarman, Wetting::Wagner] {
            let th = wedge(wetting, 0.0);
            let path = th.solve(1.83, 1e-5, 1.0);
            let k2 = wetting.factor().powi(2);
            let tan2 = th.deadrise.tan().powi(2);
            for s in path.iter().step_by(200) {
                let m_total = th.mass + added_mass(th.rho, s.half_width);
                assert_relative_eq!(m_total * s.velocity, th.mass * 1.83, max_relative = 1e-10);
                let lhs =
                    th.mass * s.depth + 0.5 * PI * th.rho * k2 * s.depth.powi(3) / (3.0 * tan2);
                assert_relative_eq!(
                    lhs,
                    th.mass * 1.83 * s.t,
                    max_relative = 1e-8,
                    epsilon = 1e-12
                );
            }
            let last = path.last().unwrap();
            assert!((last.depth - th.chine_depth()).abs() < 1.83 * 1e-5 * 1.01);
        }
    }

    #[test]
    fn the_deceleration_is_the_derivative_of_the_velocity() {
        let th = wedge(Wetting::Wagner, 9.81);
        let path = th.solve(1.83, 1e-5, 1.0);
        for w in path.windows(3).step_by(300) {
            let fd = (w[2].velocity - w[0].velocity) / (w[2].t - w[0].t);
            assert_relative_eq!(w[1].acceleration, fd, max_relative = 1e-5, epsilon = 1e-6);
        }
    }

    #[test]
    fn gravity_alone_accelerates_a_wedge_at_touch_down() {
        let th = wedge(Wetting::VonKarman, 9.81);
        let s = th.solve(1.83, 1e-5, 1e-5)[0];
        assert_relative_eq!(s.acceleration, 9.81, max_relative = 1e-12);
    }

    #[test]
    fn wagner_pressure_matches_a_hand_calculation() {
        // ½ · 1000 · 1.83² · π² / (4 tan² 10°) = 132.9 kPa.
        let p = wagner_peak_pressure(1000.0, 1.83, 10f64.to_radians());
        // 1674.45 Pa × 9.8696 / (4 × 0.0310912) = 132.88 kPa.
        assert_relative_eq!(p, 132_884.5, max_relative = 1e-5);
    }
}
