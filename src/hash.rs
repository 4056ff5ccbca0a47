//! Digests of bytes and of files, for every layer: the quick 64-bit hash that tells whether
//! a file changed (watch's inputs, the asset and texture caches, identical frames) and the
//! SHA-256 that a manifest records. One streaming reader feeds either, a piece at a time, so
//! a 50 MB model is hashed without first being read whole into memory (the pages of a fresh
//! buffer cost more than the hash: docs/watch.md).

use std::hash::Hasher;
use std::io::Read;
use std::path::Path;

use sha2::{Digest, Sha256};

/// How much of a file is read at a time.
const PIECE: usize = 1 << 18;

/// A hash of bytes, to tell whether they changed without keeping them: the same value
/// [`file_hash`] gives for a file holding `bytes`.
pub fn content_hash(bytes: &[u8]) -> u64 {
    let mut hasher = Quick::default();
    hasher.update(bytes);
    hasher.finish()
}

/// The SHA-256 of `bytes`, in lower-case hex: what a manifest records of a file.
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

/// [`content_hash`] of the file at `path`, and its length.
pub fn file_hash(path: &Path) -> std::io::Result<(u64, u64)> {
    let mut hasher = Quick::default();
    let len = stream(path, &mut hasher)?;
    Ok((hasher.finish(), len))
}

/// [`sha256_hex`] of the file at `path`.
pub fn file_sha256(path: &Path) -> std::io::Result<String> {
    let mut hasher = Sha256::new();
    stream(path, &mut hasher)?;
    Ok(hex(&hasher.finalize()))
}

/// Something that takes bytes a piece at a time.
trait Update {
    fn update(&mut self, bytes: &[u8]);
}

/// The quick hash: SipHash as the standard library's maps use it, over the bytes alone (no
/// length prefix, so one slice and the same bytes in pieces give the same value).
#[derive(Default)]
struct Quick(std::collections::hash_map::DefaultHasher);

impl Quick {
    fn finish(&self) -> u64 {
        self.0.finish()
    }
}

impl Update for Quick {
    fn update(&mut self, bytes: &[u8]) {
        self.0.write(bytes);
    }
}

impl Update for Sha256 {
    fn update(&mut self, bytes: &[u8]) {
        Digest::update(self, bytes);
    }
}

/// Feeds the file at `path` to `into`, a piece at a time; its length.
fn stream(path: &Path, into: &mut impl Update) -> std::io::Result<u64> {
    let mut file = std::fs::File::open(path)?;
    let (mut buffer, mut len) = (vec![0u8; PIECE], 0u64);
    loop {
        match file.read(&mut buffer) {
            Ok(0) => return Ok(len),
            Ok(n) => {
                into.update(&buffer[..n]);
                len += n as u64;
            }
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
}

/// A digest in lower-case hex.
fn hex(digest: &[u8]) -> String {
    use std::fmt::Write;
    digest.iter().fold(String::with_capacity(2 * digest.len()), |mut text, b| {
        let _ = write!(text, "{b:02x}");
        text
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sha256_is_the_standard_one() {
        // FIPS 180-2's example "abc".
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn a_file_streamed_in_pieces_hashes_as_its_bytes_do() {
        let dir = tempfile::tempdir().unwrap();
        for len in [0, 1, PIECE - 1, PIECE, PIECE + 1, 3 * PIECE + 7] {
            let bytes: Vec<u8> = (0..len).map(|i| (i * 31 % 251) as u8).collect();
            let path = dir.path().join(format!("f{len}"));
            std::fs::write(&path, &bytes).unwrap();
            assert_eq!(file_hash(&path).unwrap(), (content_hash(&bytes), len as u64), "{len}");
            assert_eq!(file_sha256(&path).unwrap(), sha256_hex(&bytes), "{len}");
        }
    }
}
