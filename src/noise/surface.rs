//! Setup-free surface noise (the paper's section 3, with Lagae & Drettakis 2011's slicing): for a
//! point p with normal n, the 3D Poisson-disk samples near p are projected onto the tangent plane
//! of (p, n) and filtered there with the kernels of section 2. The noise depends only on (p, n)
//! and the samples, never on a parameterization. `shaders/surface.wgsl` has the same functions
//! under the same names; the GPU test holds them to each other.
//!
//! Variance, for the normalization (derived here, as the sum is over independent zero-mean
//! weights, positions of any point process of density λ3 give the same second moment):
//!   n(p) = Σ_k w_k f(d_k) g(u_k, v_k),  E[n²] = λ3 E[w²] ∫∫∫ f(d)² g(u, v)² du dv dd
//!        = λ3 E[w²] (∫ f² dd) (∫∫ g² du dv),
//! with ∫∫ g² the 2D kernel energy (stats::kernel_energy) and ∫ f² dd = 1/(a√2) for the Gaussian
//! falloff exp(-π a² d²) (truncated at |d| = r: erf(√(2π) a r) = 0.9995 of it), 2r/3 for the
//! linear one. For the anisotropic kernel ∫∫ g² grows with the aspect and λ3 falls with it (the
//! impulses per support stay N), so σ does not change.
//!
//! Filtering (section 3.3): the pixel footprint on the tangent plane is J Σ Jᵀ with J's columns
//! the screen derivatives of p projected on the frame (t, b): `dpdx`/`dpdy` on the GPU, ray
//! differentials of the camera on the CPU ([`ray_footprint`]).

use super::kernel::{FilteredKernel, KernelShape, Sym2, support_radius, truncation_window};
use super::params::{Filtering, Output, Params, Truncation};
use super::stats;
use crate::sampling::{Grid, GridSample};
use serde::{Deserialize, Serialize};
use std::f32::consts::PI;

/// How a sample's weight falls with its distance d to the tangent plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Falloff {
    /// exp(-π a² d²): the kernel's own Gaussian along the normal (Lagae & Drettakis 2011).
    Gaussian,
    /// 1 - |d| / r: the paper's weight "inversely proportional to its distance to the plane".
    Linear,
}

impl Falloff {
    pub const ALL: [Falloff; 2] = [Falloff::Gaussian, Falloff::Linear];
    pub fn name(self) -> &'static str {
        match self {
            Falloff::Gaussian => "gaussian",
            Falloff::Linear => "linear",
        }
    }
    pub fn id(self) -> u32 {
        self as u32
    }
}

/// At most this many samples that can contribute (inside the kernel's support and the falloff's
/// slab) are visited per point, so the work per fragment is bounded. A packing bound proves no
/// setting that the sampler accepts reaches it (at most 1681 can contribute: 256 impulses, the
/// anisotropic kernel at aspect 0.1; measured at most 533: tests/visit_cap.rs).
pub const MAX_VISITS: u32 = 2048;

/// The derived constants of the surface noise; the GPU uniform is filled from the same numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceNoise {
    /// The kernel; its radius r is in object units.
    pub shape: KernelShape,
    pub falloff: Falloff,
    /// The global direction the tangent frame is built from (unit length).
    pub direction: [f32; 3],
    /// What the frame follows: the direction, or a line field of the mesh.
    pub orientation: Orientation,
    pub output: Output,
}

/// One point's noise: the complex sum, the samples counted toward the cap, and the filtered
/// kernel used (its contrast scales the phasor output).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceValue {
    pub sum: [f32; 2],
    pub visits: u32,
    pub kernel: FilteredKernel,
}

impl SurfaceValue {
    /// The value the output shows (`output_value`).
    pub fn output(&self, output: Output) -> f32 {
        super::plane::output_value(self.sum, output, self.kernel.contrast)
    }
}

/// The footprint's Jacobian on the tangent plane: the screen derivatives `dp` = [dp/dx, dp/dy]
/// of the surface point projected on the frame (t, b) (columns: x, y).
pub fn tangent_jacobian(dp: [[f32; 3]; 2], t: [f32; 3], b: [f32; 3]) -> [[f32; 2]; 2] {
    [
        [dot(dp[0], t), dot(dp[1], t)],
        [dot(dp[0], b), dot(dp[1], b)],
    ]
}

