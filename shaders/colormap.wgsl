// Colour maps; src/noise/colormap.rs has the same tables and lookup. Returns sRGB in [0, 1].

const COLORMAP_VIRIDIS: u32 = 1u;
const COLORMAP_COOLWARM: u32 = 2u;

// t for each output (src/noise/colormap.rs display_output); the OUTPUT_* constants are
// noise.wgsl's, repeated here so the samples pass (which has no noise functions) can do without.
fn display_output(n: f32, output: u32, three_sigma: f32) -> f32 {
    var t = 0.5 + 0.5 * n / three_sigma;
    if output == 1u {
        t = 0.5 + 0.5 * n / 3.14159265358979;
    } else if output == 2u {
        t = n / three_sigma;
    } else if output == 3u {
        t = 0.5 + 0.5 * n;
    } else if output == 4u {
        t = 0.5 + 0.25 * log2(n);
    } else if output == 5u {
        t = n;
    }
    return clamp(t, 0.0, 1.0);
}

fn colormap(t_in: f32, which: u32) -> vec3<f32> {
    let t = clamp(t_in, 0.0, 1.0);
    if which == COLORMAP_VIRIDIS {
        var table = array<vec3<f32>, 11>(
            vec3(68.0, 1.0, 84.0), vec3(72.0, 36.0, 117.0), vec3(65.0, 68.0, 135.0),
            vec3(53.0, 95.0, 141.0), vec3(42.0, 120.0, 142.0), vec3(33.0, 145.0, 140.0),
            vec3(34.0, 168.0, 132.0), vec3(68.0, 191.0, 112.0), vec3(122.0, 209.0, 81.0),
            vec3(189.0, 223.0, 38.0), vec3(253.0, 231.0, 37.0));
        let x = t * 10.0;
        let i = min(u32(floor(x)), 9u);
        return mix(table[i], table[i + 1u], x - f32(i)) / 255.0;
    }
    if which == COLORMAP_COOLWARM {
        var table = array<vec3<f32>, 5>(
            vec3(59.0, 76.0, 192.0), vec3(124.0, 159.0, 249.0), vec3(221.0, 221.0, 221.0),
            vec3(244.0, 154.0, 123.0), vec3(180.0, 4.0, 38.0));
        let x = t * 4.0;
        let i = min(u32(floor(x)), 3u);
        return mix(table[i], table[i + 1u], x - f32(i)) / 255.0;
    }
    return vec3(t);
}

// The colour target holds sRGB-encoded values (gpu/target.rs COLOUR_FORMAT): the colour maps
// are sRGB already; light is applied in linear values, between these two.
fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let low = c / 12.92;
    let high = pow((c + 0.055) / 1.055, vec3(2.4));
    return select(high, low, c <= vec3(0.04045));
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let low = c * 12.92;
    let high = 1.055 * pow(max(c, vec3(0.0031308)), vec3(1.0 / 2.4)) - 0.055;
    return select(high, low, c <= vec3(0.0031308));
}
