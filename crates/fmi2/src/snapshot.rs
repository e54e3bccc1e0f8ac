//! The FMU state (`fmi2GetFMUstate`) and its byte format
//! (`fmi2SerializeFMUstate`).
//!
//! A saved state holds everything that evolves: the state-machine state,
//! the experiment's times, every variable value (parameters and inputs
//! included, as 2_1 asks) and the model's own state vector.
//!
//! Byte format, version 1, little-endian, self-contained and validated on the
//! way in (truncated, corrupt or foreign bytes are refused with a reason):
//! ```text
//! magic    8 bytes  "AFSMCFMU"
//! version  u16      1
//! id_len   u16      + model identifier (UTF-8)
//! guid_len u16      + GUID (UTF-8)
//! len      u64      payload length
//! payload  len bytes:
//!   state u8, flags u8 (1 setup done, 2 stop time defined, 4 model running),
//!   start_time f64, stop_time f64, time f64, last_successful_time f64,
//!   n_real u32 + n_real f64, n_int u32 + n_int i32, n_model u32 + n_model f64
//! crc32    u32      of every byte before it
//! ```

use super::state::State;
use super::variables::Values;

pub const MAGIC: &[u8; 8] = b"AFSMCFMU";
pub const VERSION: u16 = 1;

/// A copy of an instance's evolving state.
#[derive(Clone, Debug, PartialEq)]
pub struct Saved {
    pub state: State,
    pub setup_done: bool,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub time: f64,
    pub last_successful_time: f64,
    pub values: Values,
    /// The model's state vector while it runs (after initialization).
    pub model: Option<Vec<f64>>,
}

impl Saved {
    fn payload_len(&self) -> usize {
        2 + 4 * 8
            + 4
            + 8 * self.values.real.len()
            + 4
            + 4 * self.values.int.len()
            + 4
            + 8 * self.model.as_ref().map_or(0, Vec::len)
    }

    /// Exact size of `serialize`'s output.
    pub fn serialized_len(&self, id: &str, guid: &str) -> usize {
        8 + 2 + 2 + id.len() + 2 + guid.len() + 8 + self.payload_len() + 4
    }

    /// Writes the bytes into `out`, which must be exactly
    /// `serialized_len` long.
    pub fn serialize(&self, id: &str, guid: &str, out: &mut [u8]) -> Result<(), String> {
        let need = self.serialized_len(id, guid);
        if out.len() != need {
            return Err(format!(
                "serialized FMU state needs {need} bytes, buffer has {}",
                out.len()
            ));
        }
        let mut w = Writer { buf: out, pos: 0 };
        w.bytes(MAGIC);
        w.u16(VERSION);
        w.u16(id.len() as u16);
        w.bytes(id.as_bytes());
        w.u16(guid.len() as u16);
        w.bytes(guid.as_bytes());
        w.u64(self.payload_len() as u64);
        w.bytes(&[self.state as u8]);
        let flags = u8::from(self.setup_done)
            | (u8::from(self.stop_time.is_some()) << 1)
            | (u8::from(self.model.is_some()) << 2);
        w.bytes(&[flags]);
        w.f64(self.start_time);
        w.f64(self.stop_time.unwrap_or(0.0));
        w.f64(self.time);
        w.f64(self.last_successful_time);
        w.u32(self.values.real.len() as u32);
        for v in &self.values.real {
            w.f64(*v);
        }
        w.u32(self.values.int.len() as u32);
        for v in &self.values.int {
            w.bytes(&v.to_le_bytes());
        }
        let model = self.model.as_deref().unwrap_or(&[]);
        w.u32(model.len() as u32);
        for v in model {
            w.f64(*v);
        }
        let crc = crc32fast::hash(&w.buf[..w.pos]);
        w.u32(crc);
        debug_assert_eq!(w.pos, need);
        Ok(())
    }

