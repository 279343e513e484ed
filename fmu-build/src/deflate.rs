//! A small zlib (RFC 1950) compressor for the icon: one deflate block (RFC 1951) with the fixed
//! Huffman codes, and greedy matches at a few caller-chosen distances only (for an image: the
//! previous pixel and the previous row), which is where a drawing's redundancy is.

/// Match lengths: the base of each length code 257..=285 and its number of extra bits.
const LENGTH_BASE: [u16; 29] = [
    3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31, 35, 43, 51, 59, 67, 83, 99, 115, 131,
    163, 195, 227, 258,
];
const LENGTH_EXTRA: [u8; 29] =
    [0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0];
/// Match distances: the base of each distance code 0..=29 and its number of extra bits.
const DISTANCE_BASE: [u16; 30] = [
    1, 2, 3, 4, 5, 7, 9, 13, 17, 25, 33, 49, 65, 97, 129, 193, 257, 385, 513, 769, 1025, 1537,
    2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577,
];
const DISTANCE_EXTRA: [u8; 30] = [
    0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13,
    13,
];
const MIN_MATCH: usize = 3;
const MAX_MATCH: usize = 258;
const MAX_DISTANCE: usize = 32_768;

/// Writes bits least significant first, as deflate packs them.
#[derive(Default)]
struct Bits {
    out: Vec<u8>,
    buffer: u32,
    count: u32,
}

impl Bits {
    fn put(&mut self, value: u32, count: u32) {
        for i in 0..count {
            self.buffer |= ((value >> i) & 1) << self.count;
            self.count += 1;
            if self.count == 8 {
                self.out.push(self.buffer as u8);
                (self.buffer, self.count) = (0, 0);
            }
        }
    }

    /// A Huffman code: its bits go most significant first.
    fn code(&mut self, code: u32, length: u32) {
        self.put(code.reverse_bits() >> (32 - length), length);
    }

    fn finish(mut self) -> Vec<u8> {
        if self.count > 0 {
            self.out.push(self.buffer as u8);
        }
        self.out
    }
}

/// The fixed literal/length code of `symbol` (RFC 1951, 3.2.6).
fn literal_code(symbol: u32) -> (u32, u32) {
    match symbol {
        0..=143 => (0x30 + symbol, 8),
        144..=255 => (0x190 + symbol - 144, 9),
        256..=279 => (symbol - 256, 7),
        _ => (0xc0 + symbol - 280, 8),
    }
}

/// The index of the last `base` not above `value`.
fn code_index(bases: &[u16], value: usize) -> usize {
    bases.iter().rposition(|&base| usize::from(base) <= value).unwrap_or(0)
}

