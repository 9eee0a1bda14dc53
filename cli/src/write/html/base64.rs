//! A streaming base64 encoder (RFC 4648, with padding): bytes written to it go out as
//! base64 text to the inner writer in chunks, so a large array never sits in memory
//! twice.

use std::io::{self, Write};

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Output text buffered before it goes to the inner writer.
const CHUNK: usize = 1 << 16;

/// Encodes what is written to it; [`Base64::finish`] writes the last group and padding.
pub struct Base64<'a> {
    out: &'a mut dyn Write,
    /// Bytes of an incomplete group of three.
    carry: [u8; 3],
    carried: usize,
    text: Vec<u8>,
}

impl<'a> Base64<'a> {
    /// An encoder writing into `out`.
    pub fn new(out: &'a mut dyn Write) -> Self {
        Base64 {
            out,
            carry: [0; 3],
            carried: 0,
            text: Vec::with_capacity(CHUNK + 4),
        }
    }

    fn group(&mut self, g: [u8; 3], n: usize) {
        let v = (u32::from(g[0]) << 16) | (u32::from(g[1]) << 8) | u32::from(g[2]);
        for k in 0..4 {
            let c = if k <= n {
                ALPHABET[((v >> (18 - 6 * k)) & 63) as usize]
            } else {
                b'='
            };
            self.text.push(c);
        }
    }

    fn drain(&mut self) -> io::Result<()> {
        self.out.write_all(&self.text)?;
        self.text.clear();
        Ok(())
    }

    /// Writes the incomplete last group (padded) and everything buffered.
    pub fn finish(mut self) -> io::Result<()> {
        if self.carried > 0 {
            let mut g = [0u8; 3];
            g[..self.carried].copy_from_slice(&self.carry[..self.carried]);
            self.group(g, self.carried);
            self.carried = 0;
        }
        self.drain()
    }
}

impl Write for Base64<'_> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let mut rest = buf;
        while self.carried > 0 && self.carried < 3 {
            let Some((&b, tail)) = rest.split_first() else {
                return Ok(buf.len());
            };
            self.carry[self.carried] = b;
            self.carried += 1;
            rest = tail;
        }
        if self.carried == 3 {
            self.group(self.carry, 3);
            self.carried = 0;
        }
        let mut groups = rest.chunks_exact(3);
        for g in &mut groups {
            self.group([g[0], g[1], g[2]], 3);
            if self.text.len() >= CHUNK {
                self.drain()?;
            }
        }
        let tail = groups.remainder();
        self.carry[..tail.len()].copy_from_slice(tail);
        self.carried = tail.len();
        Ok(buf.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        self.drain()?;
        self.out.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn encode(pieces: &[&[u8]]) -> String {
        let mut out = Vec::new();
        let mut b = Base64::new(&mut out);
        for p in pieces {
            b.write_all(p).unwrap();
        }
        b.finish().unwrap();
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn rfc_4648_vectors() {
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, coded) in cases {
            assert_eq!(encode(&[plain.as_bytes()]), coded, "{plain:?}");
        }
    }

    #[test]
    fn pieces_of_any_length_give_the_same_text() {
        let data: Vec<u8> = (0..200_000u32).map(|i| (i * 7919 % 251) as u8).collect();
        let whole = encode(&[&data]);
        let split: Vec<&[u8]> = data.chunks(5).collect();
        assert_eq!(encode(&split), whole);
        let ones: Vec<&[u8]> = data[..1000].chunks(1).collect();
        assert_eq!(encode(&ones), encode(&[&data[..1000]]));
        assert_eq!(whole.len(), data.len().div_ceil(3) * 4);
        assert!(whole.bytes().all(|c| ALPHABET.contains(&c) || c == b'='));
    }
}
