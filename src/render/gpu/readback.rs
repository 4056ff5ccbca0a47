//! Copying a rendered texture back to the CPU. Rows of a texture-to-buffer copy must be
//! padded to 256 bytes (`COPY_BYTES_PER_ROW_ALIGNMENT`); this is the one place that knows.

/// Bytes per row of the staging buffer for `width` pixels of `bytes_per_pixel`.
pub fn padded_bytes_per_row(width: u32, bytes_per_pixel: u32) -> u32 {
    let unpadded = width * bytes_per_pixel;
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    unpadded.div_ceil(align) * align
}

/// The tightly packed rows of a padded buffer.
pub fn unpad_rows(padded: &[u8], width: u32, height: u32, bytes_per_pixel: u32) -> Vec<u8> {
    let row = (width * bytes_per_pixel) as usize;
    let stride = padded_bytes_per_row(width, bytes_per_pixel) as usize;
    let mut out = Vec::with_capacity(row * height as usize);
    for y in 0..height as usize {
        out.extend_from_slice(&padded[y * stride..y * stride + row]);
    }
    out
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

    #[test]
    fn unpadding_keeps_each_row_and_drops_the_padding() {
        for width in [1u32, 63, 64, 100] {
            let (height, bpp) = (3u32, 16u32);
            let stride = padded_bytes_per_row(width, bpp) as usize;
            let mut padded = vec![0xEEu8; stride * height as usize];
            for y in 0..height as usize {
                for i in 0..(width * bpp) as usize {
                    padded[y * stride + i] = (y * 7 + i) as u8;
                }
            }
            let rows = unpad_rows(&padded, width, height, bpp);
            assert_eq!(rows.len(), (width * bpp * height) as usize);
            let row = (width * bpp) as usize;
            for y in 0..height as usize {
                for i in 0..row {
                    assert_eq!(rows[y * row + i], (y * 7 + i) as u8, "width {width}");
                }
            }
        }
    }
}
