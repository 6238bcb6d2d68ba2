//! The tangent frame a fragment's kernel is oriented in, and its footprint there: the frame's
//! first axis follows the global direction or a mesh's line field (as a tensor, so a field
//! without sign interpolates); the footprint's Jacobian projects the screen derivatives of the
//! surface point on the frame. `shaders/surface.wgsl` has the same functions.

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

pub(crate) fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn normalize(a: [f32; 3]) -> [f32; 3] {
    let l = dot(a, a).sqrt();
    [a[0] / l, a[1] / l, a[2] / l]
}

pub(crate) fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// What the tangent frame's first axis t follows (the kernel's ω0 is measured from it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