/// Compresses `data` as a zlib stream, matching only at the given `distances` (each 1..=32768).
pub fn zlib(data: &[u8], distances: &[usize]) -> Vec<u8> {
    let mut bits = Bits::default();
    bits.put(1, 1); // BFINAL
    bits.put(1, 2); // BTYPE 01: fixed Huffman codes
    let mut at = 0;
    while at < data.len() {
        let longest = distances
            .iter()
            .filter(|&&distance| (1..=MAX_DISTANCE).contains(&distance) && distance <= at)
            .map(|&distance| {
                let limit = MAX_MATCH.min(data.len() - at);
                let length =
                    (0..limit).take_while(|&i| data[at + i] == data[at + i - distance]).count();
                (length, distance)
            })
            .max_by_key(|&(length, _)| length);
        match longest {
            Some((length, distance)) if length >= MIN_MATCH => {
                let l = code_index(&LENGTH_BASE, length);
                let (code, code_length) = literal_code(257 + l as u32);
                bits.code(code, code_length);
                bits.put((length - usize::from(LENGTH_BASE[l])) as u32, LENGTH_EXTRA[l].into());
                let d = code_index(&DISTANCE_BASE, distance);
                bits.code(d as u32, 5);
                bits.put(
                    (distance - usize::from(DISTANCE_BASE[d])) as u32,
                    DISTANCE_EXTRA[d].into(),
                );
                at += length;
            }
            _ => {
                let (code, code_length) = literal_code(data[at].into());
                bits.code(code, code_length);
                at += 1;
            }
        }
    }
    let (code, code_length) = literal_code(256); // end of block
    bits.code(code, code_length);
    // CMF 0x78: deflate, 32 KiB window; FLG 0x01: no dictionary, (CMF*256+FLG) % 31 == 0.
    let mut out = vec![0x78, 0x01];
    out.extend(bits.finish());
    out.extend_from_slice(&adler32(data).to_be_bytes());
    out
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
pub mod inflate {
    //! An independent decoder for zlib streams of stored and fixed-Huffman deflate blocks.

    use super::{adler32, DISTANCE_BASE, DISTANCE_EXTRA, LENGTH_BASE, LENGTH_EXTRA};

    struct Reader<'a> {
        data: &'a [u8],
        bit: usize,
    }

    impl Reader<'_> {
        fn bit(&mut self) -> Result<u32, String> {
            let byte = self.data.get(self.bit / 8).ok_or("truncated deflate stream")?;
            let value = u32::from(byte >> (self.bit % 8)) & 1;
            self.bit += 1;
            Ok(value)
        }

        fn bits(&mut self, count: u8) -> Result<u32, String> {
            (0..count).try_fold(0, |value, i| Ok(value | self.bit()? << i))
        }

        /// Reads Huffman code bits (most significant first) until `accept` knows the symbol.
        fn symbol(&mut self, accept: impl Fn(u32, u32) -> Option<u32>) -> Result<u32, String> {
            let mut code = 0;
            for length in 1..=9 {
                code = code << 1 | self.bit()?;
                if let Some(symbol) = accept(code, length) {
                    return Ok(symbol);
                }
            }
            Err(format!("no fixed Huffman code {code:#b}"))
        }
    }

    fn fixed_literal(code: u32, length: u32) -> Option<u32> {
        match (length, code) {
            (7, 0..=0x17) => Some(256 + code),
            (8, 0x30..=0xbf) => Some(code - 0x30),
            (8, 0xc0..=0xc7) => Some(280 + code - 0xc0),
            (9, 0x190..=0x1ff) => Some(144 + code - 0x190),
            _ => None,
        }
    }

    pub fn zlib(stream: &[u8]) -> Result<Vec<u8>, String> {
        if stream.len() < 6
            || stream[0] & 0x0f != 8
            || (u32::from(stream[0]) << 8 | u32::from(stream[1])) % 31 != 0
        {
            return Err("bad zlib header".into());
        }
        let body = &stream[2..stream.len() - 4];
        let mut reader = Reader { data: body, bit: 0 };
        let mut out: Vec<u8> = Vec::new();
        loop {
            let last = reader.bit()? == 1;
            match reader.bits(2)? {
                0 => {
                    let start = reader.bit.div_ceil(8);
                    let header = body.get(start..start + 4).ok_or("truncated stored block")?;
                    let len = u16::from_le_bytes([header[0], header[1]]);
                    if len != !u16::from_le_bytes([header[2], header[3]]) {
                        return Err("LEN and NLEN disagree".into());
                    }
                    let data =
                        body.get(start + 4..start + 4 + usize::from(len)).ok_or("truncated")?;
                    out.extend_from_slice(data);
                    reader.bit = (start + 4 + usize::from(len)) * 8;
                }
                1 => loop {
                    let symbol = reader.symbol(fixed_literal)?;
                    match symbol {
                        0..=255 => out.push(symbol as u8),
                        256 => break,
                        _ => {
                            let l = (symbol - 257) as usize;
                            let extra =
                                reader.bits(*LENGTH_EXTRA.get(l).ok_or("bad length code")?)?;
                            let length = usize::from(LENGTH_BASE[l]) + extra as usize;
                            let d = reader.symbol(|code, n| (n == 5).then_some(code))? as usize;
                            let extra =
                                reader.bits(*DISTANCE_EXTRA.get(d).ok_or("bad distance code")?)?;
                            let distance = usize::from(DISTANCE_BASE[d]) + extra as usize;
                            if distance > out.len() {
                                return Err("distance beyond the start".into());
                            }
                            for _ in 0..length {
                                out.push(out[out.len() - distance]);
                            }
                        }
                    }
                },
                kind => return Err(format!("block type {kind} not supported")),
            }
            if last {
                break;
            }
        }
        if reader.bit.div_ceil(8) != body.len() {
            return Err("data after the last block".into());
        }
        let trailer = u32::from_be_bytes(stream[stream.len() - 4..].try_into().unwrap());
        if trailer != adler32(&out) {
            return Err("bad Adler-32".into());
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adler32_matches_the_reference_values() {
        assert_eq!(adler32(b"Wikipedia"), 0x11e6_0398);
        assert_eq!(adler32(b""), 1);
    }

    #[test]
    fn round_trips_and_compresses_repetition() {
        let mut image = Vec::new();
        for row in 0..100u32 {
            image.push(0);
            for x in 0..300u32 {
                image.push(if (x / 7 + row / 5) % 3 == 0 { 200 } else { (x % 256) as u8 });
            }
        }
        let short: Vec<u8> = b"abcabcabcabcab\x00\xff\x90\x8f".to_vec();
        for (data, distances) in [
            (vec![], vec![1]),
            (vec![42], vec![1]),
            (short.clone(), vec![3]),
            (short, vec![]),
            (vec![7; 100_000], vec![1]),
            (image.clone(), vec![1, 301]),
        ] {
            let compressed = zlib(&data, &distances);
            assert_eq!(inflate::zlib(&compressed).unwrap(), data);
        }
        assert!(zlib(&vec![7; 100_000], &[1]).len() < 1000);
        assert!(zlib(&image, &[1, 301]).len() < image.len() / 4);
    }

    #[test]
    fn the_decoder_reads_stored_blocks_too() {
        // "hi" as one stored block, from the RFC's layout.
        let stream = [0x78, 0x01, 1, 2, 0, 0xfd, 0xff, b'h', b'i', 0x01, 0x3b, 0x00, 0xd2];
        assert_eq!(inflate::zlib(&stream).unwrap(), b"hi");
    }
}
