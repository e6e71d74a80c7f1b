//! ASAM OpenCRG 1.2 reader (ASCII `LRFI`/`LDFI`/`KRFI`/`KDFI` and binary `KRBI`/`KDBI`/
//! `LRBI`/`LDBI`): the text header in `$` blocks, then the data after the `$$$$` line.
//!
//! * `$ROAD_CRG`: `REFERENCE_LINE_START_U/END_U/INCREMENT`, `LONG_SECTION_V_RIGHT/LEFT/
//!   INCREMENT`, `REFERENCE_LINE_START/END_X/Y/PHI/Z`, slope `_S`, bank `_B` (keys are
//!   case-insensitive, `!` starts a comment, `*` in column 1 a comment line).
//! * `$KD_DEFINITION`: `#:` the data format; `U:` the virtual u channel (no data column);
//!   `D:` one data column each: `reference line phi,rad`, `reference line banking,m/m`,
//!   `reference line slope,m/m`, `reference line x,m` / `y,m`, and the long sections,
//!   either `long section N,m` (v from the header's right border and increment) or
//!   `long section at v = V,m` (explicit, possibly non-uniform v).
//! * Data: ASCII fields of 10 (real) or 20 (double) characters, 80-character records; in
//!   long (`L`) formats each row starts a new record, in kernel (`K`) formats rows follow
//!   each other. A field with a leading `*` is NaN (`*missing*`), except `**unused**` = 0.
//!   Binary values are big-endian IEEE floats (4 bytes) or doubles (8), 80-byte records.
//! * As in the OpenCRG C-API loader, the phi value of the first row is the header's
//!   `REFERENCE_LINE_START_PHI`, and NaN cells are filled by [`CrgNanFill`].
//!
//! Not supported (a clear error, never a silent change of the road): `$ROAD_CRG_MODS`
//! modifiers, `$ROAD_CRG_FILE` includes, curvature channels.
//!
//! Damaged binary data: a binary file that passed through a CR-LF → LF text conversion has
//! lost the 0x0D byte of every 0x0D 0x0A pair in its data, shifting all later values. When
//! the data section is shorter than its whole 80-byte records, contains no 0x0D 0x0A pair, and
//! the values turn implausible (of size below 10⁻⁹ or above 10⁵, not 0 or NaN) from some point
//! on, the reader puts the lost bytes back before the 0x0A bytes that make all values
//! plausible (a backtracking search), and reports where
//! ([`CrgFile::restored_carriage_returns`]). If no choice does, it fails.

use std::path::{Path, PathBuf};

use super::config::CrgNanFill;
use super::RoadError;

/// What the data channels hold.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Channel {
    Phi,
    Bank,
    Slope,
    X,
    Y,
    U,
    /// Long section by explicit lateral position v \[m\].
    SectionAt(f64),
    /// Long section by number (1 = rightmost).
    SectionNumber(usize),
}

/// The contents of an OpenCRG file.
#[derive(Debug, Clone, PartialEq)]
pub struct CrgFile {
    pub path: PathBuf,
    /// The `#:` format code, upper case (e.g. `LRFI`, `KRBI`).
    pub format: String,
    pub u_start: f64,
    pub u_increment: f64,
    /// Number of cross sections (rows).
    pub nu: usize,
    /// Lateral positions of the long sections, increasing (right to left) \[m\].
    pub v: Vec<f64>,
    /// Elevations, `z[iu * v.len() + iv]` \[m\], NaNs filled.
    pub z: Vec<f64>,
    /// Indices `(iu, iv)` of the cells that were NaN in the file.
    pub nan_cells: Vec<(usize, usize)>,
    pub phi: Option<Vec<f64>>,
    pub bank: Option<Vec<f64>>,
    pub slope: Option<Vec<f64>>,
    pub x: Option<Vec<f64>>,
    pub y: Option<Vec<f64>>,
    pub header: CrgHeader,
    /// Byte offsets (in the data section) where a lost 0x0D was put back.
    pub restored_carriage_returns: Vec<usize>,
}

