//! The bump tests' yardstick: central differences of a noise against its analytic gradient,
//! scored alike for the plane and every surface method. Where the noise steps at r (the hard
//! cut; the filtered cosine kernel, which filtering widens past the r that still ends it), a
//! difference that straddles a step is no derivative: such a point is told apart by differences
//! over several steps that disagree (by more than 5e-4 of the gradient's RMS) and counted instead
//! of compared. A wrong gradient still fails: the differences agree with each other, not with it.

use gabor_lab::noise::params::Filtering;
use gabor_lab::noise::{Kernel, Params, Truncation};

/// Whether the noise of `params` steps at the kernel's radius r.
pub fn steps_at_r(params: &Params) -> bool {
    params.truncation == Truncation::Hard
        || (params.kernel == Kernel::Cosine && params.filtering != Filtering::None)
}

/// The points compared so far.
#[derive(Default)]
pub struct Differences {
    /// (central difference − analytic, the differences' disagreement, analytic).
    points: Vec<(f64, f64, f64)>,
}

impl Differences {
    /// One component at one point: the central difference over h, how far the differences over
    /// smaller steps are from it, and the analytic gradient.
    pub fn push(&mut self, central: f64, disagreement: f64, analytic: f64) {
        self.points
            .push((central - analytic, disagreement, analytic));
    }

    /// The RMS of the analytic gradient over the points.
    pub fn rms(&self) -> f64 {
        let n = self.points.len() as f64;
        (self.points.iter().map(|p| p.2 * p.2).sum::<f64>() / n).sqrt()
    }

    /// (the worst error over the RMS among the points compared, the fraction straddling a step),
    /// where `steps_at_r` says whether the noise has steps to straddle.
    pub fn score(&self, steps_at_r: bool) -> (f64, f64) {
        let rms = self.rms();
        assert!(rms > 0.0, "the gradient is zero everywhere");
        let straddles = |p: &&(f64, f64, f64)| steps_at_r && p.1 > 5e-4 * rms;
        let steps = self.points.iter().filter(straddles).count();
        let worst = (self.points.iter())
            .filter(|p| !straddles(p))
            .map(|p| p.0.abs())
            .fold(0.0, f64::max);
        (worst / rms, steps as f64 / self.points.len() as f64)
    }
}
