//! The quality settings `footlight bench` sweeps, each a point of the plot.

use crate::scene::{NodeKind, Scene, ShadowFilter};

/// One combination of quality settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quality {
    /// Render at this many times the width and height, then average down.
    pub supersample: u32,
    pub msaa: u32,
    /// The curved primitives: their meshes' segments (and rings) scaled, or exact.
    pub tessellation: Tessellation,
    /// Light culling's cutoff (`--light-cutoff`), or none.
    pub light_cutoff: Option<f64>,
    /// Render into an 8-bit target instead of a float one.
    pub eight_bit: bool,
    /// Every shadow-casting light's map resolution and filter, or the script's own.
    pub shadows: Option<(u32, ShadowFilter)>,
    /// The per-tile lists of lights with a range (exact; off is `--no-skip=lights`).
    pub light_lists: bool,
}

/// How the curved primitives (spheres and cylinders a script tessellated) are drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tessellation {
    /// Meshes of this many times the segments and rings the script asked for.
    Times(f64),
    /// The true surfaces (docs/shading-notes.md, "Exact spheres and cylinders").
    Exact,
}

impl std::fmt::Display for Tessellation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Tessellation::Times(factor) => write!(f, "{factor}"),
            Tessellation::Exact => f.write_str("exact"),
        }
    }
}

impl Quality {
    /// The script's own quality: one sample, its segments, a float target, no cutoff,
    /// its shadow maps, the per-tile light lists.
    pub const SCRIPTS_OWN: Quality = Quality {
        supersample: 1,
        msaa: 1,
        tessellation: Tessellation::Times(1.0),
        light_cutoff: None,
        eight_bit: false,
        shadows: None,
        light_lists: true,
    };

    pub fn label(&self) -> String {
        let cutoff = self.light_cutoff.map_or(String::new(), |c| format!(" cutoff{c}"));
        let target = if self.eight_bit { " 8-bit" } else { "" };
        let lists = if self.light_lists { "" } else { " lists-off" };
        let shadows = match self.shadows {
            Some((resolution, ShadowFilter::Hard)) => format!(" shadows{resolution} hard"),
            Some((resolution, ShadowFilter::Pcf)) => format!(" shadows{resolution} pcf"),
            None => String::new(),
        };
        format!(
            "ss{}x msaa{} tess{}{cutoff}{target}{shadows}{lists}",
            self.supersample, self.msaa, self.tessellation
        )
    }
}

/// The sweep: every combination of supersampling, MSAA and tessellation, and light
/// culling at two cutoffs on the script's own quality; with `shadows` (the scene has
/// shadow-casting lights), every shadow resolution and filter too; with `ranged` (enough
/// lights with a range to list them per tile), the script's own quality without the lists.
pub fn sweep(shadows: bool, ranged: bool) -> Vec<Quality> {
    let base = Quality::SCRIPTS_OWN;
    let mut all = Vec::new();
    for supersample in [1, 2] {
        for msaa in [1, 4] {
            let tessellations = [0.25, 0.5, 1.0, 2.0].map(Tessellation::Times);
            for tessellation in tessellations.into_iter().chain([Tessellation::Exact]) {
                for eight_bit in [false, true] {
                    all.push(Quality { supersample, msaa, tessellation, eight_bit, ..base });
                }
            }
        }
    }
    for cutoff in [0.001, 0.01] {
        all.push(Quality { light_cutoff: Some(cutoff), ..base });
    }
    if shadows {
        for resolution in [256, 512, 1024, 2048] {
            for filter in [ShadowFilter::Hard, ShadowFilter::Pcf] {
                all.push(Quality { shadows: Some((resolution, filter)), ..base });
            }
        }
    }
    if ranged {
        all.push(Quality { light_lists: false, ..base });
    }
    all
}

/// `scene` with every shadow-casting light's maps at `resolution`, read with `filter`.
pub fn with_shadows(scene: &mut Scene, (resolution, filter): (u32, ShadowFilter)) {
    for node in &mut scene.nodes {
        if let NodeKind::Light(light) = &mut node.kind {
            light.shadow.resolution = resolution;
            light.shadow.filter = filter;
        }
    }
}
