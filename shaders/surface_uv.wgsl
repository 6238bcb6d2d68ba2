// The plane's 2D noise through the mesh's texture coordinates, for comparison
// (src/noise/surface/uv.rs, the same names): eq. 4 on the plane's impulse grid at uv_scale × uv,
// filtered by the pixel's footprint in texture space.

// src/noise/surface/uv.rs DISTORTION_MAX.
const DISTORTION_MAX: f32 = 1024.0;

struct TextureCell {
    cell: vec2<i32>,
    frac: vec2<f32>,
}

// The plane's cell of a point x in noise pixels, in the kernel's frame (texture_cell).
fn texture_cell(k: KernelShape, x: vec2<f32>) -> TextureCell {
    let y = to_kernel_frame(k, x);
    let cell = vec2(y.x / k.radius, y.y / k.radius);
    let base = floor(cell);
    return TextureCell(vec2<i32>(base), cell - base);
}

// How much the map multiplies the kernel's frequency on the surface (texture_stretch): the
// texture Jacobian (tx, ty: its screen x and y columns) over the tangent one (j00, j01, j10, j11).
fn texture_stretch(k: KernelShape, tx: vec2<f32>, ty: vec2<f32>, s: vec4<f32>) -> f32 {
    let det = s.x * s.w - s.y * s.z;
    if !(abs(det) > 1e-30) {
        return DISTORTION_MAX;
    }
    var squared: f32;
    if kernel_is(k, KERNEL_GABOR) || kernel_is(k, KERNEL_ANISOTROPIC) {
        squared = stretched_frequency2(tx, ty, s, det, vec2(k.cos_omega0, k.sin_omega0));
    } else {
        squared = 0.5 * (stretched_frequency2(tx, ty, s, det, vec2(1.0, 0.0))
                         + stretched_frequency2(tx, ty, s, det, vec2(0.0, 1.0)));
    }
    return min(sqrt(squared), DISTORTION_MAX);
}

// |S⁻ᵀ Tᵀ e|²: the squared surface frequency of texture frequency e.
fn stretched_frequency2(tx: vec2<f32>, ty: vec2<f32>, s: vec4<f32>, det: f32, e: vec2<f32>) -> f32 {
    let v = vec2(tx.x * e.x + tx.y * e.y, ty.x * e.x + ty.y * e.y);
    let w = vec2((s.w * v.x - s.z * v.y) / det, (-s.y * v.x + s.x * v.y) / det);
    return w.x * w.x + w.y * w.y;
}

// The texture-coordinate noise at a fragment (SurfaceNoise::uv_value).
fn uv_value(f: Fragment, unfiltered: bool) -> MethodValue {
    let scale = surface.uv_scale;
    let x = vec2(scale * f.uv.x, scale * f.uv.y);
    let tx = vec2(scale * f.duvx.x, scale * f.duvx.y);
    let ty = vec2(scale * f.duvy.x, scale * f.duvy.y);
    var k = surface.shape;
    if unfiltered {
        k.filtering = FILTERING_NONE;
    }
    // Screen to noise pixels as (j00, j01, j10, j11): rows u and v, columns x and y.
    let fk = filter_kernel(k, jacobian_footprint(vec4(tx.x, ty.x, tx.y, ty.y), k.filter_width));
    let cell = texture_cell(surface.shape, x);
    let plane = PlaneNoise(surface.shape, fk, fk, surface.exp_neg_mean, surface.seed, surface.output, 0u);
    let sum = plane_noise(plane, cell.cell, cell.frac, fk);
    let t = fragment_axis(frame_n, f.guide_diag, f.guide_off);
    let b = cross(frame_n, t);
    let stretch = texture_stretch(surface.shape, tx, ty, tangent_jacobian(f.dpx, f.dpy, t, b));
    return MethodValue(sum, 0u, fk.contrast, stretch);
}
