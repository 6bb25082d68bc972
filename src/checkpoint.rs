//! Checkpoints (issue 13): everything the next step of a run reads, written between two steps
//! so that a resumed run continues with the same bits as one that was never stopped.
//!
//! A checkpoint file is a versioned header and three sections, each its length, its CRC-32
//! and its bytes:
//!
//! ```text
//! "FMHDCKPT"  format version (u32 LE)  number of sections (u32 LE)
//! provenance  (postcard: program version, commit, the resolved scene.toml, step, t)
//! core state  (postcard: mesh, grid, history, counters; [`crate::simulation::Simulation::checkpoint`])
//! back end    (the back end's own bytes; [`crate::backend::Backend::save`])
//! ```
//!
//! postcard writes an f64 as its 8 little-endian bytes, so every value comes back exactly.
//! The random generator is drawn only at the start (particle jitter, mesh perturbation),
//! from seeds that are part of the resolved scene, so no generator state is stored.
//! A file of another format version, a corrupted or truncated file, or a checkpoint of
//! another scene is refused as bad input (exit status 2) with one line saying which.

use crate::error::InputError;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::io;
use std::path::Path;

/// Version of the file layout and of the sections' contents; a change of either is a new one.
pub const FORMAT_VERSION: u32 = 2;

/// The first bytes of every checkpoint file.
pub const MAGIC: &[u8; 8] = b"FMHDCKPT";

/// The file name of a run directory's checkpoint.
pub const FILE_NAME: &str = "checkpoint.bin";

const SECTIONS: u32 = 3;

/// Who wrote a checkpoint, for which scene, and when in the run.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct Provenance {
    /// Program version and commit of the writer.
    pub version: String,
    pub commit: String,
    /// The resolved scene (scene.toml without its `[run]` table and checkpoint interval).
    pub scene: String,
    pub step: u64,
    pub t: f64,
}

/// A checkpoint in memory: provenance and the two states as bytes.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint {
    pub provenance: Provenance,
    pub core: Vec<u8>,
    pub backend: Vec<u8>,
}

/// A value as postcard bytes.
pub fn encode<T: Serialize + ?Sized>(value: &T) -> Vec<u8> {
    postcard::to_stdvec(value).expect("checkpoint state serialises")
}

/// A value from postcard bytes that must hold exactly it (`what` names it in the message).
pub fn decode<T: DeserializeOwned>(bytes: &[u8], what: &str) -> Result<T, InputError> {
    match postcard::take_from_bytes(bytes) {
        Ok((value, [])) => Ok(value),
        Ok((_, rest)) => Err(InputError::new(format!("corrupted {what}: {} bytes left over", rest.len()))),
        Err(e) => Err(InputError::new(format!("corrupted {what}: {e}"))),
    }
}

