//! The TNO/ADAMS property-file syntax (`.tir`): `[SECTION]` headers, `KEY = value` lines with
//! `$` or `!` trailing comments, quoted strings, `$`/`!` comment lines, and table sections
//! (`{col col}` header followed by rows of numbers, e.g. MF 5.2's `[SHAPE]`). This file only
//! reads the syntax; what the keys mean is `params.rs`.

use super::TyreError;
use std::path::{Path, PathBuf};

/// A value as written: a number (Fortran `1.0D+05` accepted) or text (quoted or bare).
#[derive(Debug, Clone, PartialEq)]
pub enum TirValue {
    Number(f64),
    Text(String),
}

/// One `KEY = value` line.
#[derive(Debug, Clone, PartialEq)]
pub struct TirEntry {
    /// Section name without brackets, upper case.
    pub section: String,
    /// Key, upper case.
    pub key: String,
    pub value: TirValue,
    /// The value exactly as written (quotes removed, comment stripped).
    pub raw: String,
    /// 1-based line number.
    pub line: usize,
}

/// A table section: header `{...}` and numeric rows.
#[derive(Debug, Clone, PartialEq)]
pub struct TirTable {
    pub section: String,
    pub header: String,
    pub rows: Vec<Vec<f64>>,
    pub line: usize,
}

/// A parsed property file, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct TirDocument {
    pub path: PathBuf,
    pub entries: Vec<TirEntry>,
    pub tables: Vec<TirTable>,
    /// 1-based line of each `[SECTION]` header, in file order.
    pub sections: Vec<(String, usize)>,
    /// Number of lines in the file.
    pub line_count: usize,
}

impl TirDocument {
    pub fn read(path: &Path) -> Result<TirDocument, TyreError> {
        let bytes = crate::files::read_bytes(path).map_err(|source| TyreError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        // Property files are ASCII, but comments written on other systems carry Latin-1
        // bytes (°, µ): keep going, such bytes only ever sit in comments or text values.
        Self::parse(&String::from_utf8_lossy(&bytes), path)
    }

    /// Parse `text`; `path` only names the file in errors.
    pub fn parse(text: &str, path: &Path) -> Result<TirDocument, TyreError> {
        let mut doc = TirDocument {
            path: path.to_path_buf(),
            entries: Vec::new(),
            tables: Vec::new(),
            sections: Vec::new(),
            line_count: 0,
        };
        let malformed = |line: usize, message: String| TyreError::Malformed {
            path: path.to_path_buf(),
            line,
            message,
        };
        let mut section = String::new();
        let mut in_table = false;
        for (index, raw_line) in text.lines().enumerate() {
            let line_no = index + 1;
            doc.line_count = line_no;
            let line = raw_line.trim();
            if line.is_empty() || line.starts_with('$') || line.starts_with('!') {
                continue;
            }
            if let Some(rest) = line.strip_prefix('[') {
                let name = strip_comment(rest).trim_end();
                let Some(name) = name.strip_suffix(']') else {
                    return Err(malformed(
                        line_no,
                        format!("section header {line:?} has no ']'"),
                    ));
                };
                let name = name.trim();
                if name.is_empty() {
                    return Err(malformed(line_no, "empty section name".into()));
                }
                section = name.to_ascii_uppercase();
                doc.sections.push((section.clone(), line_no));
                in_table = false;
                continue;
            }
            if line.starts_with('{') {
                if section.is_empty() {
                    return Err(malformed(
                        line_no,
                        "table header before any [SECTION]".into(),
                    ));
                }
                doc.tables.push(TirTable {
                    section: section.clone(),
                    header: line.to_string(),
                    rows: Vec::new(),
                    line: line_no,
                });
                in_table = true;
                continue;
            }
            if in_table && !line.contains('=') {
                let body = strip_comment(line);
                let mut row = Vec::new();
                for word in body.split_whitespace() {
                    row.push(parse_number(word).ok_or_else(|| {
                        malformed(line_no, format!("table row value {word:?} is not a number"))
                    })?);
                }
                if let Some(table) = doc.tables.last_mut() {
                    table.rows.push(row);
                }
                continue;
            }
            let Some(eq) = line.find('=') else {
                return Err(malformed(
                    line_no,
                    format!("expected `KEY = value`, `[SECTION]` or a comment, found {line:?}"),
                ));
            };
            if section.is_empty() {
                return Err(malformed(
                    line_no,
                    "`KEY = value` before any [SECTION]".into(),
                ));
            }
            let key = line[..eq].trim();
            if key.is_empty() || !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(malformed(line_no, format!("invalid key {key:?}")));
            }
            let value_text = line[eq + 1..].trim_start();
            let (value, raw) = if let Some(quoted) = value_text.strip_prefix('\'') {
                let Some(end) = quoted.find('\'') else {
                    return Err(malformed(
                        line_no,
                        format!("unterminated quoted value for {key}"),
                    ));
                };
                let after = quoted[end + 1..].trim();
                if !(after.is_empty() || after.starts_with('$') || after.starts_with('!')) {
                    return Err(malformed(
                        line_no,
                        format!("unexpected text {after:?} after the quoted value of {key}"),
                    ));
                }
                let s = quoted[..end].to_string();
                (TirValue::Text(s.clone()), s)
            } else {
                let body = strip_comment(value_text).trim();
                if body.is_empty() {
                    return Err(malformed(line_no, format!("{key} has no value")));
                }
                if body.split_whitespace().count() > 1 {
                    return Err(malformed(
                        line_no,
                        format!("{key} = {body:?}: more than one value"),
                    ));
                }
                match parse_number(body) {
                    Some(x) => (TirValue::Number(x), body.to_string()),
                    None => (TirValue::Text(body.to_string()), body.to_string()),
                }
            };
            doc.entries.push(TirEntry {
                section: section.clone(),
                key: key.to_ascii_uppercase(),
                value,
                raw,
                line: line_no,
            });
        }
        Ok(doc)
    }

