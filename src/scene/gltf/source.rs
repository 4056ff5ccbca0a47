//! The glTF file being read: its buffers, where the files it names are, the textures
//! decoded from it, and what was noticed on the way.

use std::collections::{BTreeSet, HashMap};
use std::path::PathBuf;
use std::sync::Arc;

use super::error::Resolve;
use crate::scene::Texture;

pub(super) struct Source<'a> {
    pub file: PathBuf,
    pub folder: PathBuf,
    pub resolve: &'a Resolve,
    pub buffers: Vec<Vec<u8>>,
    pub textures: Vec<Arc<Texture>>,
    /// The texture each image became, decoded once however many materials use it.
    pub texture_of_image: HashMap<usize, usize>,
    /// Every file read besides the glTF itself.
    pub files: Vec<PathBuf>,
    pub warnings: Vec<String>,
    /// Features the file uses that footlight draws otherwise; said once each.
    pub unsupported: BTreeSet<String>,
    /// The mean of each image read as data (a metallic-roughness texture), by image.
    pub mean_of_image: HashMap<usize, glam::DVec3>,
    /// The data textures made so far (read as stored, not sRGB-decoded), by image.
    pub data_texture_of_image: HashMap<usize, usize>,
}
