//! Reading the files a model names (tables, `.tir` property files, roads): regular files
//! only, so a path to a device or a FIFO (`/dev/zero`, `/dev/stdin`) in a model file is an
//! error, not an endless read that grows until memory runs out (or waits forever).

use std::io;
use std::path::Path;

/// The bytes of the regular file at `path`.
pub fn read_bytes(path: &Path) -> io::Result<Vec<u8>> {
    if !std::fs::metadata(path)?.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a regular file (a device, a FIFO or a folder)",
        ));
    }
    std::fs::read(path)
}

/// The text of the regular file at `path` (UTF-8).
pub fn read_text(path: &Path) -> io::Result<String> {
    String::from_utf8(read_bytes(path)?).map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_what_is_not_a_regular_file() {
        let folder = read_bytes(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap_err();
        assert_eq!(folder.kind(), io::ErrorKind::InvalidInput);
        #[cfg(unix)]
        {
            let device = read_text(Path::new("/dev/zero")).unwrap_err();
            assert_eq!(device.kind(), io::ErrorKind::InvalidInput);
        }
        let this = read_text(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src/files.rs"));
        assert!(this.unwrap().contains("regular file"));
    }
}
