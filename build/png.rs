//! A minimal PNG encoder for the icon: 8-bit RGB, no filtering, the image data zlib-compressed
//! by `flate2` and the chunks checksummed by `crc32fast` (both already in the workspace's lock
//! through fmu-build's `zip`). Only the chunk framing is written here: the `png` crate would
//! bring three more crates and a second `miniz_oxide` for these 20 lines.

use flate2::write::ZlibEncoder;
use flate2::Compression;
use std::io::Write;

/// The eight bytes every PNG starts with.
pub const SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

/// Encodes `rgb` (`width * height` pixels, 3 bytes each, rows top to bottom) as a PNG.
pub fn encode_rgb(width: u32, height: u32, rgb: &[u8]) -> Vec<u8> {
    let row = width as usize * 3;
    assert_eq!(rgb.len(), row * height as usize, "pixel buffer does not match the size");
    assert!(width > 0 && height > 0, "empty image");
    // Scanlines, each prefixed with filter type 0 (None).
    let mut raw = Vec::with_capacity((row + 1) * height as usize);
    for line in rgb.chunks_exact(row) {
        raw.push(0);
        raw.extend_from_slice(line);
    }
    let mut ihdr = Vec::with_capacity(13);
    ihdr.extend_from_slice(&width.to_be_bytes());
    ihdr.extend_from_slice(&height.to_be_bytes());
    // Bit depth 8, colour type 2 (RGB), compression 0, filter 0, no interlace.
    ihdr.extend_from_slice(&[8, 2, 0, 0, 0]);

    let mut png = SIGNATURE.to_vec();
    chunk(&mut png, b"IHDR", &ihdr);
    chunk(&mut png, b"IDAT", &zlib(&raw));
    chunk(&mut png, b"IEND", &[]);
    png
}

/// Appends one chunk: length, type, data, CRC-32 of type and data.
fn chunk(png: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    let length = u32::try_from(data.len()).expect("PNG chunk larger than 4 GiB");
    png.extend_from_slice(&length.to_be_bytes());
    let start = png.len();
    png.extend_from_slice(kind);
    png.extend_from_slice(data);
    let crc = crc32fast::hash(&png[start..]);
    png.extend_from_slice(&crc.to_be_bytes());
}

/// The zlib stream (RFC 1950) of `data`, at the best compression.
fn zlib(data: &[u8]) -> Vec<u8> {
    let mut encoder = ZlibEncoder::new(Vec::new(), Compression::best());
    encoder.write_all(data).expect("writing to a Vec cannot fail");
    encoder.finish().expect("writing to a Vec cannot fail")
}

#[cfg(test)]
pub mod decode {
    //! A decoder for exactly what [`super::encode_rgb`] writes: chunk CRCs, IHDR, the zlib
    //! stream, unfiltered scanlines.

    use super::SIGNATURE;
    use std::io::Read;

    #[derive(Debug)]
    pub struct Image {
        pub width: u32,
        pub height: u32,
        pub rgb: Vec<u8>,
    }

    fn be32(bytes: &[u8]) -> u32 {
        u32::from_be_bytes(bytes[..4].try_into().unwrap())
    }

    pub fn decode(png: &[u8]) -> Result<Image, String> {
        let rest = png.strip_prefix(&SIGNATURE).ok_or("no PNG signature")?;
        let mut chunks = Vec::new();
        let mut at = 0;
        while at < rest.len() {
            let length = be32(&rest[at..]) as usize;
            let body = &rest[at + 4..at + 8 + length];
            let crc = be32(&rest[at + 8 + length..]);
            if crc32fast::hash(body) != crc {
                return Err(format!("bad CRC in chunk {:?}", &body[..4]));
            }
            chunks.push((body[..4].to_vec(), body[4..].to_vec()));
            at += 12 + length;
        }
        let kinds: Vec<_> = chunks.iter().map(|(k, _)| k.as_slice()).collect();
        if kinds.first() != Some(&b"IHDR".as_slice()) || kinds.last() != Some(&b"IEND".as_slice()) {
            return Err(format!("chunk order {kinds:?}"));
        }
        let ihdr = &chunks[0].1;
        let (width, height) = (be32(&ihdr[0..]), be32(&ihdr[4..]));
        if ihdr.len() != 13 || ihdr[8..] != [8, 2, 0, 0, 0] {
            return Err(format!("unexpected IHDR {ihdr:?}"));
        }
        let zlib: Vec<u8> =
            chunks.iter().filter(|(k, _)| k == b"IDAT").flat_map(|(_, d)| d.clone()).collect();
        let mut raw = Vec::new();
        flate2::read::ZlibDecoder::new(zlib.as_slice())
            .read_to_end(&mut raw)
            .map_err(|e| format!("image data: {e}"))?;
        let row = width as usize * 3;
        if raw.len() != (row + 1) * height as usize {
            return Err(format!("{} bytes of image data for {width}x{height}", raw.len()));
        }
        let mut rgb = Vec::with_capacity(row * height as usize);
        for line in raw.chunks_exact(row + 1) {
            if line[0] != 0 {
                return Err("filtered scanline".into());
            }
            rgb.extend_from_slice(&line[1..]);
        }
        Ok(Image { width, height, rgb })
    }
}

#[cfg(test)]
mod tests {
    use super::decode::decode;
    use super::*;

    #[test]
    fn round_trips_through_the_decoder() {
        let (width, height) = (3, 2);
        let rgb: Vec<u8> = (0..18).collect();
        let png = encode_rgb(width, height, &rgb);
        assert_eq!(&png[..8], &SIGNATURE);
        assert_eq!(&png[png.len() - 12..], b"\0\0\0\0IEND\xae\x42\x60\x82");
        let image = decode(&png).unwrap();
        assert_eq!((image.width, image.height), (3, 2));
        assert_eq!(image.rgb, rgb);
    }

    #[test]
    fn round_trips_a_large_image_of_noise_and_flat_areas() {
        let rgb: Vec<u8> = (0..200 * 200 * 3)
            .map(|i| if (i / 600) % 3 == 0 { 9 } else { (i * 7919 % 251) as u8 })
            .collect();
        let png = encode_rgb(200, 200, &rgb);
        let image = decode(&png).unwrap();
        assert_eq!(image.rgb, rgb);
        assert!(png.len() < rgb.len(), "the flat rows compress");
    }

    #[test]
    fn a_corrupted_byte_fails_the_crc() {
        let mut png = encode_rgb(2, 2, &[7; 12]);
        let last_pixel = png.len() - 12 - 4 - 4 - 1; // inside IDAT, before Adler-32 and CRC
        png[last_pixel] ^= 1;
        assert!(decode(&png).unwrap_err().contains("CRC"));
    }
}
