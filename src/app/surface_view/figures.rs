//! What the surface view tells the panel: the mesh, the samples, σ, the lookup's visits, the
//! framing of the shown mesh, and what the background work has changed.

use super::{SurfaceView, VISIT_PROBES, VisitKey};
use crate::app::state::AppState;
use crate::noise::params::Output;

impl SurfaceView {
    /// The camera distance at which the shown mesh's bounding sphere (about the origin) fills
    /// the view with a margin, for a view of `aspect` (the 45° vertical field of view
    /// narrowed for a tall view).
    pub fn framing_distance(&self, aspect: f32) -> Option<f32> {
        let radius = (self.mesh.as_ref()?.object.positions.iter())
            .map(|p| glam::Vec3::from(*p).length())
            .fold(0.0f32, f32::max);
        let half = ((22.5f32.to_radians()).tan() * aspect.min(1.0)).atan();
        (radius > 0.0).then(|| (1.1 * radius / half.sin()).clamp(1.0, 1e5))
    }

    /// What the panel shows of the work done off the frame (the mesh shown, the samples, σ): it
    /// changes when a load, a polygonization or a sampling run finishes.
    pub fn background_key(&self) -> (Option<(String, usize)>, Option<usize>, bool) {
        let mesh = self.mesh.as_ref().map(|m| (m.name.clone(), m.triangles));
        let samples = self.samples.as_ref().map(|s| s.2);
        (mesh, samples, self.sigma.is_some())
    }

    /// What the panel shows about the surface: the mesh, the samples, the kernel in object units,
    /// σ, and how many samples the lookup meets per fragment (the CPU twin at up to
    /// `VISIT_PROBES` vertices, measured once per mesh, sample set and support).
    pub fn figures(&mut self, state: &AppState) -> crate::app::panel::SurfaceFigures {
        let noise = self.frame_for(state).noise;
        let method = state.params.method.id() as usize;
        let sigma = self.sigma.as_ref().and_then(|s| s.3[method]);
        if let (Some(mesh), Some((samples, ..)), Some(grid)) =
            (&self.mesh, &self.samples, &self.grid)
        {
            let key = VisitKey {
                mesh: mesh.name.clone(),
                samples: samples.clone(),
                noise,
            };
            if self.visits.as_ref().is_none_or(|(k, _)| *k != key) {
                let object = &mesh.object;
                let step = object.positions.len().div_ceil(VISIT_PROBES).max(1);
                let points = (0..object.positions.len())
                    .step_by(step)
                    .map(|i| (object.positions[i], object.normals[i]));
                self.visits = Some((key, noise.visit_statistics(grid, points)));
            }
        }
        crate::app::panel::SurfaceFigures {
            mesh: self
                .mesh
                .as_ref()
                .map(|m| (m.name.clone(), m.triangles, m.polygonize_seconds)),
            samples: self
                .samples
                .as_ref()
                .map(|(_, density, count)| (*count, *density)),
            kernel_radius: noise.shape.radius,
            sigma,
            visits: self.visits.as_ref().map(|(_, v)| *v),
            texture_scale: self.mesh.as_ref().map(|m| m.texture_scale),
            uv_scale: noise.uv_scale,
            distortion: (state.params.output == Output::Distortion)
                .then(|| self.distortion.figures.map(|(_, f)| f))
                .flatten(),
        }
    }
}
