//! Which lights can reach a point: the reference's answer to many ranged lights. A light
//! with a `range` adds exactly nothing beyond it (its window is 0 there:
//! docs/shading-notes.md, "Light range"), so a surfel needs only the lights whose range
//! holds it. A uniform grid over the ranged lights' boxes lists, for each cell, those
//! whose box touches it and every light without a range, in ascending order: the sum over
//! a cell's list adds the same terms in the same order as the sum over every light, less
//! terms that are exactly zero, so the colour is the same to the bit.

use glam::DVec3;

use crate::render::skips::RANGED_TILES_FROM;
use crate::scene::LightState;
use crate::scene::LightType;

/// The most list entries a grid may hold before its cells are made larger.
const MAX_ENTRIES: usize = 1 << 24;
/// The most cells along one axis.
const MAX_CELLS_PER_AXIS: usize = 128;

/// The lights that can reach each point of space.
pub struct Reach {
    /// Every light, for a frame with too few ranged lights to grid.
    all: Vec<u32>,
    grid: Option<Grid>,
}

struct Grid {
    origin: DVec3,
    cell: f64,
    dims: [usize; 3],
    /// Cell `c`'s lights are `lights[offsets[c]..offsets[c + 1]]`.
    offsets: Vec<u32>,
    lights: Vec<u32>,
}

/// A point or spot light's box: its position, plus and minus its range (widened a
/// little, so rounding cannot cut a point it reaches). None for a light without a range.
fn light_box(light: &LightState) -> Option<(DVec3, DVec3)> {
    let range = light.range.filter(|_| light.kind != LightType::Directional)?;
    let r = DVec3::splat(range * (1.0 + 1e-9));
    Some((light.position - r, light.position + r))
}

impl Reach {
    pub fn new(lights: &[LightState]) -> Self {
        let all = (0..lights.len() as u32).collect();
        let boxes: Vec<Option<(DVec3, DVec3)>> = lights.iter().map(light_box).collect();
        let ranged = boxes.iter().flatten().count();
        let grid = (ranged >= RANGED_TILES_FROM).then(|| Grid::new(&boxes)).flatten();
        Self { all, grid }
    }

    /// The lights that can reach `p`, by index, ascending (a superset: a cell's lights
    /// include those whose box only touches the cell).
    pub fn at(&self, p: DVec3) -> &[u32] {
        match &self.grid {
            Some(grid) => grid.at(p),
            None => &self.all,
        }
    }
}

