//! The rectangular box a search grid covers, with optional periodicity.

use crate::NeighbourError;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::ops::{Mul, Neg, Sub};

/// An axis-aligned box `[min, max]` in metres, optionally periodic along x
/// and/or y.
///
/// Along a periodic axis the period is `max − min`; distances use the
/// minimum-image convention ([`GridBox::min_image`]) and positions may be
/// wrapped back into the box with [`GridBox::wrap`]. Along a non-periodic axis
/// a particle outside `[min, max]` is an error ([`NeighbourError::OutsideBox`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GridBox {
    /// Lower-left corner.
    pub min: DVec2,
    /// Upper-right corner.
    pub max: DVec2,
    /// Periodic along x.
    pub periodic_x: bool,
    /// Periodic along y.
    pub periodic_y: bool,
}

impl GridBox {
    /// A non-periodic box.
    pub fn new(min: DVec2, max: DVec2) -> Self {
        Self {
            min,
            max,
            periodic_x: false,
            periodic_y: false,
        }
    }

    /// The same box with the given periodicity.
    pub fn with_periodic(self, periodic_x: bool, periodic_y: bool) -> Self {
        Self {
            periodic_x,
            periodic_y,
            ..self
        }
    }

    /// True when the box is periodic along either axis, so that separations
    /// need the minimum image.
    pub fn is_periodic(&self) -> bool {
        self.periodic_x || self.periodic_y
    }

    /// The box's side lengths.
    pub fn size(&self) -> DVec2 {
        self.max - self.min
    }

    /// Checks that the box is finite and not empty.
    pub fn validate(&self) -> Result<(), NeighbourError> {
        let size = self.size();
        if !(self.min.is_finite() && self.max.is_finite()) || size.x <= 0.0 || size.y <= 0.0 {
            return Err(NeighbourError::InvalidGrid(format!(
                "box [{}, {}] × [{}, {}] must be finite with max > min",
                self.min.x, self.max.x, self.min.y, self.max.y
            )));
        }
        Ok(())
    }

    /// The shortest periodic image of a separation `d = r_i − r_j`.
    ///
    /// Along a non-periodic axis `d` is returned unchanged. Along a periodic
    /// axis of period `L` the result lies in `[−L/2, L/2]`.
    #[inline]
    pub fn min_image(&self, mut d: DVec2) -> DVec2 {
        if self.periodic_x {
            d.x = min_image_1d(d.x, self.max.x - self.min.x);
        }
        if self.periodic_y {
            d.y = min_image_1d(d.y, self.max.y - self.min.y);
        }
        d
    }

    /// [`GridBox::min_image`] for the separation of two positions that are
    /// both wrapped into the box (so `|d| < L` along a periodic axis): one
    /// conditional shift as a select, so loops over neighbours vectorise.
    /// Same result as `min_image` for such separations.
    #[inline]
    pub fn min_image_wrapped(&self, mut d: DVec2) -> DVec2 {
        if self.periodic_x {
            d.x = shift_once(d.x, self.max.x - self.min.x);
        }
        if self.periodic_y {
            d.y = shift_once(d.y, self.max.y - self.min.y);
        }
        d
    }

    /// Wraps a position into `[min, max)` along the periodic axes.
    #[inline]
    pub fn wrap(&self, mut p: DVec2) -> DVec2 {
        if self.periodic_x {
            p.x = wrap_into(p.x, self.min.x, self.max.x);
        }
        if self.periodic_y {
            p.y = wrap_into(p.y, self.min.y, self.max.y);
        }
        p
    }
}

/// The shortest image of a separation `d` along an axis of period `l`.
///
/// Positions in a periodic box are kept wrapped, so `|d| < l` and one
/// conditional shift suffices; this avoids `f64::round`, which is a library
/// call on baseline x86-64 and dominated the pair loop. Anything farther
/// (an unwrapped query point) takes the general path.
#[inline]
fn min_image_1d(d: f64, l: f64) -> f64 {
    let half = 0.5 * l;
    if d > half {
        if d <= l + half {
            d - l
        } else {
            d - l * (d / l).round()
        }
    } else if d < -half {
        if d >= -l - half {
            d + l
        } else {
            d - l * (d / l).round()
        }
    } else {
        d
    }
}

/// `d − L` above `L/2`, `d + L` below `−L/2`, else `d`: the minimum image
/// of `|d| < L`, as a select (loops over neighbours vectorise). For `f64`
/// and `f32` alike (the fluid's single-precision pair loop uses it).
#[inline]
pub fn shift_once<T>(d: T, l: T) -> T
where
    T: Copy + PartialOrd + From<f32> + Mul<Output = T> + Sub<Output = T> + Neg<Output = T>,
{
    let half = T::from(0.5) * l;
    let shift = if d > half {
        l
    } else if d < -half {
        -l
    } else {
        T::from(0.0)
    };
    d - shift
}

/// Wraps `x` into `[lo, hi)`.
#[inline]
fn wrap_into(x: f64, lo: f64, hi: f64) -> f64 {
    let l = hi - lo;
    let w = lo + (x - lo).rem_euclid(l);
    // rem_euclid can round up to exactly `l` for tiny negative offsets.
    if w >= hi { lo } else { w }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_image_picks_the_nearest_copy() {
        let b = GridBox::new(DVec2::ZERO, DVec2::new(2.0, 1.0)).with_periodic(true, false);
        let d = b.min_image(DVec2::new(1.9, 0.9));
        assert!((d.x - (-0.1)).abs() < 1e-12);
        assert_eq!(d.y, 0.9, "y is not periodic");
        // Far images, as for an unwrapped query point, take the general path.
        let far = b.min_image(DVec2::new(7.3, 0.0));
        assert!((far.x - (-0.7)).abs() < 1e-12, "{far}");
        let far = b.min_image(DVec2::new(-5.1, 0.0));
        assert!((far.x - (-1.1 + 2.0)).abs() < 1e-12, "{far}");
        assert_eq!(
            b.min_image(DVec2::new(1.0, 0.0)).x.abs(),
            1.0,
            "exactly half a period"
        );
    }

    #[test]
    fn min_image_wrapped_matches_min_image_within_one_period() {
        let b = GridBox::new(DVec2::new(-0.3, 0.1), DVec2::new(1.7, 1.1)).with_periodic(true, true);
        for k in -400..=400 {
            // |d| < L on both axes (L = 2 and 1).
            let d = DVec2::new(k as f64 * 0.004_99, k as f64 * 0.002_4);
            assert_eq!(b.min_image_wrapped(d), b.min_image(d), "{d}");
        }
        for d in [DVec2::new(1.0, 0.5), DVec2::new(-1.0, -0.5)] {
            assert_eq!(
                b.min_image_wrapped(d),
                b.min_image(d),
                "exactly half a period"
            );
        }
        let open = GridBox::new(DVec2::ZERO, DVec2::ONE);
        let d = DVec2::new(0.9, -0.8);
        assert_eq!(open.min_image_wrapped(d), d, "no periodic axis, no shift");
    }

    #[test]
    fn wrap_returns_into_the_half_open_box() {
        let b = GridBox::new(DVec2::ZERO, DVec2::ONE).with_periodic(true, true);
        let p = b.wrap(DVec2::new(1.0, -1e-18));
        assert!(p.x >= 0.0 && p.x < 1.0 && p.y >= 0.0 && p.y < 1.0, "{p}");
        let q = b.wrap(DVec2::new(-0.25, 3.5));
        assert!((q.x - 0.75).abs() < 1e-15 && (q.y - 0.5).abs() < 1e-15);
    }
}
