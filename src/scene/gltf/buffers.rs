//! Reading a glTF file and the bytes it refers to: the JSON or `.glb` container, its
//! buffers (the `.glb`'s binary chunk, `data:` URIs, `.bin` files) and its images. Every
//! length a file claims is checked against the bytes there really are before anything is
//! read or allocated by it, so a file that claims a 4 GB buffer costs what it holds.

use std::path::{Path, PathBuf};

use base64::Engine as _;

use super::error::{GltfError, Resolve};

/// The largest glTF, `.glb` or `.bin` file footlight reads (2 GiB).
const MAX_FILE_BYTES: u64 = 2 << 30;

/// A parsed glTF document with the binary chunk of its `.glb`, if it is one.
pub(super) struct Document {
    pub gltf: gltf::Document,
    pub blob: Option<Vec<u8>>,
}

/// Reads a file that must not be larger than footlight reads; the error says which.
pub(super) fn read_file(path: &Path, what: &str) -> Result<Vec<u8>, GltfError> {
    let size = std::fs::metadata(path)
        .map_err(|e| GltfError::file(format!("cannot read {what} {}: {e}", path.display())))?
        .len();
    if size > MAX_FILE_BYTES {
        return Err(GltfError::file(format!(
            "{what} {} has {size} bytes, more than footlight reads ({MAX_FILE_BYTES})",
            path.display()
        )));
    }
    std::fs::read(path)
        .map_err(|e| GltfError::file(format!("cannot read {what} {}: {e}", path.display())))
}

/// Parses `bytes`, a `.gltf`'s JSON or a `.glb`, and validates the document (every index
/// it holds points at something).
pub(super) fn parse(bytes: &[u8]) -> Result<Document, GltfError> {
    if bytes.starts_with(b"glTF") {
        check_glb_header(bytes)?;
    }
    let parsed = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| match e {
        gltf::Error::Deserialize(e) => GltfError::file(format!(
            "it is not glTF 2.0 JSON (line {}, column {}: {e})",
            e.line(),
            e.column()
        )),
        gltf::Error::Binary(e) => GltfError::file(format!("the .glb is malformed: {e}")),
        other => GltfError::file(other.to_string()),
    })?;
    let root = parsed.document.into_json();
    check_unvalidated_indices(&root)?;
    let mut errors = Vec::new();
    gltf::json::validation::Validate::validate(
        &root,
        &root,
        gltf::json::Path::new,
        &mut |path, error| errors.push((path(), error)),
    );
    if let Some((path, error)) = errors.first() {
        let more = match errors.len() {
            1 => String::new(),
            n => format!(" (and {} more problems)", n - 1),
        };
        return Err(GltfError::at(path.to_string(), format!("{error}{more}")));
    }
    Ok(Document { gltf: gltf::Document::from_json_without_validation(root), blob: parsed.blob })
}

/// The indices the crate's validation reads before it checks them, or never checks: every
/// primitive's POSITION accessor (validation reads it first) and every animation channel's
/// target node (validation skips it; the crate unwraps it).
fn check_unvalidated_indices(root: &gltf::json::Root) -> Result<(), GltfError> {
    use gltf::json::validation::Checked;
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            let position =
                prim.attributes.get(&Checked::Valid(gltf::json::mesh::Semantic::Positions));
            if let Some(index) = position.filter(|i| i.value() >= root.accessors.len()) {
                return Err(GltfError::at(
                    format!("meshes[{m}].primitives[{p}].attributes.POSITION"),
                    format!(
                        "is accessor {}, but the file has {}",
                        index.value(),
                        root.accessors.len()
                    ),
                ));
            }
        }
    }
    for (a, animation) in root.animations.iter().enumerate() {
        for (c, channel) in animation.channels.iter().enumerate() {
            let node = channel.target.node.value();
            if node >= root.nodes.len() {
                return Err(GltfError::at(
                    format!("animations[{a}].channels[{c}].target.node"),
                    format!("is node {node}, but the file has {}", root.nodes.len()),
                ));
            }
        }
    }
    Ok(())
}

/// The 12-byte header of a `.glb`: version 2, and a length the file really has. (The crate
/// subtracts the header's size from the declared length unchecked.)
fn check_glb_header(bytes: &[u8]) -> Result<(), GltfError> {
    if bytes.len() < 12 {
        return Err(GltfError::file(format!(
            "the .glb is truncated: it has {} bytes, less than its 12-byte header",
            bytes.len()
        )));
    }
    let word = |i: usize| u32::from_le_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    let (version, length) = (word(4), word(8) as usize);
    if version != 2 {
        return Err(GltfError::file(format!(
            "the .glb is version {version}; footlight reads glTF 2"
        )));
    }
    if length < 12 || length > bytes.len() {
        return Err(GltfError::file(format!(
            "the .glb is truncated: its header says {length} bytes, the file has {}",
            bytes.len()
        )));
    }
    Ok(())
}

