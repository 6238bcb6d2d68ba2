//! The surface noise (CPU twins, and GPU renders where a property is the pass's): on a flat
//! square (`flat`), its setup-free properties (`setup_free`), the three methods side by side
//! (`methods`), the moving surface and orientation fields (`evolution`), the lookup (`lookup`) and
//! its cap (`visit_cap`), and the bump's gradient (`bump`, `bump_methods`).

mod bump;
mod bump_methods;
mod evolution;
mod flat;
mod lookup;
mod methods;
mod setup_free;
mod visit_cap;
