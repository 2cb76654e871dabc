//! Shapes in metres, and the boundary particles laid along them.

use glam::DVec2;
use serde::{Deserialize, Serialize};

/// A solid outline, given in metres independently of the resolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Shape {
    /// An open polyline through `points` (a wall, a floor, a paddle).
    Polyline {
        /// The vertices in order.
        points: Vec<DVec2>,
    },
    /// The outline of an axis-aligned rectangle (a tank, a barge, a pontoon).
    Box {
        /// Lower-left corner.
        min: DVec2,
        /// Upper-right corner.
        max: DVec2,
    },
    /// A symmetric wedge with its keel at `keel`, pointing down: chines at
    /// `±width/2` and `width/2 · tan(deadrise)` above the keel, closed by
    /// vertical sides and a flat deck `height` above the keel.
    Wedge {
        /// The keel (lowest point).
        keel: DVec2,
        /// Chine-to-chine width, m.
        width: f64,
        /// Deadrise angle, degrees.
        deadrise_deg: f64,
        /// Deck height above the keel, m (at least the chine height).
        height: f64,
    },
    /// A closed polygon through `vertices`.
    Polygon {
        /// The vertices in order (either orientation).
        vertices: Vec<DVec2>,
    },
    /// A rectangle whose two bottom corners are quarter circles of radius
    /// `bilge_radius` (a round-bilge hull section); 0 is a [`Shape::Box`].
    RoundBilge {
        /// Lower-left corner of the enclosing rectangle.
        min: DVec2,
        /// Upper-right corner.
        max: DVec2,
        /// Bilge radius, m, at most half the width and the height.
        bilge_radius: f64,
    },
}

/// Segments per quarter circle of a [`Shape::RoundBilge`] outline.
const BILGE_SEGMENTS: usize = 12;

/// The outline of a [`Shape::RoundBilge`], anticlockwise from the keel's
/// left end; a plain rectangle's four corners when `r` is 0.
fn round_bilge_outline(min: DVec2, max: DVec2, r: f64) -> Vec<DVec2> {
    if r <= 0.0 {
        return vec![min, DVec2::new(max.x, min.y), max, DVec2::new(min.x, max.y)];
    }
    let arc = |centre: DVec2, from: f64| {
        (0..=BILGE_SEGMENTS).map(move |k| {
            let a = from + 0.5 * std::f64::consts::PI * k as f64 / BILGE_SEGMENTS as f64;
            centre + r * DVec2::new(a.cos(), a.sin())
        })
    };
    let half_pi = 0.5 * std::f64::consts::PI;
    let mut v: Vec<DVec2> = arc(DVec2::new(max.x - r, min.y + r), -half_pi).collect();
    v.push(max);
    v.push(DVec2::new(min.x, max.y));
    v.extend(arc(DVec2::new(min.x + r, min.y + r), std::f64::consts::PI));
    // Where the radius takes the whole height or width, the arcs' ends meet
    // the corners or each other; keep each point once.
    v.dedup_by(|a, b| (*a - *b).length() < 1e-12);
    if v.len() > 1 && (v[0] - v[v.len() - 1]).length() < 1e-12 {
        v.pop();
    }
    v
}

impl Shape {
    /// The vertices of the outline and whether it is closed.
    pub fn outline(&self) -> (Vec<DVec2>, bool) {
        match self {
            Shape::Polyline { points } => (points.clone(), false),
            Shape::Box { min, max } => (
                vec![
                    *min,
                    DVec2::new(max.x, min.y),
                    *max,
                    DVec2::new(min.x, max.y),
                ],
                true,
            ),
            Shape::Wedge {
                keel,
                width,
                deadrise_deg,
                height,
            } => {
                let half = 0.5 * width;
                let chine = half * deadrise_deg.to_radians().tan();
                let top = height.max(chine);
                let mut v = vec![*keel, *keel + DVec2::new(half, chine)];
                if top > chine {
                    v.push(*keel + DVec2::new(half, top));
                    v.push(*keel + DVec2::new(-half, top));
                }
                v.push(*keel + DVec2::new(-half, chine));
                (v, true)
            }
            Shape::Polygon { vertices } => (vertices.clone(), true),
            Shape::RoundBilge {
                min,
                max,
                bilge_radius,
            } => (round_bilge_outline(*min, *max, *bilge_radius), true),
        }
    }