/// Where a URI of the file points: bytes in the URI itself, or a file beside it.
enum UriTarget {
    Data(Vec<u8>),
    File(PathBuf),
}

/// A `data:` URI's bytes (base64 only, as glTF writes them), or the file a relative URI
/// names (percent-decoded, joined to `folder`, resolved by `resolve`).
fn uri_target(uri: &str, folder: &Path, resolve: &Resolve) -> Result<UriTarget, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (_, data) = rest
            .split_once(";base64,")
            .ok_or("a data: URI that is not base64; glTF writes `data:<type>;base64,...`")?;
        let bytes = base64::engine::general_purpose::STANDARD
            .decode(data.trim_end())
            .map_err(|e| format!("its data: URI is not valid base64: {e}"))?;
        return Ok(UriTarget::Data(bytes));
    }
    if uri.contains("://") {
        return Err(format!("`{uri}` is a network address; footlight reads files beside the glTF"));
    }
    let decoded = percent_encoding::percent_decode_str(uri).decode_utf8_lossy();
    let joined = folder.join(decoded.as_ref());
    resolve(&joined).map(UriTarget::File)
}

/// Every buffer's bytes, at least as many as it declares (more are allowed: a `.glb`'s
/// chunk is padded to 4 bytes). `files` gets each file read.
pub(super) fn load_buffers(
    doc: &mut Document,
    folder: &Path,
    resolve: &Resolve,
    files: &mut Vec<PathBuf>,
) -> Result<Vec<Vec<u8>>, GltfError> {
    let mut buffers = Vec::new();
    for buffer in doc.gltf.buffers() {
        let place = format!("buffers[{}]", buffer.index());
        let bytes = match buffer.source() {
            gltf::buffer::Source::Bin => doc.blob.take().ok_or_else(|| {
                GltfError::at(&place, "refers to the .glb's binary chunk, which the file lacks")
            })?,
            gltf::buffer::Source::Uri(uri) => {
                match uri_target(uri, folder, resolve).map_err(|m| GltfError::at(&place, m))? {
                    UriTarget::Data(bytes) => bytes,
                    UriTarget::File(path) => {
                        let bytes = read_file(&path, "the buffer").map_err(|e| e.within(&place))?;
                        files.push(path);
                        bytes
                    }
                }
            }
        };
        if bytes.len() < buffer.length() {
            return Err(GltfError::at(
                place,
                format!("declares {} bytes, but only {} are there", buffer.length(), bytes.len()),
            ));
        }
        buffers.push(bytes);
    }
    Ok(buffers)
}

/// An image's encoded bytes: a file beside the glTF, or bytes inside it.
pub(super) enum ImageData {
    File(PathBuf),
    Bytes(Vec<u8>),
}

/// Where image `image`'s bytes are.
pub(super) fn image_data(
    image: &gltf::Image,
    buffers: &[Vec<u8>],
    folder: &Path,
    resolve: &Resolve,
) -> Result<ImageData, GltfError> {
    let place = format!("images[{}]", image.index());
    match image.source() {
        gltf::image::Source::View { view, .. } => {
            view_bytes(&view, buffers).map(|b| ImageData::Bytes(b.to_vec()))
        }
        gltf::image::Source::Uri { uri, .. } => {
            match uri_target(uri, folder, resolve).map_err(|m| GltfError::at(&place, m))? {
                UriTarget::Data(bytes) => Ok(ImageData::Bytes(bytes)),
                UriTarget::File(path) => Ok(ImageData::File(path)),
            }
        }
    }
}

/// The bytes of a buffer view, checked to lie inside its buffer.
pub(super) fn view_bytes<'b>(
    view: &gltf::buffer::View,
    buffers: &'b [Vec<u8>],
) -> Result<&'b [u8], GltfError> {
    let buffer = &buffers[view.buffer().index()];
    let end = view.offset().checked_add(view.length());
    match end {
        Some(end) if end <= buffer.len() => Ok(&buffer[view.offset()..end]),
        _ => Err(GltfError::at(
            format!("bufferViews[{}]", view.index()),
            format!(
                "reads {} bytes past buffer {} (offset {} + length {} > {} bytes)",
                (view.offset() as u128 + view.length() as u128)
                    .saturating_sub(buffer.len() as u128),
                view.buffer().index(),
                view.offset(),
                view.length(),
                buffer.len()
            ),
        )),
    }
}
