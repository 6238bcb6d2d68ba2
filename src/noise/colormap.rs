//! Colour maps for the display mapping `t = clamp(0.5 + 0.5 n / (3σ), 0, 1)`, as sRGB bytes.
//! `shaders/colormap.wgsl` has the same tables and the same piecewise-linear lookup.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Colormap {
    Gray,
    Viridis,
    Coolwarm,
}

/// Viridis (matplotlib) sampled at t = 0, 0.1, ..., 1.
pub const VIRIDIS: [[u8; 3]; 11] = [
    [0x44, 0x01, 0x54],
    [0x48, 0x24, 0x75],
    [0x41, 0x44, 0x87],
    [0x35, 0x5f, 0x8d],
    [0x2a, 0x78, 0x8e],
    [0x21, 0x91, 0x8c],
    [0x22, 0xa8, 0x84],
    [0x44, 0xbf, 0x70],
    [0x7a, 0xd1, 0x51],
    [0xbd, 0xdf, 0x26],
    [0xfd, 0xe7, 0x25],
];

/// Moreland's diverging cool-warm map sampled at t = 0, 0.25, 0.5, 0.75, 1: zero is grey.
pub const COOLWARM: [[u8; 3]; 5] = [
    [59, 76, 192],
    [124, 159, 249],
    [221, 221, 221],
    [244, 154, 123],
    [180, 4, 38],
];

impl Colormap {
    pub const ALL: [Colormap; 3] = [Colormap::Gray, Colormap::Viridis, Colormap::Coolwarm];

    pub fn name(self) -> &'static str {
        match self {
            Colormap::Gray => "gray",
            Colormap::Viridis => "viridis",
            Colormap::Coolwarm => "coolwarm",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    pub fn id(self) -> u32 {
        self as u32
    }

    /// The sRGB colour of t in [0, 1] (clamped).
    pub fn map(self, t: f32) -> [u8; 3] {
        let t = if t.is_nan() { 0.5 } else { t.clamp(0.0, 1.0) };
        let lerp = |table: &[[u8; 3]]| {
            let x = t * (table.len() - 1) as f32;
            let i = (x.floor() as usize).min(table.len() - 2);
            let f = x - i as f32;
            let mut out = [0u8; 3];
            for c in 0..3 {
                let v = f32::from(table[i][c]) * (1.0 - f) + f32::from(table[i + 1][c]) * f;
                out[c] = v.round() as u8;
            }
            out
        };
        match self {
            Colormap::Gray => {
                let v = (t * 255.0).round() as u8;
                [v, v, v]
            }
            Colormap::Viridis => lerp(&VIRIDIS),
            Colormap::Coolwarm => lerp(&COOLWARM),
        }
    }
}

/// The display mapping of the 2009 reference: `0.5 + 0.5 n / (3σ)`, clamped to [0, 1].
pub fn display_value(n: f32, three_sigma: f32) -> f32 {
    (0.5 + 0.5 * n / three_sigma).clamp(0.0, 1.0)
}

/// The display mapping of each output (`display_output` in colormap.wgsl): the noise as above
/// (3σ the unfiltered deviation, so filtered noise fades toward grey); the phase from -π to π;
/// the intensity from 0 to 3σ; the phasor, in [-1, 1], from -1 to 1; the distortion, a ratio,
/// by its logarithm from 1/4 to 4 (1 in the middle); the shading, Lambert's term, as it is.
pub fn display_output(n: f32, output: crate::noise::params::Output, three_sigma: f32) -> f32 {
    use crate::noise::params::Output;
    let t = match output {
        Output::Noise => return display_value(n, three_sigma),
        Output::Phase => 0.5 + 0.5 * n / std::f32::consts::PI,
        Output::Intensity => n / three_sigma,
        Output::Phasor => 0.5 + 0.5 * n,
        Output::Distortion => 0.5 + 0.25 * n.log2(),
        Output::Shading => n,
    };
    t.clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_and_middle() {
        assert_eq!(Colormap::Gray.map(0.0), [0, 0, 0]);
        assert_eq!(Colormap::Gray.map(1.0), [255, 255, 255]);
        assert_eq!(Colormap::Viridis.map(1.0), VIRIDIS[10]);
        assert_eq!(Colormap::Coolwarm.map(0.5), [221, 221, 221]);
        assert_eq!(display_value(0.0, 4.0), 0.5);
        assert_eq!(display_value(100.0, 4.0), 1.0);
    }
}