/// The `$ROAD_CRG` values (missing ones are `None`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CrgHeader {
    pub start_u: Option<f64>,
    pub end_u: Option<f64>,
    pub increment: Option<f64>,
    pub v_right: Option<f64>,
    pub v_left: Option<f64>,
    pub v_increment: Option<f64>,
    pub start_x: Option<f64>,
    pub start_y: Option<f64>,
    pub start_phi: Option<f64>,
    pub end_x: Option<f64>,
    pub end_y: Option<f64>,
    pub end_phi: Option<f64>,
    pub start_z: Option<f64>,
    pub end_z: Option<f64>,
    pub start_slope: Option<f64>,
    pub end_slope: Option<f64>,
    pub start_bank: Option<f64>,
    pub end_bank: Option<f64>,
}

impl CrgFile {
    /// Elevation at node (iu, iv).
    pub fn node(&self, iu: usize, iv: usize) -> f64 {
        self.z[iu * self.v.len() + iv]
    }

    /// u of the last cross section.
    pub fn u_end(&self) -> f64 {
        self.u_start + (self.nu - 1) as f64 * self.u_increment
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Section {
    None,
    Comment,
    Road,
    Options,
    Modifiers,
    Definition,
    Other,
}

struct Format {
    long: bool,
    double: bool,
    ascii: bool,
}

/// Reads an OpenCRG file; errors name the file and, in the header and ASCII data, the line.
pub fn read_crg(path: &Path, nan_fill: CrgNanFill) -> Result<CrgFile, RoadError> {
    let bytes = crate::files::read_bytes(path).map_err(|e| RoadError::io(path, e))?;
    parse_crg(path, &bytes, nan_fill)
}

/// Parses OpenCRG bytes (`path` only names the source in errors).
pub fn parse_crg(path: &Path, bytes: &[u8], nan_fill: CrgNanFill) -> Result<CrgFile, RoadError> {
    // Header lines up to the `$$$$` separator; ISO-8859-1, so each byte is one char.
    let mut header = CrgHeader::default();
    let mut format: Option<(String, usize)> = None;
    let mut channels: Vec<(Channel, usize)> = Vec::new();
    let mut section = Section::None;
    let mut offset = 0usize;
    let mut line_no = 0usize;
    let mut data_start = None;
    while offset < bytes.len() {
        let end = bytes[offset..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |k| offset + k);
        let raw: String = bytes[offset..end].iter().map(|&b| b as char).collect();
        let next = (end + 1).min(bytes.len());
        line_no += 1;
        let line = raw.trim_end_matches('\r');
        offset = next;
        let trimmed = line.trim_start();
        if trimmed.starts_with("$$$$") {
            data_start = Some((next, line_no));
            break;
        }
        if let Some(tag) = trimmed.strip_prefix('$') {
            let tag = tag
                .split('!')
                .next()
                .unwrap_or("")
                .trim()
                .to_ascii_uppercase();
            section = match tag.as_str() {
                "ROAD_CRG" => Section::Road,
                "ROAD_CRG_OPTS" => Section::Options,
                "ROAD_CRG_MODS" => Section::Modifiers,
                "KD_DEFINITION" => Section::Definition,
                "CT" => Section::Comment,
                "ROAD_CRG_FILE" => {
                    return Err(RoadError::parse(
                        path,
                        line_no,
                        1,
                        "$ROAD_CRG_FILE (include files) is not supported",
                    ));
                }
                "" => Section::None,
                _ => Section::Other,
            };
            continue;
        }
        if section == Section::Comment || trimmed.is_empty() || trimmed.starts_with('*') {
            continue;
        }
        let content = line.split('!').next().unwrap_or("");
        if content.trim().is_empty() {
            continue;
        }
        match section {
            Section::Road => parse_road_key(path, line_no, content, &mut header)?,
            Section::Modifiers => {
                return Err(RoadError::parse(
                    path,
                    line_no,
                    1,
                    format!(
                        "$ROAD_CRG_MODS modifier `{}` is not supported",
                        content.trim()
                    ),
                ));
            }
            Section::Definition => {
                let body = content.trim();
                let upper = body.to_ascii_uppercase();
                if let Some(code) = upper.strip_prefix("#:") {
                    let code: String = code.trim().chars().take(4).collect();
                    if code.len() != 4 || !code.chars().all(|c| "LKRDFIB".contains(c)) {
                        return Err(RoadError::parse(
                            path,
                            line_no,
                            1,
                            format!("unknown data format `#:{code}`"),
                        ));
                    }
                    format = Some((code, line_no));
                } else if upper.starts_with("U:") {
                    // The virtual u channel: no data column.
                } else if upper.starts_with("D:") {
                    let channel = parse_channel(path, line_no, &body[2..])?;
                    channels.push((channel, line_no));
                } else {
                    return Err(RoadError::parse(
                        path,
                        line_no,
                        1,
                        format!("unexpected definition `{body}`"),
                    ));
                }
            }
            // Options only tune the C-API's evaluator (warnings, border modes) and are
            // read over; unknown blocks likewise.
            _ => {}
        }
    }
    let (data_start, separator_line) = data_start
        .ok_or_else(|| RoadError::file(path, "no `$$$$` line: the data section is missing"))?;
    let (code, format_line) = format.unwrap_or(("KRBI".into(), 0));
    let fmt = Format {
        long: code.contains('L'),
        double: code.contains('D'),
        ascii: code.contains('F'),
    };
    if channels.is_empty() {
        return Err(RoadError::file(
            path,
            "no `D:` data channels in $KD_DEFINITION",
        ));
    }

    // Lateral positions of the long sections.
    let sections: Vec<(usize, Channel, usize)> = channels
        .iter()
        .enumerate()
        .filter(|(_, (c, _))| matches!(c, Channel::SectionAt(_) | Channel::SectionNumber(_)))
        .map(|(k, (c, l))| (k, *c, *l))
        .collect();
    if sections.len() < 2 {
        return Err(RoadError::file(
            path,
            format!("{} long sections defined, need at least 2", sections.len()),
        ));
    }
    let by_position = sections
        .iter()
        .all(|(_, c, _)| matches!(c, Channel::SectionAt(_)));
    let by_number = sections
        .iter()
        .all(|(_, c, _)| matches!(c, Channel::SectionNumber(_)));
    let mut columns: Vec<(f64, usize)> = Vec::with_capacity(sections.len());
    if by_position {
        for (k, c, _) in &sections {
            if let Channel::SectionAt(v) = c {
                columns.push((*v, *k));
            }
        }
        columns.sort_by(|a, b| a.0.total_cmp(&b.0));
        for w in columns.windows(2) {
            if w[1].0 - w[0].0 < 1.0e-6 {
                return Err(RoadError::file(
                    path,
                    format!(
                        "long sections at v = {} and {} are too close",
                        w[0].0, w[1].0
                    ),
                ));
            }
        }
    } else if by_number {
        let v_right = header.v_right.ok_or_else(|| {
            RoadError::file(
                path,
                "LONG_SECTION_V_RIGHT is missing (needed by numbered long sections)",
            )
        })?;
        let v_inc = match (header.v_increment, header.v_left) {
            (Some(inc), _) => inc,
            (None, Some(left)) => (left - v_right) / (sections.len() - 1) as f64,
            (None, None) => {
                return Err(RoadError::file(path, "LONG_SECTION_V_INCREMENT is missing"))
            }
        };
        if !(v_inc > 0.0) {
            return Err(RoadError::file(
                path,
                format!("LONG_SECTION_V_INCREMENT must be > 0, got {v_inc}"),
            ));
        }
        for (n, (k, c, line)) in sections.iter().enumerate() {
            if *c != Channel::SectionNumber(n + 1) {
                return Err(RoadError::parse(
                    path,
                    *line,
                    1,
                    format!("long section numbers must run 1, 2, …: expected {}", n + 1),
                ));
            }
            columns.push((v_right + n as f64 * v_inc, *k));
        }
        if let Some(left) = header.v_left {
            let last = columns[columns.len() - 1].0;
            if (last - left).abs() > 1.0e-6 * (1.0 + left.abs()) {
                return Err(RoadError::file(
                    path,
                    format!("{} long sections from v = {v_right} by {v_inc} end at {last}, but LONG_SECTION_V_LEFT = {left}", sections.len()),
                ));
            }
        }
    } else {
        return Err(RoadError::file(
            path,
            "long sections mix `at v =` and numbered definitions",
        ));
    }

    // u axis.
    let u_start = header.start_u.unwrap_or(0.0);
    let u_inc = header.increment.unwrap_or(0.01);
    if !(u_inc > 0.0 && u_inc.is_finite()) {
        return Err(RoadError::file(
            path,
            format!("REFERENCE_LINE_INCREMENT must be > 0, got {u_inc}"),
        ));
    }
    let expected_rows = match header.end_u {
        Some(end) => {
            let n = (end - u_start) / u_inc;
            if !(n >= 1.0 - 1e-9) {
                return Err(RoadError::file(
                    path,
                    format!("REFERENCE_LINE_END_U {end} is not beyond START_U {u_start}"),
                ));
            }
            Some((n.round() as usize).saturating_add(1))
        }
        None => None,
    };

    // Data.
    let nch = channels.len();
    let data = &bytes[data_start..];
    let (rows, restored) = if fmt.ascii {
        (
            read_ascii(path, data, separator_line, nch, &fmt, expected_rows)?,
            Vec::new(),
        )
    } else {
        let rows = expected_rows.ok_or_else(|| {
            RoadError::file(
                path,
                "binary data needs REFERENCE_LINE_END_U to know the number of rows",
            )
        })?;
        read_binary(path, data, nch, rows, &fmt)?
    };
    let nu = rows.len() / nch;
    if nu < 2 {
        return Err(RoadError::file(
            path,
            format!("{nu} cross sections, need at least 2"),
        ));
    }
    if let Some(expected) = expected_rows {
        if nu != expected {
            return Err(RoadError::file(
                path,
                format!("{nu} data rows, but START_U/END_U/INCREMENT give {expected} (format `{code}` line {format_line})"),
            ));
        }
    }
    let column = |k: usize| -> Vec<f64> { (0..nu).map(|i| rows[i * nch + k]).collect() };
    let find = |want: Channel| channels.iter().position(|(c, _)| *c == want);

    let nv = columns.len();
    let mut z = Vec::with_capacity(nu * nv);
    for i in 0..nu {
        for &(_, k) in &columns {
            z.push(rows[i * nch + k]);
        }
    }
    let nan_cells = fill_nans(path, &mut z, nu, nv, nan_fill)?;
    let mut phi = find(Channel::Phi).map(column);
    if let (Some(phi), Some(start)) = (phi.as_mut(), header.start_phi) {
        phi[0] = start;
    }
    if let Some(phi) = &phi {
        if let Some(k) = phi.iter().position(|p| !p.is_finite()) {
            return Err(RoadError::file(
                path,
                format!("reference line phi is not a number in row {}", k + 1),
            ));
        }
    }
    let clean = |c: Option<Vec<f64>>, what: &str| -> Result<Option<Vec<f64>>, RoadError> {
        match c {
            Some(c) => match c.iter().position(|p| !p.is_finite()) {
                Some(k) => Err(RoadError::file(
                    path,
                    format!("reference line {what} is not a number in row {}", k + 1),
                )),
                None => Ok(Some(c)),
            },
            None => Ok(None),
        }
    };
    let bank = clean(find(Channel::Bank).map(column), "banking")?;
    let slope = clean(find(Channel::Slope).map(column), "slope")?;
    let x = clean(find(Channel::X).map(column), "x")?;
    let y = clean(find(Channel::Y).map(column), "y")?;
    if x.is_some() != y.is_some() {
        return Err(RoadError::file(
            path,
            "reference line x and y channels must be given together",
        ));
    }
    Ok(CrgFile {
        path: path.to_path_buf(),
        format: code,
        u_start,
        u_increment: u_inc,
        nu,
        v: columns.iter().map(|c| c.0).collect(),
        z,
        nan_cells,
        phi,
        bank,
        slope,
        x,
        y,
        header,
        restored_carriage_returns: restored,
    })
}

fn parse_road_key(
    path: &Path,
    line: usize,
    content: &str,
    header: &mut CrgHeader,
) -> Result<(), RoadError> {
    let Some((key, value)) = content.split_once('=') else {
        return Err(RoadError::parse(
            path,
            line,
            1,
            format!("expected KEY = value, found `{}`", content.trim()),
        ));
    };
    let key = key.trim().to_ascii_lowercase();
    let column = content.find('=').map_or(1, |k| k + 2);
    let number = || -> Result<f64, RoadError> {
        let text = value.trim();
        text.parse::<f64>().map_err(|_| {
            RoadError::parse(
                path,
                line,
                column,
                format!(
                    "{}: expected a number, found `{text}`",
                    key.to_ascii_uppercase()
                ),
            )
        })
    };
    let slot = match key.as_str() {
        "reference_line_start_u" => &mut header.start_u,
        "reference_line_end_u" => &mut header.end_u,
        "reference_line_increment" => &mut header.increment,
        "long_section_v_right" => &mut header.v_right,
        "long_section_v_left" => &mut header.v_left,
        "long_section_v_increment" => &mut header.v_increment,
        "reference_line_start_x" => &mut header.start_x,
        "reference_line_start_y" => &mut header.start_y,
        "reference_line_start_phi" => &mut header.start_phi,
        "reference_line_end_x" => &mut header.end_x,
        "reference_line_end_y" => &mut header.end_y,
        "reference_line_end_phi" => &mut header.end_phi,
        "reference_line_start_z" => &mut header.start_z,
        "reference_line_end_z" => &mut header.end_z,
        "reference_line_start_s" => &mut header.start_slope,
        "reference_line_end_s" => &mut header.end_slope,
        "reference_line_start_b" => &mut header.start_bank,
        "reference_line_end_b" => &mut header.end_bank,
        k if k.starts_with("reference_line_offset") => {
            return Err(RoadError::parse(
                path,
                line,
                1,
                format!("{} is not supported", k.to_ascii_uppercase()),
            ));
        }
        // Geographic position (lon/lat/alt) and other keys do not change the surface.
        _ => {
            number()?;
            return Ok(());
        }
    };
    *slot = Some(number()?);
    Ok(())
}

fn parse_channel(path: &Path, line: usize, text: &str) -> Result<Channel, RoadError> {
    let (name, unit) = text.split_once(',').unwrap_or((text, ""));
    let name = name.trim().to_ascii_lowercase();
    let unit = unit
        .split(',')
        .next()
        .unwrap_or("")
        .trim()
        .to_ascii_lowercase();
    let want_unit = |want: &str, c: Channel| -> Result<Channel, RoadError> {
        if unit != want {
            return Err(RoadError::parse(
                path,
                line,
                1,
                format!("channel `{name}` must be in {want}, found `{unit}`"),
            ));
        }
        Ok(c)
    };
    if let Some(rest) = name.strip_prefix("long section") {
        let rest = rest.trim();
        let channel = if let Some(at) = rest.strip_prefix("at v") {
            let v = at.trim().trim_start_matches('=').trim();
            Channel::SectionAt(v.parse::<f64>().map_err(|_| {
                RoadError::parse(path, line, 1, format!("bad long section position `{v}`"))
            })?)
        } else {
            Channel::SectionNumber(rest.parse::<usize>().map_err(|_| {
                RoadError::parse(path, line, 1, format!("bad long section number `{rest}`"))
            })?)
        };
        return want_unit("m", channel);
    }
    if let Some(rest) = name.strip_prefix("reference line") {
        return match rest.trim() {
            "phi" => want_unit("rad", Channel::Phi),
            "banking" | "bank" => want_unit("m/m", Channel::Bank),
            "slope" => want_unit("m/m", Channel::Slope),
            "x" => want_unit("m", Channel::X),
            "y" => want_unit("m", Channel::Y),
            "u" => want_unit("m", Channel::U),
            other => Err(RoadError::parse(
                path,
                line,
                1,
                format!("reference line channel `{other}` is not supported"),
            )),
        };
    }
    Err(RoadError::parse(
        path,
        line,
        1,
        format!("unknown data channel `{name}`"),
    ))
}

/// ASCII data: fixed-width fields in 80-character records.
fn read_ascii(
    path: &Path,
    data: &[u8],
    separator_line: usize,
    nch: usize,
    fmt: &Format,
    expected_rows: Option<usize>,
) -> Result<Vec<f64>, RoadError> {
    let width = if fmt.double { 20 } else { 10 };
    let mut values = Vec::new();
    let mut row_fill = 0usize;
    for (k, raw) in data.split(|&b| b == b'\n').enumerate() {
        let line_no = separator_line + 1 + k;
        let line: String = raw.iter().map(|&b| b as char).collect();
        let line = line.trim_end_matches('\r');
        if line.trim().is_empty() {
            continue;
        }
        if expected_rows.is_some_and(|n| values.len() >= n.saturating_mul(nch)) && row_fill == 0 {
            // Kernel padding after the last row.
            break;
        }
        let chars: Vec<char> = line.chars().collect();
        for (f, field) in chars.chunks(width).enumerate() {
            let text: String = field.iter().collect();
            let text = text.trim();
            if text.is_empty() {
                continue;
            }
            let value = if text.starts_with('*') {
                if text == "**unused**" {
                    0.0
                } else {
                    f64::NAN
                }
            } else {
                text.parse::<f64>().map_err(|_| {
                    RoadError::parse(
                        path,
                        line_no,
                        1 + f * width,
                        format!("expected a number, found `{text}`"),
                    )
                })?
            };
            values.push(value);
            row_fill += 1;
            if row_fill == nch {
                row_fill = 0;
                if fmt.long && f + 1 < chars.len().div_ceil(width) {
                    let rest: String = chars[(f + 1) * width..].iter().collect();
                    if !rest.trim().is_empty() {
                        return Err(RoadError::parse(
                            path,
                            line_no,
                            1 + (f + 1) * width,
                            format!("more values than the {nch} channels defined"),
                        ));
                    }
                    break;
                }
            }
        }
        if fmt.long && row_fill > 0 && !row_fill.is_multiple_of(80 / width) {
            return Err(RoadError::parse(
                path,
                line_no,
                1,
                format!("row ends after {row_fill} of {nch} values"),
            ));
        }
    }
    if row_fill != 0 && fmt.long {
        return Err(RoadError::file(
            path,
            format!("the last data row has {row_fill} of {nch} values"),
        ));
    }
    values.truncate(values.len() - values.len() % nch);
    Ok(values)
}

/// Binary data (big-endian), with the repair of a lost-CR conversion described in the module
/// documentation.
fn read_binary(
    path: &Path,
    data: &[u8],
    nch: usize,
    rows: usize,
    fmt: &Format,
) -> Result<(Vec<f64>, Vec<usize>), RoadError> {
    let size = if fmt.double { 8 } else { 4 };
    let mut row_bytes = nch * size;
    if fmt.long {
        row_bytes = row_bytes.div_ceil(80) * 80;
    }
    let needed = rows
        .checked_mul(row_bytes)
        .filter(|&n| n <= data.len().saturating_mul(2))
        .ok_or_else(|| RoadError::file(path, format!("the header's u range asks for {rows} rows, far more than the data section holds")))?;
    let padded = needed.div_ceil(80) * 80;
    // A line end after the last record is not data.
    let mut body = data;
    if !body.len().is_multiple_of(80) && body.len() != needed {
        if body.ends_with(b"\r\n") {
            body = &body[..body.len() - 2];
        } else if body.ends_with(b"\n") {
            body = &body[..body.len() - 1];
        }
    }
    let decode = |bytes: &[u8]| -> Vec<f64> {
        let mut out = Vec::with_capacity(rows * nch);
        for r in 0..rows {
            let row = &bytes[r * row_bytes..];
            for c in 0..nch {
                let b = &row[c * size..c * size + size];
                out.push(if fmt.double {
                    f64::from_be_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]])
                } else {
                    f32::from_be_bytes([b[0], b[1], b[2], b[3]]) as f64
                });
            }
        }
        out
    };
    if body.len() >= needed && (body.len() == needed || body.len().is_multiple_of(80)) {
        return Ok((decode(body), Vec::new()));
    }
    let missing = padded.saturating_sub(body.len());
    let has_crlf = body.windows(2).any(|w| w == b"\r\n");
    if missing == 0 || has_crlf || missing > rows {
        return Err(RoadError::file(
            path,
            format!(
                "binary data section has {} bytes, expected {needed} ({padded} in whole records)",
                body.len()
            ),
        ));
    }
    let (repaired, at) = restore_carriage_returns(body, missing, rows, row_bytes, nch, size)
        .ok_or_else(|| {
            RoadError::file(
                path,
                format!(
                "binary data section is {missing} bytes short of whole records and its values turn \
                 implausible: a CR-LF → LF text conversion has damaged it beyond repair; use an \
                 unconverted copy of the file"
            ),
            )
        })?;
    Ok((decode(&repaired), at))
}