impl Grid {
    /// None when the boxes are not finite.
    fn new(boxes: &[Option<(DVec3, DVec3)>]) -> Option<Self> {
        let (lo, hi) = boxes.iter().flatten().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), (a, b)| (lo.min(*a), hi.max(*b)),
        );
        if !(lo.is_finite() && hi.is_finite()) {
            return None;
        }
        let extent = (hi - lo).max_element().max(f64::MIN_POSITIVE);
        let everywhere = boxes.iter().filter(|b| b.is_none()).count();
        // Cells about as wide as the mean box, then larger until the lists fit.
        let ranged = boxes.iter().flatten();
        let mean = ranged.clone().map(|(a, b)| (*b - *a).max_element()).sum::<f64>()
            / ranged.count() as f64;
        let mut cell = mean.max(extent / MAX_CELLS_PER_AXIS as f64);
        loop {
            let dims = ((hi - lo) / cell).ceil().max(DVec3::ONE).as_uvec3();
            let dims = [dims.x as usize, dims.y as usize, dims.z as usize];
            let cells: usize = dims.iter().product();
            let spans = |(a, b): &(DVec3, DVec3)| {
                let span = |k: usize| (((b[k] - a[k]) / cell) as usize + 2).min(dims[k]);
                span(0) * span(1) * span(2)
            };
            let entries = cells * everywhere + boxes.iter().flatten().map(spans).sum::<usize>();
            if entries <= MAX_ENTRIES || cells == 1 {
                return Some(Self::fill(boxes, lo, cell, dims));
            }
            cell *= 2.0;
        }
    }

    /// The grid's lists, each light appended to the cells its box touches, in ascending
    /// order of light.
    fn fill(boxes: &[Option<(DVec3, DVec3)>], origin: DVec3, cell: f64, dims: [usize; 3]) -> Self {
        let cells = dims.iter().product::<usize>();
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); cells];
        let mut grid = Self { origin, cell, dims, offsets: Vec::new(), lights: Vec::new() };
        for (i, light_box) in boxes.iter().enumerate() {
            match light_box {
                None => lists.iter_mut().for_each(|list| list.push(i as u32)),
                Some((a, b)) => {
                    let (first, last) = (grid.cell_of(*a), grid.cell_of(*b));
                    for z in first[2]..=last[2] {
                        for y in first[1]..=last[1] {
                            for x in first[0]..=last[0] {
                                lists[grid.index([x, y, z])].push(i as u32);
                            }
                        }
                    }
                }
            }
        }
        grid.offsets = std::iter::once(0)
            .chain(lists.iter().scan(0u32, |n, list| {
                *n += list.len() as u32;
                Some(*n)
            }))
            .collect();
        grid.lights = lists.concat();
        grid
    }

    /// The cell holding `p`, clamped into the grid (a point outside it meets only lights
    /// whose box it lies in, which the nearest cell lists too, or none).
    fn cell_of(&self, p: DVec3) -> [usize; 3] {
        let q = (p - self.origin) / self.cell;
        [0, 1, 2].map(|k| (q[k].max(0.0) as usize).min(self.dims[k] - 1))
    }

    fn index(&self, [x, y, z]: [usize; 3]) -> usize {
        (z * self.dims[1] + y) * self.dims[0] + x
    }

    fn at(&self, p: DVec3) -> &[u32] {
        let c = self.index(self.cell_of(p));
        &self.lights[self.offsets[c] as usize..self.offsets[c + 1] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::reference::shading::{range_window, shade, to_light, Surfel};
    use crate::scene::Material;

    fn lamp(position: DVec3, range: Option<f64>) -> LightState {
        LightState { range, ..LightState::test_point(position) }
    }

    #[test]
    fn a_point_meets_every_light_whose_range_holds_it_and_is_shaded_the_same() {
        let mut lights = Vec::new();
        for k in 0..200 {
            let x = (k % 20) as f64 * 0.5;
            let z = (k / 20) as f64 * 0.5;
            let range = if k == 77 { None } else { Some(0.3 + (k % 7) as f64 * 0.1) };
            lights.push(lamp(DVec3::new(x, 0.0, z), range));
        }
        let reach = Reach::new(&lights);
        assert!(reach.grid.is_some(), "200 ranged lights are gridded");
        let all: Vec<u32> = (0..lights.len() as u32).collect();
        let mut listed = 0;
        for k in 0..4000 {
            let t = k as f64;
            let p = DVec3::new((t * 0.37) % 11.0 - 0.5, (t * 0.11) % 1.2 - 0.6, (t * 0.53) % 6.0);
            let at = reach.at(p);
            assert!(at.windows(2).all(|w| w[0] < w[1]), "ascending at {p}");
            listed += at.len();
            let s = Surfel { position: p, normal: DVec3::Y, view: DVec3::new(0.0, 0.8, 0.6) };
            let (m, visible) = (Material::default(), vec![1.0; lights.len()]);
            let every = shade(&lights, &all, &visible, DVec3::splat(0.1), &m, &s);
            let listed = shade(&lights, at, &visible, DVec3::splat(0.1), &m, &s);
            assert_eq!(every, listed, "the same colour to the bit at {p}");
            for (i, light) in lights.iter().enumerate() {
                let d = to_light(light, p).map_or(0.0, |(_, d)| d);
                if range_window(light.range, d) > 0.0 {
                    assert!(at.contains(&(i as u32)), "light {i} reaches {p} but is not listed");
                }
            }
        }
        assert!(listed < 4000 * 40, "the lists are short: {listed} entries for 4000 points");
    }

    #[test]
    fn few_ranged_lights_are_not_gridded() {
        let lights: Vec<LightState> =
            (0..RANGED_TILES_FROM - 1).map(|k| lamp(DVec3::X * k as f64, Some(1.0))).collect();
        let reach = Reach::new(&lights);
        assert!(reach.grid.is_none());
        assert_eq!(reach.at(DVec3::splat(1e6)).len(), lights.len());
    }
}