/// dp/dx and dp/dy of the point a ray hits on the plane (p, n), from the ray's direction `d`
/// and its derivatives per screen pixel (Igehy's ray differentials for a plane):
/// p = o + τ d, τ = (p - o)·n / (d·n), so dp = τ (dd - d (dd·n) / (d·n)).
pub fn ray_footprint(
    origin: [f32; 3],
    d: [f32; 3],
    dd: [[f32; 3]; 2],
    p: [f32; 3],
    n: [f32; 3],
) -> [[f32; 3]; 2] {
    let dn = dot(d, n);
    let tau = dot([p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]], n) / dn;
    dd.map(|e| {
        let k = dot(e, n) / dn;
        [
            tau * (e[0] - d[0] * k),
            tau * (e[1] - d[1] * k),
            tau * (e[2] - d[2] * k),
        ]
    })
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn normalize(a: [f32; 3]) -> [f32; 3] {
    let l = dot(a, a).sqrt();
    [a[0] / l, a[1] / l, a[2] / l]
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// What the tangent frame's first axis t follows (the kernel's ω0 is measured from it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Orientation {
    /// The global `direction` projected on the tangent plane.
    Direction,
    /// The direction of greatest principal curvature (a line field), per vertex, interpolated.
    Curvature,
    /// The mesh's own tangents (a glTF's TANGENT attribute).
    Tangent,
}

impl Orientation {
    pub const ALL: [Orientation; 3] = [
        Orientation::Direction,
        Orientation::Curvature,
        Orientation::Tangent,
    ];
    pub fn name(self) -> &'static str {
        match self {
            Orientation::Direction => "direction",
            Orientation::Curvature => "curvature",
            Orientation::Tangent => "tangent",
        }
    }
    pub fn id(self) -> u32 {
        self as u32
    }
}

/// A line field's value at a point as the symmetric tensor w d dᵀ, stored [xx, yy, zz, xy, xz,
/// yz]: unlike d it does not care about d's sign, so it interpolates across a triangle whose
/// corners disagree in sign; w in [0, 1] says how sure the field is (0 at an umbilic).
pub type Guide = [f32; 6];

/// w d dᵀ as a [`Guide`].
pub fn line_tensor(d: [f32; 3], w: f32) -> Guide {
    [
        w * d[0] * d[0],
        w * d[1] * d[1],
        w * d[2] * d[2],
        w * d[0] * d[1],
        w * d[0] * d[2],
        w * d[1] * d[2],
    ]
}

fn guide_times(g: &Guide, v: [f32; 3]) -> [f32; 3] {
    [
        g[0] * v[0] + g[3] * v[1] + g[4] * v[2],
        g[3] * v[0] + g[1] * v[1] + g[5] * v[2],
        g[4] * v[0] + g[5] * v[1] + g[2] * v[2],
    ]
}

/// Under a mesh's line field the global direction keeps this weight, so where the field fades
/// (umbilics, flat parts) the frame turns to the direction smoothly, not with a seam.
pub const DIRECTION_FALLBACK: f32 = 1e-3;

/// Under the direction a second axis keeps this weight: it takes over only where the direction's
/// projection really vanishes (|Pd|² below it: n within 0.02° of the direction), smoothly. Not
/// smaller: f32 rounding in the projected tensor is about 1e-8.
pub const AXIS_FALLBACK: f32 = 1e-7;

