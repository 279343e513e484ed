//! A minimal PNG encoder: 8-bit RGB, no filtering, zlib stream of stored (uncompressed) deflate
//! blocks. The FMU's icon is small, so compression does not matter (the zip entry is deflated
//! anyway), and writing it by hand keeps fmu-build free of an image crate.

/// The eight bytes every PNG starts with.
pub const SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];
/// The largest payload of one stored deflate block.
const MAX_STORED: usize = 0xffff;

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
    chunk(&mut png, b"IDAT", &zlib_stored(&raw));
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
    let crc = crc32(&png[start..]);
    png.extend_from_slice(&crc.to_be_bytes());
}

/// A zlib stream (RFC 1950) of stored deflate blocks (RFC 1951, BTYPE 00).
fn zlib_stored(data: &[u8]) -> Vec<u8> {
    // CMF 0x78: deflate, 32 KiB window; FLG 0x01: no dictionary, fastest, (CMF*256+FLG) % 31 == 0.
    let mut out = vec![0x78, 0x01];
    let mut blocks = data.chunks(MAX_STORED).peekable();
    if blocks.peek().is_none() {
        out.extend_from_slice(&[1, 0, 0, 0xff, 0xff]);
    }
    while let Some(block) = blocks.next() {
        out.push(u8::from(blocks.peek().is_none())); // BFINAL on the last block, BTYPE 00
        let len = u16::try_from(block.len()).expect("stored block fits 16 bits");
        out.extend_from_slice(&len.to_le_bytes());
        out.extend_from_slice(&(!len).to_le_bytes());
        out.extend_from_slice(block);
    }
    out.extend_from_slice(&adler32(data).to_be_bytes());
    out
}

/// CRC-32 (ISO 3309, reflected polynomial 0xedb88320), as PNG chunks use it.
pub fn crc32(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &byte in data {
        crc ^= u32::from(byte);
        for _ in 0..8 {
            crc = if crc & 1 == 1 { (crc >> 1) ^ 0xedb8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

/// Adler-32 (RFC 1950), the zlib trailer.
pub fn adler32(data: &[u8]) -> u32 {
    const MOD: u32 = 65_521;
    let (mut a, mut b) = (1u32, 0u32);
    for &byte in data {
        a = (a + u32::from(byte)) % MOD;
        b = (b + a) % MOD;
    }
    (b << 16) | a
}

#[cfg(test)]
pub mod decode {
    //! A decoder for exactly what [`super::encode_rgb`] writes, to check it independently of
    //! the encoder's helpers' call sites: chunk CRCs, stored blocks, Adler-32, filter bytes.

    use super::{adler32, crc32, SIGNATURE};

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
            if crc32(body) != crc {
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
        if (u32::from(zlib[0]) * 256 + u32::from(zlib[1])) % 31 != 0 || zlib[0] & 0x0f != 8 {
            return Err("bad zlib header".into());
        }
        let mut raw = Vec::new();
        let mut at = 2;
        loop {
            let header = zlib[at];
            if header & 0b110 != 0 {
                return Err("not a stored block".into());
            }
            let len = u16::from_le_bytes([zlib[at + 1], zlib[at + 2]]);
            let nlen = u16::from_le_bytes([zlib[at + 3], zlib[at + 4]]);
            if len != !nlen {
                return Err("LEN and NLEN disagree".into());
            }
            raw.extend_from_slice(&zlib[at + 5..at + 5 + usize::from(len)]);
            at += 5 + usize::from(len);
            if header & 1 == 1 {
                break;
            }
        }
        if be32(&zlib[at..]) != adler32(&raw) || zlib.len() != at + 4 {
            return Err("bad Adler-32 trailer".into());
        }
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
    fn checksums_match_the_reference_values() {
        assert_eq!(crc32(b"IEND"), 0xae42_6082);
        assert_eq!(crc32(b"123456789"), 0xcbf4_3926);
        assert_eq!(adler32(b"Wikipedia"), 0x11e6_0398);
        assert_eq!(adler32(b""), 1);
    }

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
    fn splits_large_images_into_several_stored_blocks() {
        // 200 x 200 RGB: 120 200 bytes of scanlines, two stored blocks.
        let rgb: Vec<u8> = (0..200 * 200 * 3).map(|i| (i % 251) as u8).collect();
        let image = decode(&encode_rgb(200, 200, &rgb)).unwrap();
        assert_eq!(image.rgb, rgb);
        assert_eq!(zlib_stored(&[]), [0x78, 0x01, 1, 0, 0, 0xff, 0xff, 0, 0, 0, 1]);
    }

    #[test]
    fn a_corrupted_byte_fails_the_crc() {
        let mut png = encode_rgb(2, 2, &[7; 12]);
        let last_pixel = png.len() - 12 - 4 - 5 - 1; // inside IDAT, before Adler-32 and CRC
        png[last_pixel] ^= 1;
        assert!(decode(&png).unwrap_err().contains("CRC"));
    }
}
