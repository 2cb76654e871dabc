//! One evaluation's solid–fluid pair sums: the kernel, the viscous model
//! and each chunk's force law chosen once, then the chunks in parallel.

use super::Bodies;
use super::chunks::SolidChunk;
use crate::ForceLaw;
use crate::force_law::{Eq17Acceleration, Modified, ModifiedConsistent, Unmodified};
use glam::DVec2;
use rayon::prelude::*;
use sph_fluid::kernels::{CubicSpline, Kernel, KernelKind, WendlandC2};
use sph_fluid::viscosity::{ArtificialViscosity, LoShao, ViscousTerm};
use sph_fluid::{Stage, Viscosity};

impl Bodies {
    /// Every chunk's solid–fluid pair sums at `stage` (Eq. 13–18), with
    /// `a_fluid` as Eq. 17's `a_i`, into the chunks' buffers.
    pub(super) fn pair_sums(&mut self, stage: &Stage<'_>, a_fluid: &[DVec2]) {
        let h = stage.settings.h();
        let mut chunks = std::mem::take(&mut self.chunks);
        match stage.settings.kernel {
            KernelKind::CubicSpline => {
                self.with_viscosity(CubicSpline::new(h), stage, a_fluid, &mut chunks)
            }
            KernelKind::WendlandC2 => {
                self.with_viscosity(WendlandC2::new(h), stage, a_fluid, &mut chunks)
            }
        }
        self.chunks = chunks;
    }

    /// Chooses the fluid's viscous model for the solid–fluid interactions.
    fn with_viscosity<K: Kernel>(
        &self,
        kernel: K,
        stage: &Stage<'_>,
        a_fluid: &[DVec2],
        chunks: &mut [SolidChunk],
    ) {
        let (s, h) = (stage.settings, kernel.h());
        match s.viscosity {
            Viscosity::LoShao { eta_over_h } => self.interact(
                kernel,
                LoShao::new(s.nu, eta_over_h, h),
                stage,
                a_fluid,
                chunks,
            ),
            Viscosity::Artificial { alpha } => self.interact(
                kernel,
                ArtificialViscosity::new(alpha, s.c0, h),
                stage,
                a_fluid,
                chunks,
            ),
        }
    }

    /// The solid–fluid interactions of every boundary particle, chunk by
    /// chunk in parallel; each chunk dispatches its body's force law once.
    fn interact<K: Kernel, V: ViscousTerm>(
        &self,
        kernel: K,
        visc: V,
        stage: &Stage<'_>,
        a_fluid: &[DVec2],
        chunks: &mut [SolidChunk],
    ) {
        let (beta, dx, g) = (self.settings.beta, stage.settings.dx, self.gravity);
        // One task per chunk: their work differs by orders of magnitude.
        chunks.par_iter_mut().with_max_len(1).for_each(|chunk| {
            let alpha = self.alphas[chunk.body];
            match self.bodies[chunk.body].force_law {
                ForceLaw::Unmodified => self.interact_chunk(
                    kernel,
                    visc,
                    Unmodified { alpha, beta, dx },
                    chunk,
                    stage,
                    a_fluid,
                ),
                ForceLaw::ModifiedAsPrinted { phi, acceleration }
                | ForceLaw::ModifiedRelative { phi, acceleration } => {
                    let law = Modified {
                        alpha,
                        phi,
                        beta,
                        dx,
                        body_force: g,
                        relative: matches!(
                            self.bodies[chunk.body].force_law,
                            ForceLaw::ModifiedRelative { .. }
                        ),
                    };
                    match acceleration {
                        Eq17Acceleration::Lagged => {
                            self.interact_chunk(kernel, visc, law, chunk, stage, a_fluid)
                        }
                        Eq17Acceleration::Consistent => self.interact_chunk(
                            kernel,
                            visc,
                            ModifiedConsistent(law),
                            chunk,
                            stage,
                            a_fluid,
                        ),
                    }
                }
                ForceLaw::Pressure => self.pressure_chunk(kernel, visc, chunk, stage),
            }
        });
    }
}
