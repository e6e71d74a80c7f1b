//! The table data file of a generated module (`generated/src/<model>.tables.bin`): the fitted
//! spline coefficients of a model's tables ([`crate::table::Table::coefficients`] layout)
//! out of the module's text, embedded by `include_bytes!` and decoded when the parameters are
//! built (`Parameters::default`), never on the step path. vdyn-gen writes it with [`encode`];
//! the module reads it with [`decode`], so the layout lives here only:
//!
//! | offset        | bytes   | content                                                     |
//! |---------------|---------|-------------------------------------------------------------|
//! | 0             | 8       | magic `VDYNTAB1` (the `1` is the layout version)            |
//! | 8             | 8       | `n`, the number of tables (u64 little-endian)               |
//! | 16            | 8       | `N`, the total number of coefficients (u64 LE)              |
//! | 24            | 8       | 64-bit FNV-1a hash of the coefficient bytes (u64 LE)        |
//! | 32            | 8 `n`   | coefficients of each table, in the module's field order (u64 LE) |
//! | 32 + 8 `n`    | 8 `N`   | the coefficients, table after table, f64 little-endian      |
//!
//! The file is exactly `32 + 8 n + 8 N` bytes. Little-endian and IEEE 754 binary64 on every
//! platform, so the numbers are the bits vdyn-gen fitted (the C data file prints the same
//! numbers: C and Rust compute bit for bit the same).

/// The first 8 bytes of a table data file.
pub const MAGIC: [u8; 8] = *b"VDYNTAB1";

/// Bytes before the per-table counts.
const HEADER: usize = 32;

/// Why a table data file does not match the module that embeds it (a file regenerated
/// without its module, or damaged).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TableDataError {
    #[error("table data: not a vdyn table data file (magic {0:?})")]
    Magic(Vec<u8>),
    #[error("table data: {found} bytes, the header says {expected}")]
    Length { expected: usize, found: usize },
    #[error("table data: table counts {found:?}, the module expects {expected:?}")]
    Counts {
        expected: Vec<usize>,
        found: Vec<usize>,
    },
    #[error("table data: checksum {found:016x}, the header says {expected:016x}")]
    Checksum { expected: u64, found: u64 },
}

/// 64-bit FNV-1a of `bytes` (as `Plan::fingerprint`).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The data file of `tables` (each a table's coefficients, in field order).
pub fn encode(tables: &[&[f64]]) -> Vec<u8> {
    let total: usize = tables.iter().map(|t| t.len()).sum();
    let mut payload = Vec::with_capacity(8 * total);
    for v in tables.iter().flat_map(|t| t.iter()) {
        payload.extend_from_slice(&v.to_le_bytes());
    }
    let mut out = Vec::with_capacity(HEADER + 8 * tables.len() + payload.len());
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&(tables.len() as u64).to_le_bytes());
    out.extend_from_slice(&(total as u64).to_le_bytes());
    out.extend_from_slice(&fnv1a(&payload).to_le_bytes());
    for t in tables {
        out.extend_from_slice(&(t.len() as u64).to_le_bytes());
    }
    out.extend_from_slice(&payload);
    out
}

fn word(bytes: &[u8], at: usize) -> u64 {
    let mut w = [0u8; 8];
    w.copy_from_slice(&bytes[at..at + 8]);
    u64::from_le_bytes(w)
}

/// The coefficients of each table of a data file whose tables have `expected` coefficients
/// each (what the module was generated with); any mismatch of magic, counts, length or
/// checksum is an error.
pub fn decode(bytes: &[u8], expected: &[usize]) -> Result<Vec<Vec<f64>>, TableDataError> {
    if bytes.len() < HEADER || bytes[..8] != MAGIC {
        return Err(TableDataError::Magic(bytes[..bytes.len().min(8)].to_vec()));
    }
    let n = word(bytes, 8) as usize;
    let total = word(bytes, 16) as usize;
    let length = n
        .checked_add(total)
        .and_then(|w| w.checked_mul(8))
        .and_then(|b| b.checked_add(HEADER))
        .unwrap_or(usize::MAX);
    if length != bytes.len() {
        return Err(TableDataError::Length {
            expected: length,
            found: bytes.len(),
        });
    }
    let counts: Vec<usize> = (0..n)
        .map(|k| word(bytes, HEADER + 8 * k) as usize)
        .collect();
    if counts != expected || counts.iter().sum::<usize>() != total {
        return Err(TableDataError::Counts {
            expected: expected.to_vec(),
            found: counts,
        });
    }
    let payload = &bytes[HEADER + 8 * n..];
    let (stored, found) = (word(bytes, 24), fnv1a(payload));
    if stored != found {
        return Err(TableDataError::Checksum {
            expected: stored,
            found,
        });
    }
    let mut values = payload.chunks_exact(8).map(|c| f64::from_bits(word(c, 0)));
    Ok(counts
        .iter()
        .map(|&len| values.by_ref().take(len).collect())
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_keeps_every_bit() {
        let a = [1.0, -0.0, f64::MIN_POSITIVE, 1.0 / 3.0];
        let b = [f64::MAX, -2.5e-300];
        let bytes = encode(&[&a, &b]);
        assert_eq!(bytes.len(), 32 + 8 * 2 + 8 * 6);
        let back = decode(&bytes, &[4, 2]).expect("decode");
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back[0]), bits(&a));
        assert_eq!(bits(&back[1]), bits(&b));
        assert_eq!(
            decode(&encode(&[]), &[]).expect("empty"),
            Vec::<Vec<f64>>::new()
        );
    }

    #[test]
    fn a_mismatched_or_damaged_file_is_refused() {
        let bytes = encode(&[&[1.0, 2.0], &[3.0]]);
        assert!(matches!(
            decode(&bytes, &[2, 2]),
            Err(TableDataError::Counts { .. })
        ));
        assert!(matches!(
            decode(&bytes[..bytes.len() - 8], &[2, 1]),
            Err(TableDataError::Length { .. })
        ));
        let mut flipped = bytes.clone();
        let last = flipped.len() - 1;
        flipped[last] ^= 1;
        assert!(matches!(
            decode(&flipped, &[2, 1]),
            Err(TableDataError::Checksum { .. })
        ));
        let mut magic = bytes;
        magic[0] = b'X';
        assert!(matches!(
            decode(&magic, &[2, 1]),
            Err(TableDataError::Magic(_))
        ));
        assert!(matches!(
            decode(b"VDYN", &[]),
            Err(TableDataError::Magic(_))
        ));
    }
}
