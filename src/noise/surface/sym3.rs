//! `Sym3`, a symmetric 3 × 3 matrix: the solid noise's covariances and quadratic forms
//! (solid.rs; shaders/surface_solid.wgsl `Sym3`).

use super::frame::dot;

/// A symmetric 3 × 3 matrix: a 3D covariance or quadratic form.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sym3 {
    pub xx: f32,
    pub yy: f32,
    pub zz: f32,
    pub xy: f32,
    pub xz: f32,
    pub yz: f32,
}

impl Sym3 {
    pub const ZERO: Sym3 = Sym3 {
        xx: 0.0,
        yy: 0.0,
        zz: 0.0,
        xy: 0.0,
        xz: 0.0,
        yz: 0.0,
    };

    /// s I.
    pub fn scalar(s: f32) -> Self {
        Sym3 {
            xx: s,
            yy: s,
            zz: s,
            ..Sym3::ZERO
        }
    }

    /// s I + t v vᵀ.
    pub fn scalar_plus_outer(s: f32, t: f32, v: [f32; 3]) -> Self {
        Sym3 {
            xx: s + t * v[0] * v[0],
            yy: s + t * v[1] * v[1],
            zz: s + t * v[2] * v[2],
            xy: t * v[0] * v[1],
            xz: t * v[0] * v[2],
            yz: t * v[1] * v[2],
        }
    }

    /// s² (a aᵀ + b bᵀ): the footprint of screen derivatives a = dp/dx, b = dp/dy.
    pub fn footprint(dp: [[f32; 3]; 2], s: f32) -> Self {
        let [a, b] = dp;
        let s2 = s * s;
        Sym3 {
            xx: s2 * (a[0] * a[0] + b[0] * b[0]),
            yy: s2 * (a[1] * a[1] + b[1] * b[1]),
            zz: s2 * (a[2] * a[2] + b[2] * b[2]),
            xy: s2 * (a[0] * a[1] + b[0] * b[1]),
            xz: s2 * (a[0] * a[2] + b[0] * b[2]),
            yz: s2 * (a[1] * a[2] + b[1] * b[2]),
        }
    }

    pub fn trace(&self) -> f32 {
        self.xx + self.yy + self.zz
    }

    pub fn plus(&self, o: &Sym3) -> Sym3 {
        Sym3 {
            xx: self.xx + o.xx,
            yy: self.yy + o.yy,
            zz: self.zz + o.zz,
            xy: self.xy + o.xy,
            xz: self.xz + o.xz,
            yz: self.yz + o.yz,
        }
    }

    pub fn scaled(&self, k: f32) -> Sym3 {
        Sym3 {
            xx: k * self.xx,
            yy: k * self.yy,
            zz: k * self.zz,
            xy: k * self.xy,
            xz: k * self.xz,
            yz: k * self.yz,
        }
    }

    /// M v.
    pub fn times(&self, v: [f32; 3]) -> [f32; 3] {
        [
            self.xx * v[0] + self.xy * v[1] + self.xz * v[2],
            self.xy * v[0] + self.yy * v[1] + self.yz * v[2],
            self.xz * v[0] + self.yz * v[1] + self.zz * v[2],
        ]
    }

    /// vᵀ M v.
    pub fn quad(&self, v: [f32; 3]) -> f32 {
        dot(v, self.times(v))
    }

    /// The determinant and the inverse, by cofactors.
    pub fn det_inverse(&self) -> (f32, Sym3) {
        let c_xx = self.yy * self.zz - self.yz * self.yz;
        let c_xy = self.xz * self.yz - self.xy * self.zz;
        let c_xz = self.xy * self.yz - self.xz * self.yy;
        let det = self.xx * c_xx + self.xy * c_xy + self.xz * c_xz;
        let inverse = Sym3 {
            xx: c_xx / det,
            yy: (self.xx * self.zz - self.xz * self.xz) / det,
            zz: (self.xx * self.yy - self.xy * self.xy) / det,
            xy: c_xy / det,
            xz: c_xz / det,
            yz: (self.xy * self.xz - self.xx * self.yz) / det,
        };
        (det, inverse)
    }

    /// A B for symmetric A, B, as a general matrix (rows).
    pub fn product(&self, b: &Sym3) -> [[f32; 3]; 3] {
        let columns =
            [[b.xx, b.xy, b.xz], [b.xy, b.yy, b.yz], [b.xz, b.yz, b.zz]].map(|c| self.times(c));
        std::array::from_fn(|row| std::array::from_fn(|col| columns[col][row]))
    }
}

impl Sym3 {
    /// A M for symmetric A and a general M (rows) known to give a symmetric product (C C'⁻¹ C),
    /// read from its upper triangle.
    pub fn product_sym(&self, m: &[[f32; 3]; 3]) -> Sym3 {
        let column = |c: usize| self.times([m[0][c], m[1][c], m[2][c]]);
        let (c0, c1, c2) = (column(0), column(1), column(2));
        Sym3 {
            xx: c0[0],
            yy: c1[1],
            zz: c2[2],
            xy: c1[0],
            xz: c2[0],
            yz: c2[1],
        }
    }
}