/// The direction's own guide: d dᵀ plus [`AXIS_FALLBACK`] times a second axis e ⊥ d (the
/// coordinate axis least along d, made perpendicular). Computed once per frame (the uniform).
pub fn direction_guide(direction: [f32; 3]) -> Guide {
    let d = normalize(direction);
    let axis = if d[0].abs() <= d[1].abs() && d[0].abs() <= d[2].abs() {
        [1.0, 0.0, 0.0]
    } else if d[1].abs() <= d[2].abs() {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let k = dot(axis, d);
    let e = normalize([axis[0] - k * d[0], axis[1] - k * d[1], axis[2] - k * d[2]]);
    let (a, b) = (line_tensor(d, 1.0), line_tensor(e, AXIS_FALLBACK));
    std::array::from_fn(|i| a[i] + b[i])
}

/// The guide a fragment's frame follows: the direction's, or a mesh's line field with the
/// direction's under it.
pub fn frame_guide(orientation: Orientation, vertex_guide: &Guide, direction: &Guide) -> Guide {
    match orientation {
        Orientation::Direction => *direction,
        _ => std::array::from_fn(|i| vertex_guide[i] + DIRECTION_FALLBACK * direction[i]),
    }
}

/// The frame's first axis at n: the dominant direction of the guide on the tangent plane, the
/// larger eigenvector of (P G P), P = I - n nᵀ, in closed form on any basis (e1, e2) of the plane
/// (the result does not depend on the basis), signed to agree with the direction d: for the
/// direction's own guide this is Pd / |Pd|. Noise and intensity do not depend on the sign (the
/// kernel's real part is even); phase and phasor outputs flip with it.
pub fn guided_axis(n: [f32; 3], guide: &Guide, d: [f32; 3]) -> [f32; 3] {
    let a = if n[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let k = dot(a, n);
    let e1 = normalize([a[0] - k * n[0], a[1] - k * n[1], a[2] - k * n[2]]);
    let e2 = cross(n, e1);
    let (g1, g2) = (guide_times(guide, e1), guide_times(guide, e2));
    let (m11, m12, m22) = (dot(e1, g1), dot(e1, g2), dot(e2, g2));
    let theta = 0.5 * (2.0 * m12).atan2(m11 - m22);
    let (s, c) = theta.sin_cos();
    let t = [
        c * e1[0] + s * e2[0],
        c * e1[1] + s * e2[1],
        c * e1[2] + s * e2[2],
    ];
    if dot(t, d) < 0.0 { t.map(|x| -x) } else { t }
}

/// A tangent frame (t, b = n × t) at normal n following `direction` (see [`guided_axis`]).
pub fn tangent_frame(n: [f32; 3], direction: [f32; 3]) -> ([f32; 3], [f32; 3]) {
    let t = guided_axis(n, &direction_guide(direction), direction);
    (t, cross(n, t))
}

/// The line field the frame follows on `mesh` (one guide per vertex) for `orientation`: none
/// for the direction; for curvature the shape's exact principal directions where it has them,
/// else estimated from the mesh; for tangent the file's TANGENT attribute, or an error saying the
/// mesh has none.
pub fn mesh_guides(
    mesh: &crate::mesh::Mesh,
    orientation: Orientation,
) -> Result<Option<Vec<Guide>>, String> {
    use crate::mesh::orientation::{principal_directions, tangent_directions};
    match orientation {
        Orientation::Direction => Ok(None),
        Orientation::Curvature if mesh.principal.len() == mesh.positions.len() => {
            Ok(Some(mesh.principal.clone()))
        }
        Orientation::Curvature => Ok(Some(principal_directions(mesh))),
        Orientation::Tangent => tangent_directions(mesh).map(Some).ok_or_else(|| {
            format!(
                "mesh '{}' has no tangents (a glTF TANGENT attribute): the frame follows the direction",
                mesh.name
            )
        }),
    }
}

impl SurfaceNoise {
    pub fn new(params: &Params, falloff: Falloff, direction: [f32; 3]) -> Self {
        Self {
            shape: KernelShape::new(params),
            falloff,
            direction: normalize(direction),
            orientation: Orientation::Direction,
            output: params.output,
        }
    }

    pub fn with_orientation(self, orientation: Orientation) -> Self {
        Self {
            orientation,
            ..self
        }
    }

    /// The frame (t, b) at normal n where the mesh's line field is `vertex_guide` (interpolated;
    /// ignored when the frame follows the direction).
    pub fn frame(&self, n: [f32; 3], vertex_guide: &Guide) -> ([f32; 3], [f32; 3]) {
        let guide = frame_guide(
            self.orientation,
            vertex_guide,
            &direction_guide(self.direction),
        );
        let t = guided_axis(n, &guide, self.direction);
        (t, cross(n, t))
    }

    /// The grid query radius: a sample counts when |d| < r and its projection lies in the
    /// support, an ellipse of semi-axes r and r · aspect (the circle r of the kernel's frame).
    pub fn reach(&self) -> f32 {
        let longest = self.shape.aspect.max(1.0);
        self.shape.radius * (longest * longest + 1.0).sqrt()
    }

    /// Whether a lookup cell (centre, half its side) can hold a sample inside the slab |d| < r
    /// and the support's circumscribed circle at p with normal n: the cell's extent along n is
    /// half (|nx| + |ny| + |nz|), its bounding sphere's radius half √3; the margin keeps the test
    /// conservative under rounding (shaders/surface.wgsl `cell_in_reach`, the same arithmetic).
    pub fn cell_in_reach(&self, centre: [f32; 3], half: f32, p: [f32; 3], n: [f32; 3]) -> bool {
        let k = &self.shape;
        let margin = 1e-3 * k.radius;
        let x = [centre[0] - p[0], centre[1] - p[1], centre[2] - p[2]];
        let d = dot(x, n);
        if d.abs() > k.radius + half * (n[0].abs() + n[1].abs() + n[2].abs()) + margin {
            return false;
        }
        let q = [x[0] - d * n[0], x[1] - d * n[1], x[2] - d * n[2]];
        let reach = k.radius * k.aspect.max(1.0) + half * 1.732_050_8 + margin;
        dot(q, q) <= reach * reach
    }

    /// One sample's contribution at p with normal n and frame (t, b), or None where it lies
    /// outside the support (it is not counted toward the cap).
    pub fn sample_contribution(
        &self,
        s: &GridSample,
        p: [f32; 3],
        n: [f32; 3],
        t: [f32; 3],
        b: [f32; 3],
        fk: &FilteredKernel,
    ) -> Option<[f32; 2]> {
        let x = [
            s.position[0] - p[0],
            s.position[1] - p[1],
            s.position[2] - p[2],
        ];
        let k = &self.shape;
        let d = dot(x, n);
        if d.abs() >= k.radius {
            return None;
        }
        let q = [x[0] - d * n[0], x[1] - d * n[1], x[2] - d * n[2]];
        // The kernel is evaluated at p - x_k, in tangent-plane coordinates, in its own frame.
        let (du, dv) = k.to_kernel_frame(-dot(q, t), -dot(q, b));
        let d2 = du * du + dv * dv;
        if d2 >= k.radius * k.radius {
            return None;
        }
        let falloff = falloff_weight(d, self.falloff, k.pi_a2, k.radius, k.is_smooth());
        let g = k.kernel_value(fk, du, dv, d2, s.orientation);
        let w = s.weight * falloff;
        Some([w * g[0], w * g[1]])
    }

    /// The kernel filtered at a point with frame (t, b) whose screen derivatives are `dp`
    /// (`unfiltered`: the left half of a compare view).
    pub fn filtered_kernel(
        &self,
        dp: [[f32; 3]; 2],
        t: [f32; 3],
        b: [f32; 3],
        unfiltered: bool,
    ) -> FilteredKernel {
        if unfiltered {
            let shape = KernelShape {
                filtering: Filtering::None,
                ..self.shape
            };
            return shape.filter(Sym2::ZERO);
        }
        let j = tangent_jacobian(dp, t, b);
        self.shape
            .filter(Sym2::footprint(j, self.shape.filter_width))
    }

    /// The noise at p with normal n (unit) and screen derivatives `dp`, and how many samples
    /// were counted (at most [`MAX_VISITS`]; reaching it means the cap cut the sum); the frame
    /// follows the direction.
    pub fn surface_noise(
        &self,
        grid: &Grid,
        p: [f32; 3],
        n: [f32; 3],
        dp: [[f32; 3]; 2],
        unfiltered: bool,
    ) -> SurfaceValue {
        self.surface_noise_guided(grid, p, n, &[0.0; 6], dp, unfiltered)
    }

    /// The same where the mesh's line field is `vertex_guide`.
    pub fn surface_noise_guided(
        &self,
        grid: &Grid,
        p: [f32; 3],
        n: [f32; 3],
        vertex_guide: &Guide,
        dp: [[f32; 3]; 2],
        unfiltered: bool,
    ) -> SurfaceValue {
        let (t, b) = self.frame(n, vertex_guide);
        let kernel = self.filtered_kernel(dp, t, b, unfiltered);
        let mut sum = [0.0, 0.0];
        let in_reach = |centre, half| self.cell_in_reach(centre, half, p, n);
        let visits = grid.query_culled(p, self.reach(), MAX_VISITS, in_reach, |s| {
            match self.sample_contribution(s, p, n, t, b, &kernel) {
                Some(g) => {
                    sum = [sum[0] + g[0], sum[1] + g[1]];
                    true
                }
                None => false,
            }
        });
        SurfaceValue {
            sum,
            visits,
            kernel,
        }
    }
}

/// How many samples the lookup meets at a set of surface points: those in the cells it reads,
/// those within its reach (the ball of radius `reach`), those that can contribute (inside the
/// support: what it visits and the cap counts), and how often the cap was hit.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VisitStats {
    pub points: usize,
    /// Samples in the cells the lookup reads (their positions are read).
    pub mean_in_cells: f64,
    pub mean_in_reach: f64,
    pub mean_contributing: f64,
    pub max_contributing: u32,
    pub cap_hits: usize,
}

impl SurfaceNoise {
    /// [`VisitStats`] over `points` (position, unit normal), unfiltered.
    pub fn visit_statistics(
        &self,
        grid: &Grid,
        points: impl IntoIterator<Item = ([f32; 3], [f32; 3])>,
    ) -> VisitStats {
        let mut stats = VisitStats::default();
        let (mut in_reach, mut contributing) = (0u64, 0u64);
        for (p, n) in points {
            let (t, b) = self.frame(n, &[0.0; 6]);
            let kernel = self.filtered_kernel([[0.0; 3]; 2], t, b, true);
            let mut reached = 0u64;
            let cell_test = |centre, half| self.cell_in_reach(centre, half, p, n);
            let counted = grid.query_culled(p, self.reach(), MAX_VISITS, cell_test, |s| {
                reached += 1;
                self.sample_contribution(s, p, n, t, b, &kernel).is_some()
            });
            stats.mean_in_cells += grid.count_in_cells(p, self.reach(), cell_test) as f64;
            stats.points += 1;
            in_reach += reached;
            contributing += u64::from(counted);
            stats.max_contributing = stats.max_contributing.max(counted);
            stats.cap_hits += usize::from(counted >= MAX_VISITS);
        }
        let n = stats.points.max(1) as f64;
        stats.mean_in_reach = in_reach as f64 / n;
        stats.mean_in_cells /= n;
        stats.mean_contributing = contributing as f64 / n;
        stats
    }
}

/// The weight factor of a sample at distance d (|d| < r) from the tangent plane. With the smooth
/// truncation the Gaussian is windowed like the kernel, so the noise is continuous in p.
pub fn falloff_weight(d: f32, falloff: Falloff, pi_a2: f32, radius: f32, is_smooth: bool) -> f32 {
    match falloff {
        Falloff::Gaussian => (-pi_a2 * d * d).exp() * truncation_window(d * d, radius, is_smooth),
        Falloff::Linear => 1.0 - d.abs() / radius,
    }
}

/// ∫ f(d)^power dd over |d| < r, by the midpoint rule on the f32 falloff the noise uses.
fn falloff_integral(params: &Params, falloff: Falloff, power: i32) -> f64 {
    let r = support_radius(params.a);
    let pi_a2 = PI * params.a * params.a;
    let smooth = params.truncation == Truncation::Smooth;
    let n = 4000;
    let step = 2.0 * f64::from(r) / f64::from(n);
    (0..n)
        .map(|i| {
            let d = (-f64::from(r) + (f64::from(i) + 0.5) * step) as f32;
            f64::from(falloff_weight(d, falloff, pi_a2, r, smooth)).powi(power)
        })
        .sum::<f64>()
        * step
}

/// ∫ f(d)² dd over |d| < r.
pub fn falloff_energy(params: &Params, falloff: Falloff) -> f64 {
    falloff_integral(params, falloff, 2)
}

/// σ² of the surface noise for samples of density λ3 (per unit volume): see the module doc.
pub fn surface_variance(params: &Params, falloff: Falloff, density: f64) -> f64 {
    density
        * stats::WEIGHT_SECOND_MOMENT
        * falloff_energy(params, falloff)
        * stats::kernel_energy(params)
}

/// The sample density λ3 that gives `params.impulses` impulses per kernel on the tangent plane:
/// λ2 = λ3 ∫ f dd = impulses / (π r² aspect) (∫ f dd is about 1/a for the Gaussian, r for the
/// linear).
pub fn density_for(params: &Params, falloff: Falloff) -> f64 {
    let lambda2 = f64::from(super::plane::impulse_density(params));
    lambda2 / falloff_integral(params, falloff, 1)
}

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

/// Bridson's packing fraction for the default strategy (sphere): the count is about
/// φ V / (π/6 r³), which gives the sample radius for a wanted density.
const SPHERE_PACKING: f64 = 0.365;

/// Meshes are scaled so the largest edge of their bounding box is this many units, centred on the
/// origin: the noise parameters then mean the same on every mesh (a = 0.05 gives a kernel radius
/// of 19.5 units, as 19.5 pixels in the plane view).
pub const OBJECT_SIZE: f32 = 256.0;

/// The sampler's parameters: the cube [-S/2 - r, S/2 + r]³ (S = [`OBJECT_SIZE`], r the kernel
/// radius, so every surface point has its full neighbourhood), whatever the mesh. The samples are
/// a function of the parameters and the seed alone, never of the mesh: that is what makes the
/// noise setup-free (two meshes through the same points get the same noise there). The sample
/// radius comes from the density that gives `params.impulses` impulses per kernel.
pub fn sampler_params(params: &Params, falloff: Falloff) -> crate::sampling::PoissonParams<3> {
    let half = f64::from(OBJECT_SIZE) / 2.0 + f64::from(support_radius(params.a));
    sampler_params_in_box(params, falloff, [-half; 3], [half; 3])
}

/// The same in a box of the caller's choice (the statistical tests use a wide, thin slab).
pub fn sampler_params_in_box(
    params: &Params,
    falloff: Falloff,
    min: [f64; 3],
    max: [f64; 3],
) -> crate::sampling::PoissonParams<3> {
    let density = density_for(params, falloff);
    let sample_radius = (SPHERE_PACKING / (std::f64::consts::PI / 6.0 * density)).cbrt();
    crate::sampling::PoissonParams {
        min,
        max,
        seed: u64::from(params.seed),
        ..crate::sampling::PoissonParams::new(sample_radius)
    }
}

impl SurfaceSamples {
    /// The grid (cell = the kernel radius) over the sampler's output.
    pub fn new(
        sampler: &crate::sampling::PoissonParams<3>,
        points: &[[f64; 3]],
        seed: u32,
        kernel_radius: f32,
    ) -> Result<Self, String> {
        let samples = crate::sampling::attributes::with_attributes(points, seed);
        let box_min = sampler.min.map(|x| x as f32);
        let box_max = sampler.max.map(|x| x as f32);
        // Cells of r: finer cells read fewer samples but cost more per cell (r/2 and r/3 drew
        // the bunny 1.6x and 2.7x slower on lavapipe, `bench evolution`).
        let grid = Grid::build(&samples, box_min, box_max, kernel_radius)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_falloff_energy_is_one_over_a_root_two() {
        let p = Params::default();
        let e = falloff_energy(&p, Falloff::Gaussian);
        let expected = 1.0 / (f64::from(p.a) * 2f64.sqrt());
        assert!((e / expected - 1.0).abs() < 1e-3, "{e} vs {expected}");
        let r = f64::from(support_radius(p.a));
        assert!((falloff_energy(&p, Falloff::Linear) / (2.0 * r / 3.0) - 1.0).abs() < 1e-4);
        let lambda3 = density_for(&p, Falloff::Gaussian);
        let lambda2 = f64::from(p.impulses) / (std::f64::consts::PI * r * r);
        // ∫ f dd = erf(√π a r) / a = 0.986 / a with the 5 % cut.
        let ratio = lambda3 / (lambda2 * f64::from(p.a));
        assert!((1.005..1.02).contains(&ratio), "{ratio}");
    }

    #[test]
    fn tangent_frame_is_orthonormal_and_follows_the_direction() {
        for n in [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], normalize([1.0, 2.0, 3.0])] {
            let (t, b) = tangent_frame(n, [0.0, 1.0, 0.0]);
            assert!(dot(t, n).abs() < 1e-6 && dot(b, n).abs() < 1e-6 && dot(t, b).abs() < 1e-6);
            assert!((dot(t, t) - 1.0).abs() < 1e-5 && (dot(b, b) - 1.0).abs() < 1e-5);
        }
        let (t, _) = tangent_frame([0.0, 0.0, 1.0], [0.0, 1.0, 0.0]);
        assert!((t[1] - 1.0).abs() < 1e-6 && t[0].abs() < 1e-6, "{t:?}");
    }

    /// The angle in degrees between t and the direction's projection Pd at n.
    fn frame_error(n: [f32; 3], d: [f32; 3]) -> f32 {
        let (t, _) = tangent_frame(n, d);
        let k = dot(d, n);
        let pd = normalize([d[0] - k * n[0], d[1] - k * n[1], d[2] - k * n[2]]);
        dot(t, pd).clamp(-1.0, 1.0).acos().to_degrees()
    }

    #[test]
    fn the_frame_follows_the_direction_up_to_its_singular_point_with_no_ring() {
        // The old frame switched axes where |n·d| > 0.999: a ring 2.6° around the pole where
        // t jumped. Now t is Pd/|Pd| until the projection really vanishes.
        let d = [0.0, 1.0, 0.0];
        for degrees in [90.0f32, 30.0, 5.0, 2.6, 2.0, 1.0, 0.5] {
            let polar = degrees.to_radians();
            for k in 0..16 {
                let azimuth = k as f32 * std::f32::consts::TAU / 16.0;
                let n = [
                    polar.sin() * azimuth.cos(),
                    polar.cos(),
                    polar.sin() * azimuth.sin(),
                ];
                let e = frame_error(n, d);
                assert!(e < 0.5, "{e}° off at {degrees}° from the pole");
            }
        }
        // Continuity: along a meridian through the pole region, t never jumps by more than the
        // step's own turn except within the fallback's cap (0.02°).
        let mut previous: Option<[f32; 3]> = None;
        for i in 0..2000 {
            let polar = (0.3 + 10.0 * i as f32 / 2000.0).to_radians();
            let n = [polar.sin(), polar.cos(), 0.0];
            let (t, _) = tangent_frame(n, d);
            if let Some(p) = previous {
                assert!(dot(p, t) > 0.999, "t jumped at {}°", polar.to_degrees());
            }
            previous = Some(t);
        }
        // At the pole itself the frame is still orthonormal and finite.
        let (t, b) = tangent_frame([0.0, 1.0, 0.0], d);
        assert!(t.iter().chain(&b).all(|x| x.is_finite()));
        assert!((dot(t, t) - 1.0).abs() < 1e-5 && dot(t, [0.0, 1.0, 0.0]).abs() < 1e-5);
    }

    #[test]
    fn a_line_field_is_followed_whatever_the_sign_of_its_corners() {
        let noise = SurfaceNoise::new(&Params::default(), Falloff::Gaussian, [0.0, 1.0, 0.0])
            .with_orientation(Orientation::Curvature);
        let n = [0.0, 0.0, 1.0];
        let line = normalize([1.0, 1.0, 0.0]);
        // Two corners with opposite signs interpolate to the same tensor.
        let (a, b) = (line_tensor(line, 1.0), line_tensor(line.map(|x| -x), 1.0));
        let mid: Guide = std::array::from_fn(|i| 0.5 * (a[i] + b[i]));
        let (t, _) = noise.frame(n, &mid);
        assert!(dot(t, line).abs() > 0.9999, "{t:?}");
        // Where the field fades (an umbilic) the direction takes over.
        let (t, _) = noise.frame(n, &[0.0; 6]);
        assert!(dot(t, [0.0, 1.0, 0.0]) > 0.9999, "{t:?}");
    }
}
