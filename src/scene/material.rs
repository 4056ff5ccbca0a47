//! Phong materials.

use glam::DVec3;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Shading {
    #[default]
    Phong,
}

/// `Ka, Kd, Ks` in linear RGB and the specular exponent (shading.md).
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub ambient: DVec3,
    pub diffuse: DVec3,
    pub specular: DVec3,
    /// Phong exponent, `>= 0`; `pow(0, 0) = 1`.
    pub shininess: f64,
    pub shading: Shading,
}

impl Default for Material {
    /// A light grey plastic: the material of objects given none.
    fn default() -> Self {
        Self {
            ambient: DVec3::splat(0.2),
            diffuse: DVec3::splat(0.8),
            specular: DVec3::splat(0.5),
            shininess: 32.0,
            shading: Shading::Phong,
        }
    }
}