    /// Checks the shape's numbers, naming the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        let (v, closed) = self.outline();
        if v.iter().any(|p| !p.is_finite()) {
            return Err("a vertex is not finite".into());
        }
        let min_vertices = if closed { 3 } else { 2 };
        if v.len() < min_vertices {
            return Err(format!(
                "needs at least {min_vertices} vertices, has {}",
                v.len()
            ));
        }
        let edges = if closed { v.len() } else { v.len() - 1 };
        if let Some(k) = (0..edges).find(|&k| v[k] == v[(k + 1) % v.len()]) {
            return Err(format!(
                "vertices {k} and {} coincide at {}",
                (k + 1) % v.len(),
                v[k]
            ));
        }
        match self {
            Shape::Box { min, max } if !(max.x > min.x && max.y > min.y) => {
                Err(format!("max {max} must exceed min {min} in both x and y"))
            }
            Shape::Wedge {
                width,
                deadrise_deg,
                ..
            } if !(*width > 0.0 && (0.0..90.0).contains(deadrise_deg)) => Err(format!(
                "width {width} must be positive and deadrise {deadrise_deg}° in [0°, 90°)"
            )),
            Shape::RoundBilge {
                min,
                max,
                bilge_radius,
            } if !(max.x > min.x
                && max.y > min.y
                && *bilge_radius >= 0.0
                && *bilge_radius <= 0.5 * (max.x - min.x)
                && *bilge_radius <= max.y - min.y) =>
            {
                Err(format!(
                    "max {max} must exceed min {min} in both x and y, and bilge_radius \
                     {bilge_radius} lie in [0, min(width/2, height)]"
                ))
            }
            _ => Ok(()),
        }
    }

    /// Boundary particles along the outline at spacing at most `ds`, each
    /// segment divided evenly so that every vertex gets a particle.
    pub fn boundary_points(&self, ds: f64) -> Vec<DVec2> {
        let (v, closed) = self.outline();
        polyline_points(&v, closed, ds)
    }

    /// Boundary particles along the outline moved `inset` into the shape's
    /// interior (negative: outwards), at spacing at most `ds`. A closed
    /// outline only; an open one is returned unmoved.
    pub fn inset_points(&self, inset: f64, ds: f64) -> Vec<DVec2> {
        let (v, closed) = self.outline();
        if !closed || inset == 0.0 {
            return polyline_points(&v, closed, ds);
        }
        if let Shape::RoundBilge {
            min,
            max,
            bilge_radius,
        } = self
        {
            // Exact: the bilges' arcs stay concentric, and an inset deeper
            // than the radius meets in a sharp corner (a mitre would fold).
            let d = DVec2::splat(inset);
            let r = (bilge_radius - inset).max(0.0);
            return polyline_points(&round_bilge_outline(*min + d, *max - d, r), true, ds);
        }
        polyline_points(&offset_polygon(&v, inset), true, ds)
    }

    /// Boundary particles along an open polyline moved `shift` to the left of
    /// its direction of travel (negative: to the right). A closed outline is
    /// returned unmoved.
    pub fn shifted_points(&self, shift: f64, ds: f64) -> Vec<DVec2> {
        let (v, closed) = self.outline();
        if closed || shift == 0.0 {
            return polyline_points(&v, closed, ds);
        }
        polyline_points(&offset_polyline(&v, shift), false, ds)
    }

    /// Area and centroid of a closed outline (shoelace formula); `None` for a polyline.
    pub fn area_centroid(&self) -> Option<(f64, DVec2)> {
        let (v, closed) = self.outline();
        if !closed {
            return None;
        }
        let mut a2 = 0.0;
        let mut c = DVec2::ZERO;
        for k in 0..v.len() {
            let (p, q) = (v[k], v[(k + 1) % v.len()]);
            let cross = p.perp_dot(q);
            a2 += cross;
            c += (p + q) * cross;
        }
        Some((0.5 * a2.abs(), c / (3.0 * a2)))
    }

    /// True when `p` lies inside the closed outline (even–odd rule).
    pub fn contains(&self, p: DVec2) -> bool {
        let (v, closed) = self.outline();
        if !closed {
            return false;
        }
        let mut inside = false;
        for k in 0..v.len() {
            let (a, b) = (v[k], v[(k + 1) % v.len()]);
            if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) {
                inside = !inside;
            }
        }
        inside
    }
}

