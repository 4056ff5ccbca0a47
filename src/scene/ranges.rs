//! The ranges of the scene's numbers that a script or a file may give: frame rates,
//! durations, sizes, coordinates, clip planes, attenuation terms.

use crate::numbers::{Decimal, MAX_FRAMES};

/// The frame rates a script may set: from one frame in 1000 s to 1000 frames a second.
pub const FPS: Decimal = Decimal::new(0.001, 1000.0);
/// The durations a script may set, in seconds (the frame cap bounds them further).
pub const DURATION: Decimal = Decimal::above(0.0, MAX_FRAMES as f64 * 1000.0);

/// Sizes of primitives (`size`, `radius`, `height`), in scene units.
pub const SIZE: Decimal = Decimal::new(1e-6, 1e6);
/// The largest magnitude of a coordinate a script may give (positions, targets,
/// directions, scales, each component).
pub const MAX_COORDINATE: f64 = 1e9;

/// The camera's clip planes.
pub const CLIP: Decimal = Decimal::new(1e-6, MAX_COORDINATE);
/// Each attenuation term, kc, kl and kq.
pub const ATTENUATION: Decimal = Decimal::new(0.0, 1e6);
