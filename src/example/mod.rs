//! Noise by example (Galerne, Lagae, Lefebvre and Drettakis 2012, "Gabor Noise by Example"): a
//! photograph's power spectrum estimated by Welch's method and fitted by a table of lobes, whose
//! noise then has the photograph's spectrum in the plane and on any mesh. Pure: no GPU, no UI.
//!
//! - `exemplar.rs`: a PNG or JPEG read into luminance, its header checked before decoding.
//! - `welch.rs`: the Welch spectrum (64 × 64 Hann tiles, half overlapping, DC removed, sum 1) and
//!   the two measures of agreement (Bhattacharyya coefficient, log-power correlation).
//! - `fit.rs`: the lobes: non-negative least squares over a lattice of frequencies at a few
//!   bandwidths, kept to at most 16 lobes by greedy selection.
//! - `task.rs`: the fit as a few steps (decode, Welch, one lattice each), which the CLI, a
//!   desktop thread and the page's worker all run, and its outcome as the app shows it.

pub mod exemplar;
pub mod fit;
pub mod task;
pub mod welch;

pub use exemplar::{Exemplar, ExemplarError};
pub use fit::{Fit, fit_exemplar};
pub use task::{FitOutcome, FitTask};
pub use welch::WelchSpectrum;