    /// Reads bytes written by `serialize` for the same model identifier and
    /// GUID, with `n_real`/`n_int` variables and a model state of
    /// `n_model` values.
    pub fn deserialize(
        bytes: &[u8],
        id: &str,
        guid: &str,
        n_real: usize,
        n_int: usize,
        n_model: usize,
    ) -> Result<Saved, String> {
        let mut r = Reader { buf: bytes, pos: 0 };
        if r.take(8)? != MAGIC {
            return Err("not a serialized FMU state of this library (bad magic)".into());
        }
        let version = r.u16()?;
        if version != VERSION {
            return Err(format!(
                "serialized FMU state has format version {version}, this FMU reads {VERSION}"
            ));
        }
        let n = r.u16()? as usize;
        let their_id = r.take(n)?;
        if their_id != id.as_bytes() {
            return Err(format!(
                "serialized FMU state belongs to model {:?}, not {id:?}",
                String::from_utf8_lossy(their_id)
            ));
        }
        let n = r.u16()? as usize;
        let their_guid = r.take(n)?;
        if their_guid != guid.as_bytes() {
            return Err(format!(
                "serialized FMU state has GUID {:?}, this FMU is {guid:?}",
                String::from_utf8_lossy(their_guid)
            ));
        }
        let len = r.u64()? as usize;
        let payload_start = r.pos;
        if bytes.len() < 4 || payload_start.checked_add(len) != Some(bytes.len() - 4) {
            return Err(format!(
                "serialized FMU state is {} bytes, its header announces {}",
                bytes.len(),
                payload_start.saturating_add(len).saturating_add(4)
            ));
        }
        let crc_stored = u32::from_le_bytes(bytes[bytes.len() - 4..].try_into().expect("4 bytes"));
        if crc32fast::hash(&bytes[..bytes.len() - 4]) != crc_stored {
            return Err("serialized FMU state is corrupt (checksum mismatch)".into());
        }
        let state_byte = r.take(1)?[0];
        let state =
            State::from_u8(state_byte).ok_or_else(|| format!("bad state code {state_byte}"))?;
        let flags = r.take(1)?[0];
        if flags & !7 != 0 {
            return Err(format!("bad flags {flags:#x}"));
        }
        let start_time = r.f64()?;
        let stop = r.f64()?;
        let time = r.f64()?;
        let last_successful_time = r.f64()?;
        let count = |r: &mut Reader, want: usize, what: &str| -> Result<(), String> {
            let got = r.u32()? as usize;
            if got != want {
                return Err(format!(
                    "serialized FMU state has {got} {what}, this FMU has {want}"
                ));
            }
            Ok(())
        };
        count(&mut r, n_real, "Real values")?;
        let real = (0..n_real)
            .map(|_| r.f64())
            .collect::<Result<Vec<_>, _>>()?;
        count(&mut r, n_int, "Integer values")?;
        let int = (0..n_int)
            .map(|_| {
                r.take(4)
                    .map(|b| i32::from_le_bytes(b.try_into().expect("4 bytes")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let running = flags & 4 != 0;
        count(
            &mut r,
            if running { n_model } else { 0 },
            "model state values",
        )?;
        let model: Vec<f64> = (0..if running { n_model } else { 0 })
            .map(|_| r.f64())
            .collect::<Result<_, _>>()?;
        if r.pos != bytes.len() - 4 {
            return Err("serialized FMU state has trailing bytes".into());
        }
        let times_finite = [start_time, stop, time, last_successful_time]
            .iter()
            .all(|t| t.is_finite());
        if !times_finite || !model.iter().all(|v| v.is_finite()) {
            return Err("serialized FMU state holds non-finite times or model state".into());
        }
        Ok(Saved {
            state,
            setup_done: flags & 1 != 0,
            start_time,
            stop_time: (flags & 2 != 0).then_some(stop),
            time,
            last_successful_time,
            values: Values { real, int },
            model: running.then_some(model),
        })
    }
}

struct Writer<'a> {
    buf: &'a mut [u8],
    pos: usize,
}
impl Writer<'_> {
    fn bytes(&mut self, b: &[u8]) {
        self.buf[self.pos..self.pos + b.len()].copy_from_slice(b);
        self.pos += b.len();
    }
    fn u16(&mut self, v: u16) {
        self.bytes(&v.to_le_bytes());
    }
    fn u32(&mut self, v: u32) {
        self.bytes(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.bytes(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.bytes(&v.to_le_bytes());
    }
}

struct Reader<'a> {
    buf: &'a [u8],
    pos: usize,
}
impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.buf.len());
        let end = end.ok_or_else(|| {
            format!(
                "serialized FMU state is truncated ({} bytes)",
                self.buf.len()
            )
        })?;
        let s = &self.buf[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    fn u16(&mut self) -> Result<u16, String> {
        Ok(u16::from_le_bytes(
            self.take(2)?.try_into().expect("2 bytes"),
        ))
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Saved {
        Saved {
            state: State::StepComplete,
            setup_done: true,
            start_time: 0.0,
            stop_time: Some(10.0),
            time: 1.25,
            last_successful_time: 1.25,
            values: Values {
                real: vec![1.0, -2.5, 3.0e-9],
                int: vec![1, -7],
            },
            model: Some(vec![0.1, 0.2]),
        }
    }

    fn bytes_of(s: &Saved) -> Vec<u8> {
        let mut b = vec![0u8; s.serialized_len("M", "{g}")];
        s.serialize("M", "{g}", &mut b).unwrap();
        b
    }

    #[test]
    fn round_trip_is_exact() {
        let s = sample();
        let b = bytes_of(&s);
        assert_eq!(Saved::deserialize(&b, "M", "{g}", 3, 2, 2).unwrap(), s);
        let mut t = sample();
        t.model = None;
        t.stop_time = None;
        t.state = State::Instantiated;
        assert_eq!(
            Saved::deserialize(&bytes_of(&t), "M", "{g}", 3, 2, 2).unwrap(),
            t
        );
    }

    #[test]
    fn refuses_truncated_corrupt_foreign_and_mismatched() {
        let b = bytes_of(&sample());
        for n in 0..b.len() {
            let e = Saved::deserialize(&b[..n], "M", "{g}", 3, 2, 2).unwrap_err();
            assert!(!e.is_empty());
        }
        // Every single flipped bit is caught (by structure or by the CRC).
        for i in 0..b.len() {
            let mut c = b.clone();
            c[i] ^= 0x10;
            assert!(
                Saved::deserialize(&c, "M", "{g}", 3, 2, 2).is_err(),
                "byte {i}"
            );
        }
        let e = Saved::deserialize(&b, "Other", "{g}", 3, 2, 2).unwrap_err();
        assert!(e.contains("belongs to model"), "{e}");
        let e = Saved::deserialize(&b, "M", "{h}", 3, 2, 2).unwrap_err();
        assert!(e.contains("GUID"), "{e}");
        let e = Saved::deserialize(&b, "M", "{g}", 4, 2, 2).unwrap_err();
        assert!(e.contains("Real values"), "{e}");
        let mut longer = b.clone();
        longer.push(0);
        assert!(Saved::deserialize(&longer, "M", "{g}", 3, 2, 2).is_err());
        let e = Saved::deserialize(b"garbage that is long enough to read", "M", "{g}", 3, 2, 2)
            .unwrap_err();
        assert!(e.contains("magic"), "{e}");
    }

    #[test]
    fn wrong_buffer_size_is_refused() {
        let s = sample();
        let mut b = vec![0u8; s.serialized_len("M", "{g}") - 1];
        assert!(s.serialize("M", "{g}", &mut b).is_err());
    }
}
