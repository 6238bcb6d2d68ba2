//! The GPU passes against their CPU twins on the software adapter: the plane (`plane`, its bump
//! and its per-frame impulses), the grid's walks (`grid`), the surface methods (`surface`,
//! `surface_methods`, `surface_bump`), and every WGSL module through naga (`shaders`).

mod grid;
mod plane;
mod plane_bump;
mod plane_tiles;
mod shaders;
mod surface;
mod surface_bump;
mod surface_methods;
