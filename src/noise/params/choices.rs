//! The named choices among the parameters: kernel, filtering, output, surface method and
//! truncation, each with the name its doors use and the number its shaders use.

use serde::{Deserialize, Serialize};

/// Which kernel filters the impulses (paper section 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kernel {
    /// The anisotropic Gabor kernel of eq. 3, oriented by `omega0`.
    Gabor,
    /// The Gabor kernel with an orientation drawn per impulse, uniform in [0, 2π) (section 2.4).
    Isotropic,
    /// Lewis' smooth cosine kernel, eq. 1, scaled to the Gabor kernel's support radius.
    Cosine,
    /// The Gabor kernel with an anisotropic Gaussian envelope (eq. 13): `aspect` times longer
    /// across ω0 than along it (`a` keeps its meaning along ω0).
    Anisotropic,
}

/// How the kernel is filtered by the pixel's footprint (section 3.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Filtering {
    /// Point sampling: one evaluation per pixel, aliasing where the footprint is large.
    None,
    /// The footprint replaced by the circle of its major axis (blurs across the minor one).
    Isotropic,
    /// The exact filtered kernel for the footprint's Gaussian, C' = C + J Σ Jᵀ.
    Anisotropic,
}

/// What the view shows of the complex sum (the imaginary part uses sin for cos).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Output {
    /// The real part: Gabor noise.
    Noise,
    /// The phase of the complex sum, in [-π, π].
    Phase,
    /// Its magnitude.
    Intensity,
    /// A periodic profile of the phase, sin(phase), times the filter's contrast σ'/σ: noise of
    /// constant contrast (phasor noise, Tricard et al. 2019).
    Phasor,
    /// The local frequency the surface method puts on the surface, over F0 (1 in the plane and
    /// for the setup-free noise): where a method squeezes or stretches the noise.
    Distortion,
    /// Lambert's term max(0, N'·l̂) of the bumped normal N' and the light (noise/bump.rs), in
    /// grey: with bump 0, N·l̂ (in the plane l̂'s z everywhere).
    Shading,
}

/// How the noise is put on a surface (surface mode only; the plane is its own texture).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Method {
    /// The paper's noise: the 3D samples projected on each fragment's tangent plane (section 3).
    #[serde(rename = "setup-free")]
    SetupFree,
    /// 3D Gabor noise at the fragment's point from the same samples (Lagae and Drettakis 2011):
    /// the surface cuts a 3D texture.
    #[serde(rename = "solid")]
    Solid,
    /// The plane's 2D noise through the mesh's texture coordinates (TEXCOORD_0).
    #[serde(rename = "uv")]
    Uv,
}

impl Method {
    pub const ALL: [Method; 3] = [Method::SetupFree, Method::Solid, Method::Uv];
    pub fn name(self) -> &'static str {
        match self {
            Method::SetupFree => "setup-free",
            Method::Solid => "solid",
            Method::Uv => "uv",
        }
    }
    /// The number the shaders use for this method.
    pub fn id(self) -> u32 {
        self as u32
    }
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }
}

impl Filtering {
    pub const ALL: [Filtering; 3] = [
        Filtering::None,
        Filtering::Isotropic,
        Filtering::Anisotropic,
    ];
    pub fn name(self) -> &'static str {
        match self {
            Filtering::None => "none",
            Filtering::Isotropic => "isotropic",
            Filtering::Anisotropic => "anisotropic",
        }
    }
    pub fn id(self) -> u32 {
        self as u32
    }
}

impl Output {
    pub const ALL: [Output; 6] = [
        Output::Noise,
        Output::Phase,
        Output::Intensity,
        Output::Phasor,
        Output::Distortion,
        Output::Shading,
    ];
    pub fn name(self) -> &'static str {
        match self {
            Output::Noise => "noise",
            Output::Phase => "phase",
            Output::Intensity => "intensity",
            Output::Phasor => "phasor",
            Output::Distortion => "distortion",
            Output::Shading => "shading",
        }
    }
    pub fn id(self) -> u32 {
        self as u32
    }
}

/// How the Gabor kernel is cut at its support radius.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Truncation {
    /// The 2009 reference's cut where the Gaussian falls to 5 % of its peak (a visible step).
    Hard,
    /// A window 1/2 + 1/2 cos(π d²/r²) that takes the kernel to zero at the radius with a zero
    /// slope (C1, as Blender's Hann window) while keeping its bandwidth.
    Smooth,
}

impl Kernel {
    pub const ALL: [Kernel; 4] = [
        Kernel::Gabor,
        Kernel::Isotropic,
        Kernel::Cosine,
        Kernel::Anisotropic,
    ];
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Gabor => "gabor",
            Kernel::Isotropic => "isotropic",
            Kernel::Cosine => "cosine",
            Kernel::Anisotropic => "anisotropic",
        }
    }
    /// The number the shaders use for this kernel.
    pub fn id(self) -> u32 {
        self as u32
    }
}

impl Truncation {
    pub const ALL: [Truncation; 2] = [Truncation::Hard, Truncation::Smooth];
    pub fn name(self) -> &'static str {
        match self {
            Truncation::Hard => "hard",
            Truncation::Smooth => "smooth",
        }
    }
    pub fn id(self) -> u32 {
        self as u32
    }
}
