//! The plane's noise on the CPU reference against the papers' formulas and independent
//! measurements: variance and spectrum (`statistics`), filtering against supersampling
//! (`filtering`), several lobes (`lobes`), the per-frame impulses (`tiles`) and the bump's
//! gradient (`bump`).

mod bump;
mod filtering;
mod lobes;
mod statistics;
mod tiles;
