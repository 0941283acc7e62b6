//! The RIFF/WAVE header of 16-bit PCM, built in memory (the binary writes the file). The header
//! of a file whose length is not known when it starts is written with [`header`] for zero data
//! bytes and written again, with the real length, when the data is complete.

/// Bytes in the canonical PCM header: RIFF chunk, 16-byte `fmt ` chunk, `data` chunk header.
pub const HEADER_BYTES: usize = 44;

/// The most data bytes a RIFF file can describe (its sizes are 32-bit; the RIFF size counts the
/// 36 header bytes after it).
pub const MAX_DATA_BYTES: u64 = u32::MAX as u64 - 36;

/// The header of a 16-bit PCM file with `channels` channels at `sample_rate_hz` holding
/// `data_bytes` bytes of samples (little endian, as RIFF is).
pub fn header(sample_rate_hz: u32, channels: u16, data_bytes: u32) -> [u8; HEADER_BYTES] {
    let bits: u16 = 16;
    let block_align = channels * bits / 8;
    let byte_rate = sample_rate_hz * block_align as u32;
    let mut h = [0u8; HEADER_BYTES];
    let mut put = |at: usize, bytes: &[u8]| h[at..at + bytes.len()].copy_from_slice(bytes);
    put(0, b"RIFF");
    put(4, &(36u32.saturating_add(data_bytes)).to_le_bytes());
    put(8, b"WAVE");
    put(12, b"fmt ");
    put(16, &16u32.to_le_bytes());
    put(20, &1u16.to_le_bytes()); // PCM
    put(22, &channels.to_le_bytes());
    put(24, &sample_rate_hz.to_le_bytes());
    put(28, &byte_rate.to_le_bytes());
    put(32, &block_align.to_le_bytes());
    put(34, &bits.to_le_bytes());
    put(36, b"data");
    put(40, &data_bytes.to_le_bytes());
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the canonical layout (the WAVE PCM format as Microsoft and IBM's 1991 RIFF
    /// specification define it): a stereo 48 kHz 16-bit file of one second.
    #[test]
    fn the_header_has_the_canonical_pcm_layout() {
        let h = header(48_000, 2, 192_000);
        let u32_at = |i: usize| u32::from_le_bytes(h[i..i + 4].try_into().unwrap());
        let u16_at = |i: usize| u16::from_le_bytes(h[i..i + 2].try_into().unwrap());
        assert_eq!(&h[0..4], b"RIFF");
        assert_eq!(u32_at(4), 192_036);
        assert_eq!(&h[8..16], b"WAVEfmt ");
        assert_eq!(u32_at(16), 16);
        assert_eq!(u16_at(20), 1);
        assert_eq!(u16_at(22), 2);
        assert_eq!(u32_at(24), 48_000);
        assert_eq!(u32_at(28), 192_000, "bytes per second");
        assert_eq!(u16_at(32), 4, "bytes per frame");
        assert_eq!(u16_at(34), 16);
        assert_eq!(&h[36..40], b"data");
        assert_eq!(u32_at(40), 192_000);
    }
}