/// Fluid particle positions filling `[min, max]` on a square lattice of
/// spacing `dx`, at cell centres: the first row and column sit `dx/2` inside
/// the rectangle's edges.
pub fn lattice_in_box(min: DVec2, max: DVec2, dx: f64) -> Vec<DVec2> {
    // Tolerate rounding: 0.59/0.01 is 58.999999999999993 in floating point.
    let n = ((max - min) / dx + 1e-6).floor();
    let (nx, ny) = (n.x.max(0.0) as usize, n.y.max(0.0) as usize);
    (0..nx * ny)
        .map(|k| min + DVec2::new((k % nx) as f64 + 0.5, (k / nx) as f64 + 0.5) * dx)
        .collect()
}

/// A closed polygon with every edge moved `d` towards the interior
/// (negative `d`: outwards), corners joined by mitres. Valid while `|d|` is
/// small against the edges, as a half-spacing inset always is.
pub fn offset_polygon(v: &[DVec2], d: f64) -> Vec<DVec2> {
    let n = v.len();
    // Signed area > 0 for anticlockwise: the interior lies to the left.
    let area2: f64 = (0..n).map(|k| v[k].perp_dot(v[(k + 1) % n])).sum();
    let side = if area2 >= 0.0 { 1.0 } else { -1.0 };
    let inward = |a: DVec2, b: DVec2| (b - a).normalize().perp() * side;
    (0..n)
        .map(|k| {
            let (prev, here, next) = (v[(k + n - 1) % n], v[k], v[(k + 1) % n]);
            let (n1, n2) = (inward(prev, here), inward(here, next));
            let mitre = (n1 + n2) / (1.0 + n1.dot(n2));
            here + d * mitre
        })
        .collect()
}

/// An open polyline with every segment moved `d` to its left (negative `d`:
/// to its right), interior corners joined by mitres.
pub fn offset_polyline(v: &[DVec2], d: f64) -> Vec<DVec2> {
    let n = v.len();
    let left = |a: DVec2, b: DVec2| (b - a).normalize().perp();
    (0..n)
        .map(|k| {
            let normal = if k == 0 {
                left(v[0], v[1])
            } else if k == n - 1 {
                left(v[n - 2], v[n - 1])
            } else {
                let (n1, n2) = (left(v[k - 1], v[k]), left(v[k], v[k + 1]));
                (n1 + n2) / (1.0 + n1.dot(n2))
            };
            v[k] + d * normal
        })
        .collect()
}

