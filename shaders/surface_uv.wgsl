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

// The gradient on the surface of a noise read at X = uv_scale uv, from its gradient `plane` in X
// (texture_gradient): G = Jp c, (JpᵀJp) c = Tᵀ ∇_X n, Jp = [dpx dpy], T = [tx ty]; 0 where JpᵀJp
// is singular or nearly (|JpᵀJp| ≤ 1e-6 gxx gyy).
fn texture_gradient(tx: vec2<f32>, ty: vec2<f32>, dpx: vec3<f32>, dpy: vec3<f32>, plane: vec2<f32>) -> vec3<f32> {
    let rhs = vec2(tx.x * plane.x + tx.y * plane.y, ty.x * plane.x + ty.y * plane.y);
    let gxx = dot(dpx, dpx);
    let gxy = dot(dpx, dpy);
    let gyy = dot(dpy, dpy);
    let det = gxx * gyy - gxy * gxy;
    if !(det > 1e-6 * gxx * gyy) {
        return vec3(0.0);
    }
    let c = vec2((gyy * rhs.x - gxy * rhs.y) / det, (gxx * rhs.y - gxy * rhs.x) / det);
    return dpx * c.x + dpy * c.y;
}

// The texture-coordinate noise at a fragment (SurfaceNoise::uv_value); with want_gradient its
// gradient on the surface in noise_gradient (SurfaceNoise::uv_gradient).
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
    var sum: vec2<f32>;
    if want_gradient {
        let g = plane_noise_gradient(plane, cell.cell, cell.frac, fk);
        sum = g.xy;
        noise_gradient = texture_gradient(tx, ty, f.dpx, f.dpy, g.zw);
    } else {
        sum = plane_noise(plane, cell.cell, cell.frac, fk);
    }
    let t = fragment_axis(frame_n, f.guide_diag, f.guide_off);
    let b = cross(frame_n, t);
    let stretch = texture_stretch(surface.shape, tx, ty, tangent_jacobian(f.dpx, f.dpy, t, b));
    return MethodValue(sum, 0u, fk.contrast, stretch);
}
