//! Only with the `format-messages` feature, a measuring instrument: each
//! refusal is worded on the target, as a validation that returned text
//! did, into a buffer that nothing reads. The image then links core's
//! float formatting; `afsmc firmware` prints both sizes (docs/embedded.md).

use core::fmt::Write;

struct Buffer {
    bytes: [u8; 256],
    len: usize,
}

impl Write for Buffer {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        let n = s.len().min(self.bytes.len() - self.len);
        self.bytes[self.len..self.len + n].copy_from_slice(&s.as_bytes()[..n]);
        self.len += n;
        Ok(())
    }
}

pub fn format(e: &afsmc_pil::ParamError) {
    let mut b = Buffer {
        bytes: [0; 256],
        len: 0,
    };
    let _ = write!(b, "{e}");
    core::hint::black_box(&b.bytes[..b.len]);
}
