//! Copying a rendered texture back to the CPU. Rows of a texture-to-buffer copy must be
//! padded to 256 bytes (`COPY_BYTES_PER_ROW_ALIGNMENT`); this is the one place that knows.

/// Bytes per row of the staging buffer for `width` pixels of `bytes_per_pixel`.
pub fn padded_bytes_per_row(width: u32, bytes_per_pixel: u32) -> u32 {
    let unpadded = width * bytes_per_pixel;
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    unpadded.div_ceil(align) * align
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_padded_to_256_bytes_at_awkward_widths() {
        // 16 bytes per pixel (Rgba32Float), 8 (Rgba16Float).
        assert_eq!(padded_bytes_per_row(1, 16), 256);
        assert_eq!(padded_bytes_per_row(63, 16), 1024);
        assert_eq!(padded_bytes_per_row(64, 16), 1024);
        assert_eq!(padded_bytes_per_row(100, 16), 1792);
        assert_eq!(padded_bytes_per_row(1, 8), 256);
        assert_eq!(padded_bytes_per_row(63, 8), 512);
        assert_eq!(padded_bytes_per_row(64, 8), 512);
        assert_eq!(padded_bytes_per_row(100, 8), 1024);
    }
}