/// A decoded value a road file can hold: NaN, zero, or a size between 10⁻⁹ and 10⁵ (metres
/// or radians); values shifted by a lost byte fall outside with high probability.
#[inline]
fn plausible(bytes: &[u8], size: usize) -> bool {
    let v = if size == 8 {
        f64::from_be_bytes([
            bytes[0], bytes[1], bytes[2], bytes[3], bytes[4], bytes[5], bytes[6], bytes[7],
        ])
    } else {
        f32::from_be_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]) as f64
    };
    v.is_nan() || v == 0.0 || (v.abs() < 1.0e5 && v.abs() > 1.0e-9)
}

/// Re-inserts up to `missing` 0x0D bytes, each before a 0x0A, so that every value of the
/// data is plausible: a depth-first search over the 0x0A bytes shortly before the first
/// implausible value, accepting an insertion when the values from it up to the next 0x0A
/// (where the next loss may be) are plausible, backtracking otherwise. `None` if no choice
/// makes the whole data plausible.
fn restore_carriage_returns(
    body: &[u8],
    missing: usize,
    rows: usize,
    row_bytes: usize,
    nch: usize,
    size: usize,
) -> Option<(Vec<u8>, Vec<usize>)> {
    struct Search {
        total: usize,
        rows: usize,
        row_bytes: usize,
        nch: usize,
        size: usize,
        missing: usize,
        budget: usize,
    }
    impl Search {
        fn pos(&self, q: usize) -> usize {
            (q / self.nch) * self.row_bytes + (q % self.nch) * self.size
        }
        /// Index of the value whose bytes hold (or, in row padding, follow) byte `p`.
        fn value_at(&self, p: usize) -> usize {
            let (r, c) = (p / self.row_bytes, (p % self.row_bytes) / self.size);
            if c >= self.nch {
                (r + 1) * self.nch
            } else {
                r * self.nch + c
            }
        }
        fn value_ok(&self, buf: &[u8], q: usize) -> bool {
            let p = self.pos(q);
            plausible(&buf[p..p + self.size], self.size)
        }
        /// The first implausible value from `from` on that lies within `buf`.
        fn first_bad(&self, buf: &[u8], from: usize) -> Option<usize> {
            (from..self.total)
                .take_while(|&q| self.pos(q) + self.size <= buf.len())
                .find(|&q| !self.value_ok(buf, q))
        }
        fn run(&mut self, buf: &mut Vec<u8>, at: &mut Vec<usize>, from: usize) -> bool {
            let q = match self.first_bad(buf, from) {
                Some(q) => q,
                None if buf.len() >= self.rows * self.row_bytes => return true,
                // All complete values are plausible but bytes are still missing: the loss
                // is in the incomplete tail.
                None => (from..self.total)
                    .find(|&q| self.pos(q) + self.size > buf.len())
                    .unwrap_or(self.total - 1),
            };
            if at.len() == self.missing || self.budget == 0 {
                return false;
            }
            self.budget -= 1;
            let lo = self.pos(q.saturating_sub(2 * self.nch));
            let hi = (self.pos(q) + self.size).min(buf.len());
            for p in lo..hi {
                if buf[p] != b'\n' || at.last().is_some_and(|&l| p <= l + 1) {
                    continue;
                }
                buf.insert(p, b'\r');
                let start = self.value_at(p);
                let end = buf[p + 2..]
                    .iter()
                    .position(|&b| b == b'\n')
                    .map_or(buf.len(), |k| p + 2 + k);
                let stretch_ok = (start..self.total)
                    .take_while(|&k| self.pos(k) + self.size <= end)
                    .all(|k| self.value_ok(buf, k));
                if stretch_ok {
                    at.push(p);
                    if self.run(buf, at, start) {
                        return true;
                    }
                    at.pop();
                }
                buf.remove(p);
            }
            false
        }
    }
    let mut search = Search {
        total: rows * nch,
        rows,
        row_bytes,
        nch,
        size,
        missing,
        budget: 100_000,
    };
    let mut fixed = body.to_vec();
    let mut at = Vec::new();
    search.run(&mut fixed, &mut at, 0).then_some((fixed, at))
}

