// The tangent frame and the footprint's Jacobian the surface methods share
// (src/noise/surface/frame.rs, the same names). Composed before the methods and surface.wgsl.

const ORIENTATION_DIRECTION: u32 = 0u;
// Under a mesh's line field the direction keeps this weight (surface::DIRECTION_FALLBACK).
const DIRECTION_FALLBACK: f32 = 0.001;

fn guide_times(diag: vec3<f32>, off: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    return vec3(diag.x * v.x + off.x * v.y + off.y * v.z,
                off.x * v.x + diag.y * v.y + off.z * v.z,
                off.y * v.x + off.z * v.y + diag.z * v.z);
}

// The frame's first axis at n: the larger eigenvector of the guide on the tangent plane, signed
// to agree with the direction (guided_axis).
fn guided_axis(n: vec3<f32>, diag: vec3<f32>, off: vec3<f32>, d: vec3<f32>) -> vec3<f32> {
    let a = select(vec3(0.0, 1.0, 0.0), vec3(1.0, 0.0, 0.0), abs(n.x) < 0.9);
    let e1 = normalize(a - dot(a, n) * n);
    let e2 = cross(n, e1);
    let g1 = guide_times(diag, off, e1);
    let g2 = guide_times(diag, off, e2);
    let theta = 0.5 * atan2(2.0 * dot(e1, g2), dot(e1, g1) - dot(e2, g2));
    let t = cos(theta) * e1 + sin(theta) * e2;
    return select(t, -t, dot(t, d) < 0.0);
}

// The tangent axis t at n from the mesh's interpolated line field, or from the direction
// (SurfaceNoise::frame with frame_guide).
fn fragment_axis(n: vec3<f32>, guide_diag: vec3<f32>, guide_off: vec3<f32>) -> vec3<f32> {
    var diag = surface.direction_guide_diag.xyz;
    var off = surface.direction_guide_off.xyz;
    if surface.orientation != ORIENTATION_DIRECTION {
        diag = guide_diag + DIRECTION_FALLBACK * diag;
        off = guide_off + DIRECTION_FALLBACK * off;
    }
    return guided_axis(n, diag, off, surface.direction.xyz);
}

// The screen derivatives dp/dx, dp/dy projected on the frame (t, b): (j00, j01, j10, j11), rows
// t and b, columns x and y (tangent_jacobian).
fn tangent_jacobian(dpx: vec3<f32>, dpy: vec3<f32>, t: vec3<f32>, b: vec3<f32>) -> vec4<f32> {
    return vec4(dot(dpx, t), dot(dpy, t), dot(dpx, b), dot(dpy, b));
}

// The footprint s² J Jᵀ of a 2 × 2 Jacobian (j00, j01, j10, j11) as (xx, xy, yy)
// (Sym2::footprint).
fn jacobian_footprint(j: vec4<f32>, s: f32) -> vec3<f32> {
    let s2 = s * s;
    return s2 * vec3(j.x * j.x + j.y * j.y, j.x * j.z + j.y * j.w, j.z * j.z + j.w * j.w);
}

// The footprint on the tangent plane (tangent_jacobian + Sym2::footprint).
fn tangent_footprint(dpx: vec3<f32>, dpy: vec3<f32>, t: vec3<f32>, b: vec3<f32>, s: f32) -> vec3<f32> {
    return jacobian_footprint(tangent_jacobian(dpx, dpy, t, b), s);
}
