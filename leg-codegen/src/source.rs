//! Reading input files as text: a size limit, UTF-8 with the position of the first bad byte,
//! and a leading byte-order mark dropped (an editor's, not part of the first key).

use crate::error::{Diagnostic, Loc};
use crate::problem::Syntax;
use std::path::Path;

/// The largest spec, URDF or log file read, bytes: far beyond any robot's (the largest URDF
/// of example-robot-data is 1.4 MB), small enough that memory stays bounded.
pub const MAX_FILE: u64 = 64 << 20;

/// Why a file's text could not be had.
#[derive(Debug)]
pub enum TextError {
    /// The file could not be read.
    Io(std::io::Error),
    /// Not text: where, and what is wrong.
    Bad(Diagnostic),
}

/// Reads a file as text, within [`MAX_FILE`].
pub fn read(path: &Path) -> Result<String, TextError> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(TextError::Io)?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE + 1).read_to_end(&mut bytes).map_err(TextError::Io)?;
    if bytes.len() as u64 > MAX_FILE {
        let problem = Syntax::TooLarge { limit_mib: MAX_FILE >> 20 };
        return Err(TextError::Bad(Diagnostic::new(Loc { line: 1, col: 1 }, problem)));
    }
    decode(bytes).map_err(TextError::Bad)
}

/// Bytes as text: UTF-8 (the first bad byte located by line and column), without a leading BOM.
pub fn decode(bytes: Vec<u8>) -> Result<String, Diagnostic> {
    match String::from_utf8(bytes) {
        Ok(mut text) => {
            if text.starts_with('\u{feff}') {
                text.drain(..3);
            }
            Ok(text)
        }
        Err(e) => {
            let bytes = e.as_bytes();
            let at = e.utf8_error().valid_up_to();
            let good = std::str::from_utf8(&bytes[..at]).unwrap_or_default();
            let line = good.matches('\n').count() as u32 + 1;
            let col = good.rsplit('\n').next().map_or(0, |l| l.chars().count()) as u32 + 1;
            Err(Diagnostic::new(Loc { line, col }, Syntax::NotUtf8 { byte: bytes[at] }))
        }
    }
}

/// Text without a leading BOM.
pub fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_bytes_are_located_and_a_bom_is_dropped() {
        let e = decode(b"a: 1\nbc: \xff\n".to_vec()).unwrap_err();
        assert_eq!(e.loc, Loc { line: 2, col: 5 });
        assert!(e.message().contains("0xff"), "{}", e.message());
        assert_eq!(decode(b"\xef\xbb\xbfname: x".to_vec()).unwrap(), "name: x");
    }
}
