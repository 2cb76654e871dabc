//! What a wall or body is made of ([`BodySpec`]), where its particles go
//! ([`Surface`]), and the checks a spec must pass before it is built.

use crate::force_law::pressure_wall_layers;
use crate::restoring::Restoring;
use crate::{BodyError, Dof, ForceLaw, Shape};
use glam::DVec2;
use sph_fluid::FluidSettings;

/// How to build one wall or body.
#[derive(Debug, Clone)]
pub struct BodySpec {
    /// Name, for probes and messages.
    pub name: String,
    /// Outline in metres.
    pub shape: Shape,
    /// Degrees of freedom.
    pub dof: Dof,
    /// Force law against the fluid.
    pub force_law: ForceLaw,
    /// Mass per metre of span (ignored for fixed and prescribed bodies).
    pub mass: f64,
    /// Moment of inertia about the centre of gravity (roll and free bodies).
    pub inertia: f64,
    /// Centre of gravity; the outline's centroid if `None`.
    pub cog: Option<DVec2>,
    /// Initial velocity of the centre of gravity.
    pub velocity: DVec2,
    /// Initial angular velocity.
    pub omega: f64,
    /// Where the boundary particles go relative to the outline.
    pub surface: Surface,
    /// This body's `α` in Eq. 14, overriding [`BoundarySettings::alpha`].
    /// The repulsion balances the local pressure at a gap that grows as the
    /// pressure falls, so a hull near the surface wants `α ≈ g T` (draft
    /// `T`) where a tank floor wants `g D` (depth `D`).
    pub alpha: Option<f64>,
    /// Rows of boundary particles, one fluid spacing apart, going into the
    /// solid from the first (1: the paper's single line). More rows fill
    /// the fluid's kernel support on the solid side, so the viscous sum sees
    /// a whole wall: a no-slip wall where the wall drives the flow, such as
    /// the cavity's lid (docs/bodies.md, "Viscous walls").
    pub layers: usize,
    /// Springs and dampers on its degrees of freedom (none by default).
    pub restoring: Restoring,
}

/// Where boundary particles are laid relative to a closed outline.
///
/// The fluid keeps about one spacing from boundary particles, so the water's
/// edge lies about `dx/2` beyond them. Laying them `dx/2` on the solid side
/// of the outline puts the water's edge on the outline, so a hull of width
/// `B` displaces water over `B` (Archimedes) and a tank of width `W` holds
/// water `W` wide.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Surface {
    /// On the outline itself.
    #[default]
    OnOutline,
    /// `dx/2` inside a closed outline: a body, with the water outside.
    SolidInside,
    /// `dx/2` outside a closed outline: a container, with the water inside.
    SolidOutside,
    /// `dx/2` to the left of an open polyline's direction of travel, where the solid is.
    SolidLeft,
    /// `dx/2` to the right of an open polyline's direction of travel, where the solid is.
    SolidRight,
}

impl BodySpec {
    /// A fixed wall along `shape`, with the given force law.
    pub fn wall(name: &str, shape: Shape, force_law: ForceLaw) -> Self {
        Self {
            name: name.into(),
            shape,
            dof: Dof::Fixed,
            force_law,
            mass: 0.0,
            inertia: 0.0,
            cog: None,
            velocity: DVec2::ZERO,
            omega: 0.0,
            surface: Surface::OnOutline,
            alpha: None,
            layers: 1,
            restoring: Restoring::default(),
        }
    }

    /// The checks [`super::Bodies::new`] makes of each spec before it
    /// builds it: the outline, the force law, `α`, the rows (a `Pressure`
    /// wall must fill the kernel's support), the springs, mass and inertia.
    pub(super) fn check(&self, fluid: &FluidSettings) -> Result<(), BodyError> {
        self.shape
            .validate()
            .map_err(|reason| BodyError::InvalidShape {
                body: self.name.clone(),
                reason,
            })?;
        self.force_law
            .validate()
            .map_err(|reason| BodyError::InvalidBody {
                body: self.name.clone(),
                reason,
            })?;
        if let Some(alpha) = self.alpha
            && !(alpha.is_finite() && alpha > 0.0)
        {
            return Err(BodyError::InvalidBody {
                body: self.name.clone(),
                reason: format!("alpha must be finite and positive, got {alpha}"),
            });
        }
        if self.force_law == ForceLaw::Pressure {
            let needed = pressure_wall_layers(fluid.h_over_dx);
            if self.layers < needed {
                return Err(BodyError::InvalidBody {
                    body: self.name.clone(),
                    reason: format!(
                        "the Pressure force law needs layers ≥ {needed} (its dummy particles \
                         must fill the kernel's support, 2h = {:.2} dx), got {}",
                        2.0 * fluid.h_over_dx,
                        self.layers
                    ),
                });
            }
        }
        self.restoring
            .validate()
            .map_err(|reason| BodyError::InvalidBody {
                body: self.name.clone(),
                reason,
            })?;
        if !self.restoring.is_empty() && !self.dof.is_dynamic() {
            return Err(BodyError::InvalidBody {
                body: self.name.clone(),
                reason: "springs and dampers (restoring) need a body that moves with the \
                         fluid: Heave, Roll or Free"
                    .into(),
            });
        }
        if self.dof.is_dynamic() && !(self.mass.is_finite() && self.mass > 0.0) {
            return Err(BodyError::InvalidBody {
                body: self.name.clone(),
                reason: format!("a moving body needs a positive mass, got {}", self.mass),
            });
        }
        if matches!(self.dof, Dof::Roll | Dof::Free)
            && !(self.inertia.is_finite() && self.inertia > 0.0)
        {
            return Err(BodyError::InvalidBody {
                body: self.name.clone(),
                reason: format!(
                    "a rotating body needs a positive inertia, got {}",
                    self.inertia
                ),
            });
        }
        Ok(())
    }
}

/// The boundary particles of `spec`: its first row placed as its
/// [`Surface`] says, and `spec.layers − 1` more rows, each one fluid spacing
/// further into the solid.
pub(super) fn layer_points(
    spec: &BodySpec,
    closed: bool,
    dx: f64,
    ds: f64,
) -> Result<Vec<DVec2>, BodyError> {
    let bad = |reason: String| BodyError::InvalidShape {
        body: spec.name.clone(),
        reason,
    };
    if spec.layers == 0 {
        return Err(bad("layers must be at least 1".into()));
    }
    let half = 0.5 * dx;
    let mut points = Vec::new();
    for row in 0..spec.layers {
        let depth = half + row as f64 * dx;
        let row_points = match (spec.surface, closed) {
            (Surface::OnOutline, _) if spec.layers > 1 => {
                return Err(bad(
                    "layers > 1 needs a surface that says which side the solid is on \
                     (SolidInside, SolidOutside, SolidLeft or SolidRight)"
                        .into(),
                ));
            }
            (Surface::OnOutline, _) => spec.shape.boundary_points(ds),
            (Surface::SolidInside, true) => spec.shape.inset_points(depth, ds),
            (Surface::SolidOutside, true) => spec.shape.inset_points(-depth, ds),
            (Surface::SolidLeft, false) => spec.shape.shifted_points(depth, ds),
            (Surface::SolidRight, false) => spec.shape.shifted_points(-depth, ds),
            (surface, _) => {
                return Err(bad(format!(
                    "surface {surface:?} needs {} outline",
                    if closed {
                        "an open (Polyline)"
                    } else {
                        "a closed (Box, Polygon, Wedge)"
                    }
                )));
            }
        };
        points.extend(row_points);
    }
    Ok(points)
}
