//! How a Poisson-disk run draws its candidates around an active sample: Bridson's annulus, the
//! tighter sphere after Roberts, or uniform random points for comparison (the paper's Figure 5).

/// How the candidates around an active sample are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Strategy {
    /// Uniform in the shell [r, 2r], as Bridson and the paper describe (the reference).
    Annulus,
    /// On the sphere of radius r (1 + ε), after Roberts: candidates packed tight against their
    /// parent, so fewer are needed (small k) and the result is denser.
    Sphere,
    /// Not Poisson-disk: as many points as the sphere strategy's set has, placed uniformly at
    /// random in the box (the paper's Figure 5, left), so the two differ only in where the points
    /// are, never in their number.
    Random,
}

impl Strategy {
    pub const ALL: [Strategy; 3] = [Strategy::Annulus, Strategy::Sphere, Strategy::Random];

    pub fn name(self) -> &'static str {
        match self {
            Strategy::Annulus => "annulus",
            Strategy::Sphere => "sphere",
            Strategy::Random => "random",
        }
    }

    /// About the fraction of the box that balls of radius r/2 around a finished set fill, away
    /// from its faces (measured: `tests/it/sampling/poisson.rs`); the random set has the sphere's count.
    pub fn typical_packing(self) -> f64 {
        match self {
            Strategy::Annulus => 0.31,
            Strategy::Sphere | Strategy::Random => 0.365,
        }
    }

    /// Whether the samples keep the smallest distance r (Random does not).
    pub fn is_poisson_disk(self) -> bool {
        self != Strategy::Random
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The default number of candidates per active sample.
    pub fn default_candidates(self) -> u32 {
        match self {
            Strategy::Annulus => 30,
            Strategy::Sphere | Strategy::Random => 12,
        }
    }
}