/// Points along a polyline (closed or open) at spacing at most `ds`.
pub fn polyline_points(vertices: &[DVec2], closed: bool, ds: f64) -> Vec<DVec2> {
    let mut out = Vec::new();
    let segments = if closed {
        vertices.len()
    } else {
        vertices.len().saturating_sub(1)
    };
    for k in 0..segments {
        let (a, b) = (vertices[k], vertices[(k + 1) % vertices.len()]);
        let n = ((b - a).length() / ds).ceil().max(1.0) as usize;
        for s in 0..n {
            out.push(a + (b - a) * (s as f64 / n as f64));
        }
    }
    if !closed && let Some(&last) = vertices.last() {
        out.push(last);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn box_outline_has_even_spacing_and_every_corner() {
        let b = Shape::Box {
            min: DVec2::ZERO,
            max: DVec2::new(1.0, 0.5),
        };
        let pts = b.boundary_points(0.1);
        assert_eq!(pts.len(), 30, "perimeter 3 m at 0.1 m");
        for corner in [
            DVec2::ZERO,
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 0.5),
            DVec2::new(0.0, 0.5),
        ] {
            assert!(
                pts.iter().any(|p| (*p - corner).length() < 1e-12),
                "corner {corner} missing"
            );
        }
        let (area, c) = b.area_centroid().unwrap();
        assert_relative_eq!(area, 0.5);
        assert_relative_eq!(c.x, 0.5);
        assert_relative_eq!(c.y, 0.25);
        assert!(b.contains(DVec2::new(0.5, 0.25)) && !b.contains(DVec2::new(1.5, 0.25)));
    }

    #[test]
    fn wedge_has_its_deadrise() {
        let w = Shape::Wedge {
            keel: DVec2::ZERO,
            width: 0.6,
            deadrise_deg: 10.0,
            height: 0.2,
        };
        let (v, closed) = w.outline();
        assert!(closed);
        assert_relative_eq!(
            v[1].y / v[1].x,
            10f64.to_radians().tan(),
            max_relative = 1e-12
        );
        let (area, _) = w.area_centroid().unwrap();
        let chine = 0.3 * 10f64.to_radians().tan();
        assert_relative_eq!(
            area,
            0.6 * (0.2 - chine) + 0.3 * chine,
            max_relative = 1e-12
        );
    }

    #[test]
    fn inset_moves_every_edge_inwards() {
        let b = Shape::Box {
            min: DVec2::ZERO,
            max: DVec2::new(1.0, 0.5),
        };
        let inner = offset_polygon(&b.outline().0, 0.1);
        assert!(
            (inner[0] - DVec2::new(0.1, 0.1)).length() < 1e-12,
            "{:?}",
            inner
        );
        assert!((inner[2] - DVec2::new(0.9, 0.4)).length() < 1e-12);
        let outer = offset_polygon(&b.outline().0, -0.1);
        assert!((outer[0] - DVec2::new(-0.1, -0.1)).length() < 1e-12);
        // Clockwise input gives the same interior.
        let cw: Vec<DVec2> = b.outline().0.into_iter().rev().collect();
        assert!(offset_polygon(&cw, 0.1).iter().all(|p| b.contains(*p)));
    }

    #[test]
    fn polyline_shifts_to_its_left() {
        // Down the left wall, along the floor, up the right wall: the solid is
        // on the right of travel, so a shift of −d moves the wall into it.
        let tank = [
            DVec2::new(0.0, 1.0),
            DVec2::ZERO,
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
        ];
        let out = offset_polyline(&tank, -0.1);
        assert!((out[0] - DVec2::new(-0.1, 1.0)).length() < 1e-12, "{out:?}");
        assert!(
            (out[1] - DVec2::new(-0.1, -0.1)).length() < 1e-12,
            "{out:?}"
        );
        assert!((out[3] - DVec2::new(1.1, 1.0)).length() < 1e-12, "{out:?}");
    }

    /// The round-bilge outline has the area `B H − 2 r² (1 − π/4)` (to the
    /// polygon's chords, 1e-3 relative at 12 segments a quarter), every
    /// outline point on it, and insets that stay inside it and meet in a
    /// sharp corner once they are deeper than the radius.
    #[test]
    fn round_bilge_has_its_area_and_nested_insets() {
        let (min, max, r) = (DVec2::new(1.0, 0.2), DVec2::new(1.3, 0.35), 0.03);
        let hull = Shape::RoundBilge {
            min,
            max,
            bilge_radius: r,
        };
        hull.validate().unwrap();
        let (area, c) = hull.area_centroid().unwrap();
        let exact = 0.3 * 0.15 - 2.0 * r * r * (1.0 - std::f64::consts::FRAC_PI_4);
        assert_relative_eq!(area, exact, max_relative = 1e-3);
        assert_relative_eq!(c.x, 1.15, max_relative = 1e-12);
        for depth in [0.005, 0.015, 0.025, 0.035] {
            let pts = hull.inset_points(depth, 0.005);
            assert!(pts.iter().all(|p| hull.contains(*p)), "{depth}");
            let lowest = pts.iter().map(|p| p.y).fold(f64::MAX, f64::min);
            assert_relative_eq!(lowest, min.y + depth, max_relative = 1e-12);
        }
        let sharp = Shape::RoundBilge {
            min,
            max,
            bilge_radius: 0.0,
        };
        assert_eq!(sharp.outline().0.len(), 4);
        let too_round = Shape::RoundBilge {
            min,
            max,
            bilge_radius: 0.2,
        };
        assert!(too_round.validate().is_err());
    }

    #[test]
    fn repeated_vertices_are_rejected() {
        let p = Shape::Polygon {
            vertices: vec![DVec2::ZERO, DVec2::X, DVec2::X, DVec2::Y],
        };
        assert!(p.validate().unwrap_err().contains("coincide"));
    }

    #[test]
    fn open_polyline_keeps_both_ends() {
        let pts = polyline_points(&[DVec2::ZERO, DVec2::new(0.0, 1.0)], false, 0.3);
        assert_eq!(pts.len(), 5);
        assert_eq!(*pts.last().unwrap(), DVec2::new(0.0, 1.0));
    }
}