impl Checkpoint {
    /// The file's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let provenance = encode(&self.provenance);
        let mut out = Vec::with_capacity(32 + provenance.len() + self.core.len() + self.backend.len());
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&SECTIONS.to_le_bytes());
        for section in [&provenance[..], &self.core, &self.backend] {
            out.extend_from_slice(&(section.len() as u64).to_le_bytes());
            out.extend_from_slice(&crc32fast::hash(section).to_le_bytes());
            out.extend_from_slice(section);
        }
        out
    }

    /// Parse a file's bytes; the message of a refusal says why (not a checkpoint, another
    /// format version, truncated, corrupted).
    pub fn from_bytes(bytes: &[u8]) -> Result<Checkpoint, InputError> {
        let mut r = Cursor { bytes, at: 0 };
        if r.take(MAGIC.len()).ok() != Some(&MAGIC[..]) {
            return Err(InputError::new("not a flipmhd checkpoint (no FMHDCKPT header)"));
        }
        let version = r.u32()?;
        if version != FORMAT_VERSION {
            return Err(InputError::new(format!("checkpoint format version {version}, this program reads version {FORMAT_VERSION} only")));
        }
        let sections = r.u32()?;
        if sections != SECTIONS {
            return Err(InputError::new(format!("corrupted: {sections} sections, expected {SECTIONS}")));
        }
        let names = ["provenance", "core state", "back-end state"];
        let mut parts = Vec::with_capacity(names.len());
        for name in names {
            let len = r.u64()?;
            let crc = r.u32()?;
            let len = usize::try_from(len).map_err(|_| InputError::new(format!("corrupted: {name} length {len}")))?;
            let data = r.take(len).map_err(|_| InputError::new(format!("truncated in the {name} section")))?;
            if crc32fast::hash(data) != crc {
                return Err(InputError::new(format!("corrupted: the {name} section fails its CRC-32 check")));
            }
            parts.push(data);
        }
        if r.at != bytes.len() {
            return Err(InputError::new(format!("corrupted: {} bytes after the last section", bytes.len() - r.at)));
        }
        let provenance = decode(parts[0], "provenance")?;
        Ok(Checkpoint { provenance, core: parts[1].to_vec(), backend: parts[2].to_vec() })
    }

    /// Read a checkpoint file; a refusal names the file.
    pub fn read(path: &Path) -> Result<Checkpoint, InputError> {
        let bytes = std::fs::read(path).map_err(|e| InputError::new(format!("checkpoint {}: {e}", path.display())))?;
        Checkpoint::from_bytes(&bytes).map_err(|e| InputError::new(format!("checkpoint {}: {e}", path.display())))
    }

    /// Write atomically: a temporary sibling, flushed to disk (fsync), renamed into place,
    /// then the directory flushed so that the rename survives a crash. A failure leaves the
    /// previous checkpoint whole.
    pub fn write(&self, path: &Path) -> io::Result<()> {
        crate::output::atomic::write_atomic(path, &self.to_bytes())?;
        let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        // Directories can be opened and flushed on Unix; elsewhere the rename is what there is.
        #[cfg(unix)]
        std::fs::File::open(dir)?.sync_all()?;
        Ok(())
    }
}

/// Reads the header fields in order, failing on a short file.
struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], InputError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len()).ok_or_else(|| InputError::new("truncated header"))?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }

    fn u32(&mut self) -> Result<u32, InputError> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")))
    }

    fn u64(&mut self) -> Result<u64, InputError> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Checkpoint {
        let provenance = Provenance { version: "0.1.0".into(), commit: "abc".into(), scene: "[scene]\n".into(), step: 7, t: 0.1 + 0.2 };
        Checkpoint { provenance, core: encode(&vec![f64::MIN_POSITIVE, -0.0, 1.0 / 3.0, f64::NAN]), backend: vec![1, 2, 3] }
    }

    #[test]
    fn bytes_round_trip_exactly() {
        let c = sample();
        let back = Checkpoint::from_bytes(&c.to_bytes()).unwrap();
        assert_eq!(back.provenance, c.provenance);
        let v: Vec<f64> = decode(&back.core, "core").unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&v), bits(&[f64::MIN_POSITIVE, -0.0, 1.0 / 3.0, f64::NAN]));
        assert_eq!(back.backend, vec![1, 2, 3]);
    }

    #[test]
    fn every_truncation_and_every_flipped_byte_is_refused() {
        let bytes = sample().to_bytes();
        for n in 0..bytes.len() {
            assert!(Checkpoint::from_bytes(&bytes[..n]).is_err(), "truncated to {n} bytes");
        }
        for k in 0..bytes.len() {
            let mut b = bytes.clone();
            b[k] ^= 0x10;
            let err = Checkpoint::from_bytes(&b).expect_err("flipped byte");
            assert!(!err.0.contains('\n'));
        }
        let mut b = bytes.clone();
        b[8] = (FORMAT_VERSION + 1) as u8;
        let other = format!("format version {}", FORMAT_VERSION + 1);
        assert!(Checkpoint::from_bytes(&b).unwrap_err().0.contains(&other));
    }
}