/// Fills NaN cells per cross section ([`CrgNanFill`]); returns the cells that were NaN.
fn fill_nans(
    path: &Path,
    z: &mut [f64],
    nu: usize,
    nv: usize,
    fill: CrgNanFill,
) -> Result<Vec<(usize, usize)>, RoadError> {
    let mut cells = Vec::new();
    for i in 0..nu {
        let row = &mut z[i * nv..(i + 1) * nv];
        for (j, v) in row.iter().enumerate() {
            if v.is_nan() {
                cells.push((i, j));
            }
        }
        match fill {
            CrgNanFill::Value(value) => {
                for v in row.iter_mut().filter(|v| v.is_nan()) {
                    *v = value;
                }
            }
            CrgNanFill::KeepLast => {
                let Some(first_valid) = row.iter().position(|v| !v.is_nan()) else {
                    return Err(RoadError::file(
                        path,
                        format!("cross section {} has no valid elevation", i + 1),
                    ));
                };
                // Right to left: take the right neighbour's value; then the right border.
                for j in 1..nv {
                    if row[j].is_nan() {
                        row[j] = row[j - 1];
                    }
                }
                let v0 = row[first_valid];
                for v in row.iter_mut().take(first_valid) {
                    *v = v0;
                }
            }
        }
    }
    Ok(cells)
}
