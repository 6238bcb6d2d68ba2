//! Random surface fragments for holding the GPU's surface methods to their CPU twins point by
//! point: on a sphere of radius 100 and through the box around it, with random normals, screen
//! derivatives (up to 3 units a pixel), line fields, texture coordinates and their derivatives
//! (up to 6 noise pixels a pixel at `uv_scale`); and fragments at the horizon.

use gabor_lab::noise::surface::{Fragment, line_tensor};
use gabor_lab::sampling::rng::SplitMix64;

/// `count` random fragments from the generator seeded with `seed` (every third one inside the
/// box, the rest on the sphere, facing out).
pub fn random_fragments(seed: u64, count: usize, uv_scale: f32) -> Vec<Fragment> {
    let mut rng = SplitMix64::new(seed);
    let mut next = move |lo: f64, hi: f64| (lo + (hi - lo) * rng.next_f64()) as f32;
    let mut out = Vec::new();
    while out.len() < count {
        let d = [next(-1.0, 1.0), next(-1.0, 1.0), next(-1.0, 1.0)];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if !(0.1..=1.0).contains(&l) {
            continue;
        }
        let n = d.map(|x| x / l);
        let p = if out.len() % 3 == 0 {
            [next(-100.0, 100.0), next(-80.0, 80.0), next(-60.0, 60.0)]
        } else {
            n.map(|x| 100.0 * x)
        };
        let dp = [0, 1].map(|_| [(); 3].map(|()| next(-3.0, 3.0)));
        let texel = 6.0 / f64::from(uv_scale);
        let guide = [next(-1.0, 1.0), next(-1.0, 1.0), next(-1.0, 1.0)];
        let gl = guide.iter().map(|x| x * x).sum::<f32>().sqrt().max(1e-3);
        out.push(Fragment {
            guide: line_tensor(guide.map(|x| x / gl), next(0.0, 1.0)),
            dp,
            uv: [next(0.0, 1.0), next(0.0, 1.0)],
            duv: [0, 1].map(|_| [next(-texel, texel), next(-texel, texel)]),
            ..Fragment::at(p, n)
        });
    }
    out
}

/// Four fragments seen toward the horizon: footprints 10⁴, 10¹², 10³⁰ units and infinite across.
pub fn horizon_fragments(uv_scale: f32) -> Vec<Fragment> {
    [1e4, 1e12, 1e30, f32::INFINITY]
        .map(|scale| Fragment {
            dp: [[scale, 0.0, 0.0], [0.0, 1.0, 0.0]],
            duv: [[scale, 0.0], [0.0, 1.0 / uv_scale]],
            uv: [0.3, 0.6],
            ..Fragment::at([10.0, 0.0, 0.0], [0.0, 0.0, 1.0])
        })
        .to_vec()
}
