//! The restart container: our own versioned binary layout with a CRC-32 checksum, written to a
//! temporary name and renamed so a crash never leaves a torn file under the real name. The
//! counterpart of LAMMPS's `src/write_restart.cpp` / `read_restart.cpp` file framing (magic
//! string, version, sections); what goes inside is `engine/restart.rs`'s and the interpreter's.
//!
//! Layout: `MAGIC` (16 bytes), format version (u32 LE), payload length (u64 LE), payload,
//! CRC-32 (IEEE) of everything before it (u32 LE). Numbers in the payload are little-endian;
//! floats are stored as their IEEE bits, so a resumed run sees exactly the values written.

use std::path::Path;

/// First bytes of every sablier restart file.
pub const MAGIC: &[u8; 16] = b"SABLIER-RESTART\0";
/// Bumped whenever the payload layout changes; older files are refused with a clear message.
/// Version 2: the pair virial is its three diagonal components (version 1 had their sum) and the step that tallied
/// it; the neighbor settings keep `neigh_modify binsize` and `comm_modify cutoff`; the pair list says whether it was
/// built for `newton on`.
/// Version 3: pair models by sub-model names and coefficients (versions 1-2 stored the Hooke model's five
/// coefficients by position), and the pair list's extra history slots.
/// Version 4: region walls keep their slots per atom as the region needs them (`tmax`) with the walls' full
/// history (versions 1-3 kept three tangential slots of three).
/// Version 5: the pair virial is the whole tensor (xx yy zz xy xz yz) for the pressure tensor's components.
/// Version 6: the box's tilt (triclinic flag and xy xz yz), so tilted boxes restart; fix nph/sphere's global
/// state among the fixes' states; the neighbor cutoffs `pair_style granular` and `pair_coeff ... cutoff` give.
/// Version 7: the dimension, so 2-d runs restart.
pub const VERSION: u32 = 7;
/// The oldest version still read.
pub const OLDEST: u32 = 1;

/// The first bytes of a LAMMPS restart file (`MAGIC_STRING` of `src/lmprestart.h`, with its NUL).
const LAMMPS_MAGIC: &[u8] = b"LammpS RestartT\0";

const HEADER: usize = 16 + 4 + 8;

#[derive(Debug, thiserror::Error)]
pub enum RestartError {
    #[error("Cannot open restart file {0}: {1}")]
    Open(String, String),
    #[error("Cannot write restart file {0}: {1}")]
    Write(String, String),
    #[error("Invalid restart file {0}: not a sablier restart file")]
    NotRestart(String),
    #[error("Restart file {0} was written by LAMMPS; sablier reads only its own restart files: convert it with `lmp -restart2data {0} FILE.data` and use read_data")]
    Lammps(String),
    #[error("Restart file {0} has format version {1}; this sablier reads version {2}")]
    Version(String, u32, u32),
    #[error("Restart file {0} is truncated: {1}")]
    Truncated(String, String),
    #[error("Restart file {0} is damaged: checksum {1:08x} does not match the stored {2:08x}")]
    Checksum(String, u32, u32),
    #[error("Restart file {0} is damaged: {1}")]
    Corrupt(String, String),
}

/// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), bytewise with a table built once.
pub fn crc32(bytes: &[u8]) -> u32 {
    static TABLE: std::sync::OnceLock<[u32; 256]> = std::sync::OnceLock::new();
    let table = TABLE.get_or_init(|| {
        let mut t = [0u32; 256];
        for (n, e) in t.iter_mut().enumerate() {
            let mut c = n as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
            }
            *e = c;
        }
        t
    });
    let mut c = 0xFFFF_FFFFu32;
    for &b in bytes {
        c = table[((c ^ b as u32) & 0xFF) as usize] ^ (c >> 8);
    }
    c ^ 0xFFFF_FFFF
}

