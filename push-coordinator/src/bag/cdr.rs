//! ROS 2's CDR serialization (plain CDR, little-endian, as rmw writes it): each primitive
//! aligned to its size from the start of the data, strings and sequences prefixed by a
//! `u32` length (a string's counting its terminating NUL).

/// A message being serialized.
pub(crate) struct Cdr {
    buf: Vec<u8>,
}

/// The encapsulation header: CDR, little-endian, no options.
const CDR_LE: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

impl Cdr {
    pub(crate) fn new() -> Self {
        Cdr {
            buf: CDR_LE.to_vec(),
        }
    }

    /// Pads to a multiple of `n` bytes from the start of the data (after the header).
    fn align(&mut self, n: usize) {
        let pad = (n - (self.buf.len() - CDR_LE.len()) % n) % n;
        self.buf.resize(self.buf.len() + pad, 0);
    }

    pub(crate) fn bool(&mut self, v: bool) {
        self.buf.push(u8::from(v));
    }

    pub(crate) fn i32(&mut self, v: i32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    pub(crate) fn u32(&mut self, v: u32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    pub(crate) fn f32(&mut self, v: f32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    pub(crate) fn f64(&mut self, v: f64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    pub(crate) fn string(&mut self, s: &str) {
        self.len(s.len() + 1);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }

    /// A sequence's element count.
    pub(crate) fn len(&mut self, n: usize) {
        self.u32(u32::try_from(n).unwrap_or(u32::MAX));
    }

    pub(crate) fn into_bytes(self) -> Vec<u8> {
        self.buf
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitives_align_from_the_data_start_and_strings_count_their_nul() {
        let mut c = Cdr::new();
        c.bool(true);
        c.f64(1.0);
        c.string("ab");
        c.i32(-1);
        let b = c.into_bytes();
        assert_eq!(&b[..4], &CDR_LE);
        assert_eq!(b[4], 1);
        // 7 bytes of padding, then the double at data offset 8.
        assert_eq!(&b[5..12], &[0; 7]);
        assert_eq!(&b[12..20], &1.0f64.to_le_bytes());
        assert_eq!(&b[20..24], &3u32.to_le_bytes());
        assert_eq!(&b[24..27], b"ab\0");
        // Padding to 4, then the int.
        assert_eq!(b[27], 0);
        assert_eq!(&b[28..32], &(-1i32).to_le_bytes());
    }
}
