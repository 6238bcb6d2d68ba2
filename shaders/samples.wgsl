// The samples view (the paper's Figure 6): each Poisson-disk sample is a sphere of radius r/2
// drawn as a camera-facing quad with a sphere impostor, so no two spheres overlap; the box's edges
// as lines. Instance data: position and weight.

// src/gpu/samples_pass.rs CameraUniform.
struct Camera {
    view_proj: mat4x4<f32>,
    // xyz: the camera's right axis; w: the spheres' radius.
    right: vec4<f32>,
    up: vec4<f32>,
}

@group(0) @binding(0) var<uniform> camera: Camera;

struct SphereOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) corner: vec2<f32>,
    @location(1) colour: vec3<f32>,
}

@vertex
fn vs_sphere(@builtin(vertex_index) index: u32, @location(0) centre: vec3<f32>, @location(1) weight: f32) -> SphereOut {
    var corners = array<vec2<f32>, 6>(
        vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(1.0, 1.0),
        vec2(-1.0, -1.0), vec2(1.0, 1.0), vec2(-1.0, 1.0));
    let c = corners[index];
    let world = centre + (camera.right.xyz * c.x + camera.up.xyz * c.y) * camera.right.w;
    var out: SphereOut;
    out.clip = camera.view_proj * vec4<f32>(world, 1.0);
    out.corner = c;
    // Weight -1 blue, +1 orange (linear colours).
    out.colour = mix(vec3(0.05, 0.2, 0.75), vec3(0.95, 0.35, 0.05), weight * 0.5 + 0.5);
    return out;
}

@fragment
fn fs_sphere(in: SphereOut) -> @location(0) vec4<f32> {
    let d2 = dot(in.corner, in.corner);
    if d2 > 1.0 {
        discard;
    }
    let normal = vec3(in.corner, sqrt(1.0 - d2));
    let light = 0.2 + 0.8 * max(dot(normal, normalize(vec3(0.4, 0.5, 0.75))), 0.0);
    return vec4<f32>(encoded(in.colour * light), 1.0);
}

// The colour target holds sRGB-encoded values (gpu/target.rs COLOUR_FORMAT).
fn encoded(c: vec3<f32>) -> vec3<f32> {
    let low = c * 12.92;
    let high = 1.055 * pow(max(c, vec3(0.0031308)), vec3(1.0 / 2.4)) - 0.055;
    return select(high, low, c <= vec3(0.0031308));
}

@vertex
fn vs_line(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return camera.view_proj * vec4<f32>(position, 1.0);
}

@fragment
fn fs_line() -> @location(0) vec4<f32> {
    return vec4<f32>(encoded(vec3(0.5)), 1.0);
}