/// Frames `payload` and writes it to `path` via `path.partial` + fsync + rename.
pub fn write_file(path: &Path, payload: &[u8]) -> Result<(), RestartError> {
    let name = path.display().to_string();
    let mut bytes = Vec::with_capacity(HEADER + payload.len() + 4);
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&VERSION.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(payload);
    let crc = crc32(&bytes);
    bytes.extend_from_slice(&crc.to_le_bytes());
    super::write_atomically(path, &bytes).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound | std::io::ErrorKind::PermissionDenied => RestartError::Open(name.clone(), e.to_string()),
        _ => RestartError::Write(name.clone(), e.to_string()),
    })
}

/// Reads and checks a framed file; returns its format version and the payload.
pub fn read_file(path: &Path) -> Result<(u32, Vec<u8>), RestartError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| RestartError::Open(name.clone(), crate::interpreter::error::io_reason(&e)))?;
    unframe(&name, &bytes).map(|(v, p)| (v, p.to_vec()))
}

/// Checks magic, version, length and checksum of a whole file's bytes; returns the version and the payload.
pub fn unframe<'a>(name: &str, bytes: &'a [u8]) -> Result<(u32, &'a [u8]), RestartError> {
    if bytes.starts_with(LAMMPS_MAGIC) {
        return Err(RestartError::Lammps(name.to_string()));
    }
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        return Err(RestartError::NotRestart(name.to_string()));
    }
    if bytes.len() < HEADER {
        return Err(RestartError::Truncated(name.to_string(), format!("{} bytes, the header alone is {}", bytes.len(), HEADER)));
    }
    let version = u32::from_le_bytes([bytes[16], bytes[17], bytes[18], bytes[19]]);
    if !(OLDEST..=VERSION).contains(&version) {
        return Err(RestartError::Version(name.to_string(), version, VERSION));
    }
    let mut len8 = [0u8; 8];
    len8.copy_from_slice(&bytes[20..28]);
    let len = u64::from_le_bytes(len8);
    let want = (HEADER as u64).checked_add(len).and_then(|n| n.checked_add(4));
    match want {
        Some(w) if w == bytes.len() as u64 => {}
        Some(w) if w > bytes.len() as u64 => {
            return Err(RestartError::Truncated(name.to_string(), format!("{} bytes of the {} its header announces", bytes.len(), w)))
        }
        _ => return Err(RestartError::Corrupt(name.to_string(), format!("{} bytes, but the header announces a payload of {}", bytes.len(), len))),
    }
    let body = bytes.len() - 4;
    let stored = u32::from_le_bytes([bytes[body], bytes[body + 1], bytes[body + 2], bytes[body + 3]]);
    let found = crc32(&bytes[..body]);
    if stored != found {
        return Err(RestartError::Checksum(name.to_string(), found, stored));
    }
    Ok((version, &bytes[HEADER..body]))
}

/// Appends little-endian fields to a payload.
#[derive(Default)]
pub struct Encoder {
    pub buf: Vec<u8>,
}

