//! What every stage of the reference reads: the scene and the frame being rendered, and
//! what the render keeps besides its colours ([`Knowledge`]).

use crate::scene::FrameState;
use crate::scene::Scene;

/// The scene and the frame being rendered: what every stage reads.
#[derive(Clone, Copy)]
pub(super) struct SceneFrame<'a> {
    pub(super) scene: &'a Scene,
    pub(super) frame: &'a FrameState,
}

/// What a render keeps besides its colours, as a type: [`Plain`] keeps nothing more, and its
/// code is compiled without the knowing render's work; [`Knowing`] keeps what another
/// correct renderer may show instead (the fragments behind each sample's nearest, the
/// contested ones, the colours at the texture levels another renderer may sample:
/// `ReferenceImage::ranges`), which a reference golden's bounds are made of.
pub(super) trait Knowledge: Send + Sync + 'static {
    const KEEPS: bool;
}

/// The plain render (`ReferenceRenderer::render`).
pub(super) struct Plain;

/// The knowing render (`ReferenceRenderer::render_knowing`).
pub(super) struct Knowing;

impl Knowledge for Plain {
    const KEEPS: bool = false;
}

impl Knowledge for Knowing {
    const KEEPS: bool = true;
}