    /// Line of the `[SECTION]` header, if the file has it.
    pub fn section_line(&self, section: &str) -> Option<usize> {
        self.sections
            .iter()
            .find(|(name, _)| name == section)
            .map(|(_, line)| *line)
    }
}

/// Drop a trailing `$...` or `!...` comment.
fn strip_comment(s: &str) -> &str {
    match s.find(['$', '!']) {
        Some(i) => &s[..i],
        None => s,
    }
}

/// A decimal number, with Fortran `D` exponents (`1.0D+05`) accepted.
pub fn parse_number(word: &str) -> Option<f64> {
    let first = word.chars().next()?;
    if !(first.is_ascii_digit() || matches!(first, '+' | '-' | '.')) {
        return None; // rejects "inf", "nan", bare words
    }
    let normalised: String = word
        .chars()
        .map(|c| if c == 'D' || c == 'd' { 'e' } else { c })
        .collect();
    normalised.parse::<f64>().ok().filter(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<TirDocument, TyreError> {
        TirDocument::parse(text, Path::new("t.tir"))
    }

    #[test]
    fn reads_sections_values_comments() {
        let doc = parse(
            "[MDI_HEADER]\nFILE_TYPE ='tir' $ c\n$ comment\n! also\n[VERTICAL]\n\
             FNOMIN = 4.0D+03 $Nominal\nQ_FZ2 = 1.5e-1\nX=  -2 ! bang\nNAME = USER\n",
        )
        .unwrap();
        assert_eq!(doc.entries.len(), 5);
        assert_eq!(doc.entries[0].value, TirValue::Text("tir".into()));
        assert_eq!(doc.entries[1].value, TirValue::Number(4000.0));
        assert_eq!(doc.entries[1].line, 6);
        assert_eq!(doc.entries[1].section, "VERTICAL");
        assert_eq!(doc.entries[2].value, TirValue::Number(0.15));
        assert_eq!(doc.entries[3].value, TirValue::Number(-2.0));
        assert_eq!(doc.entries[4].value, TirValue::Text("USER".into()));
        assert_eq!(doc.section_line("VERTICAL"), Some(5));
    }

    #[test]
    fn reads_table_sections() {
        let doc =
            parse("[SHAPE]\n{radial width}\n 1.0 0.0\n 0.9 1.0\n[MODEL]\nFITTYP = 6\n").unwrap();
        assert_eq!(doc.tables.len(), 1);
        assert_eq!(doc.tables[0].rows, vec![vec![1.0, 0.0], vec![0.9, 1.0]]);
        assert_eq!(doc.entries.len(), 1);
    }

    #[test]
    fn malformed_lines_name_the_line() {
        let e = parse("[A]\nX = 1\nthis is not a key\n")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("t.tir:3:"), "{e}");
        let e = parse("[A]\nX = 'abc\n").unwrap_err().to_string();
        assert!(e.starts_with("t.tir:2:"), "{e}");
        let e = parse("[A\n").unwrap_err().to_string();
        assert!(e.starts_with("t.tir:1:"), "{e}");
        let e = parse("X = 1\n").unwrap_err().to_string();
        assert!(e.starts_with("t.tir:1:"), "{e}");
        let e = parse("[A]\nX = 1 2\n").unwrap_err().to_string();
        assert!(e.starts_with("t.tir:2:"), "{e}");
        let e = parse("[A]\nX =\n").unwrap_err().to_string();
        assert!(e.starts_with("t.tir:2:"), "{e}");
    }

    #[test]
    fn crlf_and_latin1_comments() {
        let dir = std::env::temp_dir().join(format!("vdyn_tir_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("latin1.tir");
        std::fs::write(
            &path,
            b"[MODEL]\r\nFITTYP = 61 $ angle in \xb0\r\nLONGVL = 16.7\r\n",
        )
        .unwrap();
        let doc = TirDocument::read(&path).unwrap();
        assert_eq!(doc.entries.len(), 2);
        assert_eq!(doc.entries[0].value, TirValue::Number(61.0));
        assert_eq!(doc.entries[1].value, TirValue::Number(16.7));
        assert_eq!(doc.entries[1].line, 3);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn numbers() {
        assert_eq!(parse_number("1.0D+05"), Some(1.0e5));
        assert_eq!(parse_number("-8.731E-5"), Some(-8.731e-5));
        assert_eq!(parse_number(".5"), Some(0.5));
        assert_eq!(parse_number("abc"), None);
        assert_eq!(parse_number("inf"), None);
        assert_eq!(parse_number("1.2.3"), None);
    }
}