impl Encoder {
    pub fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }
    pub fn bool(&mut self, v: bool) {
        self.buf.push(v as u8);
    }
    pub fn u32(&mut self, v: u32) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    pub fn u64(&mut self, v: u64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    pub fn i64(&mut self, v: i64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    pub fn len(&mut self, n: usize) {
        self.u64(n as u64);
    }
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    pub fn f64s(&mut self, v: &[f64]) {
        for &x in v {
            self.f64(x);
        }
    }
    pub fn str(&mut self, s: &str) {
        self.len(s.len());
        self.buf.extend_from_slice(s.as_bytes());
    }
    /// A section tag, so a reader that goes astray stops at the next tag with a clear message.
    pub fn tag(&mut self, t: &[u8; 4]) {
        self.buf.extend_from_slice(t);
    }
}

/// Reads fields back, every read bounds-checked: a damaged payload is an error, never a panic.
pub struct Decoder<'a> {
    /// The format version of the file the payload came from (what changed between versions is read accordingly).
    pub version: u32,
    name: String,
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Decoder<'a> {
    pub fn new(name: &str, bytes: &'a [u8]) -> Decoder<'a> {
        Decoder { version: VERSION, name: name.to_string(), bytes, pos: 0 }
    }

    pub fn corrupt(&self, what: impl std::fmt::Display) -> RestartError {
        RestartError::Corrupt(self.name.clone(), format!("{} (at payload byte {})", what, self.pos))
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], RestartError> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.bytes.len()).ok_or_else(|| self.corrupt(format!("needs {} more bytes than it holds", n)))?;
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    pub fn u8(&mut self) -> Result<u8, RestartError> {
        Ok(self.take(1)?[0])
    }
    pub fn bool(&mut self) -> Result<bool, RestartError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(self.corrupt(format!("flag byte {}", b))),
        }
    }
    pub fn u32(&mut self) -> Result<u32, RestartError> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    pub fn u64(&mut self) -> Result<u64, RestartError> {
        let mut a = [0u8; 8];
        a.copy_from_slice(self.take(8)?);
        Ok(u64::from_le_bytes(a))
    }
    pub fn i64(&mut self) -> Result<i64, RestartError> {
        Ok(self.u64()? as i64)
    }
    /// A count of items of `item_bytes` each, refused when the rest of the payload cannot hold them
    /// (so a damaged count never makes us allocate gigabytes).
    pub fn len(&mut self, item_bytes: usize) -> Result<usize, RestartError> {
        let n = self.u64()?;
        let left = (self.bytes.len() - self.pos) as u64;
        if n.saturating_mul(item_bytes.max(1) as u64) > left {
            return Err(self.corrupt(format!("a count of {} items does not fit in the {} bytes left", n, left)));
        }
        Ok(n as usize)
    }
    pub fn f64(&mut self) -> Result<f64, RestartError> {
        Ok(f64::from_bits(self.u64()?))
    }
    pub fn f64_3(&mut self) -> Result<[f64; 3], RestartError> {
        Ok([self.f64()?, self.f64()?, self.f64()?])
    }
    pub fn str(&mut self) -> Result<String, RestartError> {
        let n = self.len(1)?;
        let b = self.take(n)?;
        String::from_utf8(b.to_vec()).map_err(|_| self.corrupt("a name that is not UTF-8"))
    }
    pub fn tag(&mut self, t: &[u8; 4]) -> Result<(), RestartError> {
        let b = self.take(4)?;
        if b != t {
            return Err(self.corrupt(format!("expected section {:?}, found {:?}", String::from_utf8_lossy(t), String::from_utf8_lossy(b))));
        }
        Ok(())
    }
    pub fn finish(&self) -> Result<(), RestartError> {
        if self.pos != self.bytes.len() {
            return Err(self.corrupt(format!("{} unread bytes after the last section", self.bytes.len() - self.pos)));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_check_value() {
        // The standard check value of CRC-32/ISO-HDLC for the ASCII digits 1..9.
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn every_single_bit_flip_is_caught() {
        let mut e = Encoder::default();
        e.f64(1.5);
        e.str("fix");
        let mut framed = Vec::new();
        framed.extend_from_slice(MAGIC);
        framed.extend_from_slice(&VERSION.to_le_bytes());
        framed.extend_from_slice(&(e.buf.len() as u64).to_le_bytes());
        framed.extend_from_slice(&e.buf);
        let c = crc32(&framed);
        framed.extend_from_slice(&c.to_le_bytes());
        assert!(unframe("x", &framed).is_ok());
        for byte in 0..framed.len() {
            for bit in 0..8 {
                let mut d = framed.clone();
                d[byte] ^= 1 << bit;
                assert!(unframe("x", &d).is_err(), "flip of bit {} in byte {} went unnoticed", bit, byte);
            }
        }
        for cut in 0..framed.len() {
            assert!(unframe("x", &framed[..cut]).is_err());
        }
    }
}
