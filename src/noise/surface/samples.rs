//! The 3D samples every surface method reads (the texture-coordinate one excepted): one sampler
//! run over a fixed cube around the object, whatever the mesh, and their lookup grid.

use super::lookup::Lookup;
use super::setup_free::{Falloff, density_for};
use crate::noise::Params;
use crate::noise::kernel::support_radius;
use crate::sampling::{Grid, Strategy};

/// The most cells the row walk's finer grids may have (16 MiB of offsets); past it the grid takes
/// coarser cells. At the reference parameters the surface's box has 1.8 M cells of r/4.
pub const MAX_LOOKUP_CELLS: usize = 1 << 22;

/// The Poisson-disk samples of a surface scene and their lookup grid.
pub struct SurfaceSamples {
    pub grid: Grid,
    /// λ3 as sampled, away from the box's faces.
    pub density: f64,
    /// The sampler's minimum distance.
    pub sample_radius: f64,
    pub box_min: [f32; 3],
    pub box_max: [f32; 3],
}

/// Meshes are scaled so the largest edge of their bounding box is this many units, centred on the
/// origin: the noise parameters then mean the same on every mesh (a = 0.05 gives a kernel radius
/// of 19.5 units, as 19.5 pixels in the plane view).
pub const OBJECT_SIZE: f32 = 256.0;

/// The sampler's parameters: the cube [-S/2 - r, S/2 + r]³ (S = [`OBJECT_SIZE`], r the kernel
/// radius, so every surface point has its full neighbourhood), whatever the mesh. The samples are
/// a function of the parameters and the seed alone, never of the mesh: that is what makes the
/// noise setup-free (two meshes through the same points get the same noise there). The sample
/// radius comes from the density that gives `params.impulses` impulses per kernel. Bridson's
/// sphere strategy, as everywhere but where the caller picks another ([`sampler_params_for`]).
pub fn sampler_params(params: &Params, falloff: Falloff) -> crate::sampling::PoissonParams<3> {
    sampler_params_for(params, falloff, Strategy::Sphere)
}

/// The same with the samples made by `strategy` (`random`: as many, placed uniformly).
pub fn sampler_params_for(
    params: &Params,
    falloff: Falloff,
    strategy: Strategy,
) -> crate::sampling::PoissonParams<3> {
    let half = f64::from(OBJECT_SIZE) / 2.0 + f64::from(support_radius(params.a));
    sampler_params_in_box_for(params, falloff, strategy, [-half; 3], [half; 3])
}

/// The same in a box of the caller's choice (the statistical tests use a wide, thin slab), with
/// the sphere strategy.
pub fn sampler_params_in_box(
    params: &Params,
    falloff: Falloff,
    min: [f64; 3],
    max: [f64; 3],
) -> crate::sampling::PoissonParams<3> {
    sampler_params_in_box_for(params, falloff, Strategy::Sphere, min, max)
}

/// The same made by `strategy`: its radius chosen for the same density (Bridson packs each
/// strategy to its own fraction, `Strategy::typical_packing`), its default candidates.
pub fn sampler_params_in_box_for(
    params: &Params,
    falloff: Falloff,
    strategy: Strategy,
    min: [f64; 3],
    max: [f64; 3],
) -> crate::sampling::PoissonParams<3> {
    let density = density_for(params, falloff);
    crate::sampling::PoissonParams {
        min,
        max,
        seed: u64::from(params.seed),
        candidates: strategy.default_candidates(),
        strategy,
        ..crate::sampling::PoissonParams::new(sample_radius_for(density, strategy))
    }
}

/// The sample radius at which `strategy` fills space at `density`: the count is about
/// φ V / (π/6 r³).
fn sample_radius_for(density: f64, strategy: Strategy) -> f64 {
    // libm's cbrt: the same radius, so the same samples, in the page and natively.
    libm::cbrt(strategy.typical_packing() / (std::f64::consts::PI / 6.0 * density))
}

impl SurfaceSamples {
    /// The grid over the sampler's output for the row walk (`Lookup::Rows`: cells of r/2).
    pub fn new(
        sampler: &crate::sampling::PoissonParams<3>,
        points: &[[f64; 3]],
        seed: u32,
        kernel_radius: f32,
    ) -> Result<Self, String> {
        Self::for_lookup(sampler, points, seed, kernel_radius, Lookup::Rows)
    }

    /// The same with cells for `lookup` (`Lookup::cell_fractions`), the finest that keeps the
    /// grid within [`MAX_LOOKUP_CELLS`] (a wide kernel over the box needs few), else cells of r.
    pub fn for_lookup(
        sampler: &crate::sampling::PoissonParams<3>,
        points: &[[f64; 3]],
        seed: u32,
        kernel_radius: f32,
        lookup: Lookup,
    ) -> Result<Self, String> {
        let samples = crate::sampling::attributes::with_attributes(points, seed);
        let box_min = sampler.min.map(|x| x as f32);
        let box_max = sampler.max.map(|x| x as f32);
        let cells = |cell: f32| -> f64 {
            (0..3)
                .map(|i| f64::from(((box_max[i] - box_min[i]) / cell).ceil().max(1.0)))
                .product()
        };
        let cell = (lookup.cell_fractions().iter())
            .map(|f| f * kernel_radius)
            .find(|&c| cells(c) <= MAX_LOOKUP_CELLS as f64)
            .unwrap_or(kernel_radius);
        let grid = Grid::build(&samples, box_min, box_max, cell)?;
        Ok(Self {
            grid,
            density: interior_density(sampler, points),
            sample_radius: sampler.radius,
            box_min,
            box_max,
        })
    }
}

/// The density away from the box's faces, where Bridson packs a denser layer against each wall:
/// samples farther than 2 sample radii from every face, over the volume of that inner box (the
/// whole box when it is too thin for one).
fn interior_density(sampler: &crate::sampling::PoissonParams<3>, points: &[[f64; 3]]) -> f64 {
    let margin = 2.0 * sampler.radius;
    let lo = sampler.min.map(|x| x + margin);
    let hi = sampler.max.map(|x| x - margin);
    if (0..3).any(|i| hi[i] <= lo[i]) {
        return points.len() as f64 / sampler.volume();
    }
    let inside = points
        .iter()
        .filter(|p| (0..3).all(|i| p[i] >= lo[i] && p[i] < hi[i]))
        .count();
    inside as f64 / (0..3).map(|i| hi[i] - lo[i]).product::<f64>()
}
