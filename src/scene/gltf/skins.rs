//! glTF skins: each skin's joints and inverse bind matrices, checked and read, and the
//! check that every joint a skinned mesh's vertices name is one of its skin's.

use glam::DMat4;

use super::accessors::{check, Use};
use super::error::GltfError;
use super::nodes::GltfNode;
use crate::scene::deform::Shape;

/// A skin of the file: its joints (indices into the file's `nodes`) and their inverse
/// bind matrices (the identity when the file gives none).
#[derive(Clone, Debug)]
pub struct GltfSkin {
    pub joints: Vec<usize>,
    pub inverse_bind: Vec<DMat4>,
}

/// Every skin of the file.
pub(super) fn read_skins(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
) -> Result<Vec<GltfSkin>, GltfError> {
    doc.skins().map(|skin| read_skin(&skin, buffers)).collect()
}

fn read_skin(skin: &gltf::Skin, buffers: &[Vec<u8>]) -> Result<GltfSkin, GltfError> {
    let place = format!("skins[{}]", skin.index());
    let joints: Vec<usize> = skin.joints().map(|j| j.index()).collect();
    if joints.is_empty() {
        return Err(GltfError::at(place, "has no joints; glTF requires at least one"));
    }
    let inverse_bind = match skin.inverse_bind_matrices() {
        None => vec![DMat4::IDENTITY; joints.len()],
        Some(accessor) => {
            check(&accessor, Use::Matrix, buffers)
                .map_err(|e| e.within(&format!("{place}.inverseBindMatrices")))?;
            let reader = skin.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
            let matrices: Vec<DMat4> = reader
                .read_inverse_bind_matrices()
                .ok_or_else(|| GltfError::at(&place, "its inverseBindMatrices cannot be read"))?
                .map(|m| DMat4::from_cols_array_2d(&m.map(|c| c.map(f64::from))))
                .collect();
            if matrices.len() < joints.len() {
                return Err(GltfError::at(
                    format!("{place}.inverseBindMatrices"),
                    format!(
                        "has {} matrices for {} joints; glTF needs one per joint",
                        matrices.len(),
                        joints.len()
                    ),
                ));
            }
            if let Some(k) = matrices.iter().position(|m| !m.is_finite()) {
                return Err(GltfError::at(
                    format!("{place}.inverseBindMatrices"),
                    format!("matrix {k} is not finite"),
                ));
            }
            matrices
        }
    };
    Ok(GltfSkin { joints, inverse_bind })
}

/// That each skinned node's vertices name joints its skin has, and its joints are nodes
/// of the scene loaded; `shape_of` gives a primitive's shape.
pub(super) fn check_joints<'a>(
    nodes: &[GltfNode],
    shape_of: &dyn Fn(usize) -> Option<&'a Shape>,
    skins: &[GltfSkin],
) -> Result<(), GltfError> {
    for node in nodes {
        let Some(s) = node.skin else { continue };
        let place = format!("nodes[{}]", node.index);
        let skin = skins.get(s).ok_or_else(|| {
            GltfError::at(&place, format!("names skins[{s}]; the file has {}", skins.len()))
        })?;
        for &p in &node.primitives {
            let Some(shape) = shape_of(p) else { continue };
            if let Some(&j) = shape.joints.iter().find(|&&j| j as usize >= skin.joints.len()) {
                return Err(GltfError::at(
                    &place,
                    format!(
                        "its mesh's JOINTS name joint {j}, but skins[{s}] has {} joints",
                        skin.joints.len()
                    ),
                ));
            }
        }
        if let Some(&j) = skin.joints.iter().find(|&&j| !nodes.iter().any(|n| n.index == j)) {
            return Err(GltfError::at(
                format!("skins[{s}]"),
                format!("its joint nodes[{j}] is not in the scene loaded, so nothing moves it"),
            ));
        }
    }
    Ok(())
}
