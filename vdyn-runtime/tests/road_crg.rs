//! OpenCRG reader and road against the ASAM sample files in data/roads.

use std::f64::consts::PI as PI_F;
use std::path::{Path, PathBuf};

use vdyn_runtime::road::analytic::{AnalyticRoad, HeightField};
use vdyn_runtime::road::config::CrgPlacement;
use vdyn_runtime::road::crg::{parse_crg, read_crg, CrgFile};
use vdyn_runtime::road::crg_road::CrgSurface;
use vdyn_runtime::road::friction::FrictionMap;
use vdyn_runtime::road::{build, CrgNanFill, Road, RoadConfig, RoadError};

#[path = "support/data.rs"]
mod data;
use data::data_path;

fn sample(name: &str) -> PathBuf {
    data_path(&format!("roads/{name}"))
}

fn surface(file: CrgFile) -> CrgSurface {
    CrgSurface::new(file, CrgPlacement::default()).unwrap()
}

/// An independent reading of the LRFI data: fixed 10-character fields, `*` fields NaN,
/// `**unused**` zero, `channels` values per row.
fn lrfi_rows(path: &Path, channels: usize) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let data = text.split_once("$$$$$$$$10").unwrap().1;
    let mut values = Vec::new();
    for line in data.lines().skip(1) {
        let chars: Vec<char> = line.chars().collect();
        for f in chars.chunks(10) {
            let s: String = f.iter().collect();
            let s = s.trim();
            if s.is_empty() {
                continue;
            }
            values.push(if s == "**unused**" {
                0.0
            } else if s.starts_with('*') {
                f64::NAN
            } else {
                s.parse().unwrap()
            });
        }
    }
    values.chunks(channels).map(|c| c.to_vec()).collect()
}

#[test]
fn straight_sample_heights_at_nodes_equal_the_file() {
    let path = sample("handmade_straight.crg");
    let file = read_crg(&path, CrgNanFill::KeepLast).unwrap();
    assert_eq!(file.format, "LRFI");
    assert_eq!(file.nu, 23);
    assert_eq!(file.v, vec![-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5]);
    assert_eq!(
        (file.u_start, file.u_increment, file.u_end()),
        (0.0, 1.0, 22.0)
    );
    assert_eq!(file.nan_cells, vec![(7, 0), (7, 6), (8, 0)]);
    let rows = lrfi_rows(&path, 7);
    assert_eq!(rows.len(), 23);
    let road = AnalyticRoad::new(
        surface(file.clone()),
        FrictionMap::new(0.9, &[]).unwrap(),
        0.01,
    )
    .unwrap();
    for (i, row) in rows.iter().enumerate() {
        for (j, &expected) in row.iter().enumerate() {
            // Fill policy: a NaN takes its right neighbour (lower v); at the right border
            // the nearest valid value to its left.
            let expected = if expected.is_nan() {
                if j == 0 {
                    *row.iter().find(|v| !v.is_nan()).unwrap()
                } else {
                    file.node(i, j - 1)
                }
            } else {
                expected
            };
            assert_eq!(file.node(i, j), expected, "node ({i}, {j})");
            // Straight reference line from (0, 0) along +x: x = u, y = v.
            let h = road.height(i as f64, file.v[j]).unwrap();
            assert!(
                (h - expected).abs() < 1e-15,
                "height at node ({i}, {j}): {h} vs {expected}"
            );
        }
    }
    assert_eq!(file.node(7, 0), 0.0111111);
    assert_eq!(file.node(7, 6), 0.0222222);
    assert_eq!(file.node(8, 0), 0.0111111);
    // Bilinear between nodes: centre of cell (u 2..3, v −0.5..0).
    let expect = 0.25 * (file.node(2, 2) + file.node(3, 2) + file.node(2, 3) + file.node(3, 3));
    assert!((road.height(2.5, -0.25).unwrap() - expect).abs() < 1e-15);
    // Off the road beyond the borders.
    assert!(road.height(-0.01, 0.0).is_none());
    assert!(road.height(22.01, 0.0).is_none());
    assert!(road.height(5.0, 1.51).is_none());
    assert_eq!(road.mu(5.0, 0.0), Some(0.9));

    // The other fill policy.
    let zero = read_crg(&path, CrgNanFill::Value(0.0)).unwrap();
    assert_eq!(
        (zero.node(7, 0), zero.node(7, 6), zero.node(8, 0)),
        (0.0, 0.0, 0.0)
    );
    assert_eq!(zero.node(7, 1), 0.0111111);
}

#[test]
fn straight_sample_normals_follow_the_height_gradient() {
    let road = build(&RoadConfig::crg(sample("handmade_straight.crg"), 1.0)).unwrap();
    let e = 1e-7;
    let mut worst: f64 = 0.0;
    for k in 0..400 {
        // Points off the grid lines (u and v cells 1 m and 0.5 m).
        let x = 0.35 + (k % 20) as f64 * 1.03 + 0.013 * (k / 20) as f64;
        let y = -1.37 + 0.0061 * (k as f64 * 7.0 % 450.0);
        let Some(s) = road.surface(x, y) else {
            continue;
        };
        let gx = (road.height(x + e, y).unwrap() - road.height(x - e, y).unwrap()) / (2.0 * e);
        let gy = (road.height(x, y + e).unwrap() - road.height(x, y - e).unwrap()) / (2.0 * e);
        let n = nalgebra::Vector3::new(-gx, -gy, 1.0).normalize();
        worst = worst.max((n - s.normal).norm());
        assert!((s.normal.norm() - 1.0).abs() < 1e-14 && s.normal.z > 0.0);
    }
    eprintln!("straight sample: worst normal error vs finite differences {worst:.2e}");
    assert!(worst < 1e-8, "normal vs finite differences: {worst}");
}

#[test]
fn curved_banked_sloped_sample_reference_line_slope_and_bank() {
    let path = sample("handmade_curved_banked_sloped.crg");
    let file = read_crg(&path, CrgNanFill::KeepLast).unwrap();
    assert_eq!(file.format, "LRFI");
    assert_eq!(file.nu, 23);
    assert_eq!(file.v, vec![-1.5, -1.25, -1.0, 0.0, 1.0, 1.25, 1.5]);
    assert_eq!(file.nan_cells.len(), 3);
    let rows = lrfi_rows(&path, 10);
    assert_eq!(rows.len(), 23);
    let phi = file.phi.clone().unwrap();
    let bank = file.bank.clone().unwrap();
    let slope = file.slope.clone().unwrap();
    for i in 1..23 {
        assert_eq!(
            (phi[i], bank[i], slope[i]),
            (rows[i][0], rows[i][1], rows[i][2])
        );
    }
    assert_eq!(phi[0], 0.0); // START_PHI; the file's first phi is **unused**
    let crg = surface(file.clone());

    // The reference line: 22 steps of 1 m at the headings phi[i] (C-API forward rule);
    // its arc length must equal END_U − START_U, its end heading END_PHI.
    let (px, py) = crg.reference_line();
    let mut length = 0.0;
    let (mut x, mut y) = (0.0, 0.0);
    for i in 1..23 {
        length += (px[i] - px[i - 1]).hypot(py[i] - py[i - 1]);
        x += phi[i].cos();
        y += phi[i].sin();
    }
    let header = &file.header;
    assert!(
        (length - (header.end_u.unwrap() - header.start_u.unwrap())).abs() < 1e-12,
        "length {length}"
    );
    assert!((px[22] - x).abs() < 1e-12 && (py[22] - y).abs() < 1e-12);
    assert_eq!(phi[22], header.end_phi.unwrap());
    assert!(y > 1.0, "the sample curves left: end y = {y}");

    // Slope integrated into the reference line's elevation, bank added as bank·v.
    let mut z_ref = [0.0; 23];
    for i in 1..23 {
        z_ref[i] = z_ref[i - 1] + slope[i];
    }
    for (computed, expected) in crg.reference_z().iter().zip(&z_ref) {
        assert!((computed - expected).abs() < 1e-15);
    }
    assert!(z_ref[22] > 1.0, "sloped: {}", z_ref[22]);
    let road = AnalyticRoad::new(crg.clone(), FrictionMap::new(1.0, &[]).unwrap(), 0.01).unwrap();
    let mut checked = 0;
    for i in 0..23usize {
        // Left normal of the node's bisector tangent.
        let (a, b) = (i.saturating_sub(1), (i + 1).min(22));
        let (tx, ty) = (px[b] - px[a], py[b] - py[a]);
        let len = tx.hypot(ty);
        let (nx, ny) = (-ty / len, tx / len);
        for (j, &v) in file.v.iter().enumerate() {
            let expected = file.node(i, j) + z_ref[i] + bank[i] * v;
            let h = road.height(px[i] + v * nx, py[i] + v * ny).unwrap();
            assert!(
                (h - expected).abs() < 1e-12,
                "node ({i}, {j}): {h} vs {expected}"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 161);
    // Gradient: bank shows as ∂z/∂v, slope as ∂z/∂u, on the reference line mid-cell.
    let (u, v) = (10.5, 0.5);
    let (z, g) = crg.evaluate_uv(u, v).unwrap();
    let s = 0.5;
    let grid = (file.node(10, 3) + file.node(11, 3) + file.node(10, 4) + file.node(11, 4)) / 4.0;
    let bank_u = bank[10] + s * (bank[11] - bank[10]);
    let zr = z_ref[10] + s * (z_ref[11] - z_ref[10]);
    assert!((z - (grid + zr + bank_u * v)).abs() < 1e-15);
    let dgrid_dv =
        ((file.node(10, 4) + file.node(11, 4)) - (file.node(10, 3) + file.node(11, 3))) / 2.0;
    assert!((g[1] - (dgrid_dv + bank_u)).abs() < 1e-15);

    // Normals against finite differences of the height on the curved road.
    let e = 1e-7;
    let mut worst: f64 = 0.0;
    let mut n = 0;
    for k in 0..300 {
        let i = 1 + k % 20;
        let v = -1.4 + 2.8 * ((k * 37 % 100) as f64 + 0.5) / 100.0;
        let (a, b) = (i, i + 1);
        let t = 0.31 + 0.37 * ((k % 3) as f64) / 2.0;
        let (x, y) = (px[a] + t * (px[b] - px[a]), py[a] + t * (py[b] - py[a]));
        let (tx, ty) = (px[b] - px[a], py[b] - py[a]);
        let len = tx.hypot(ty);
        let (x, y) = (x - v * ty / len, y + v * tx / len);
        let Some(sp) = road.surface(x, y) else {
            continue;
        };
        let (Some(xp), Some(xm), Some(yp), Some(ym)) = (
            road.height(x + e, y),
            road.height(x - e, y),
            road.height(x, y + e),
            road.height(x, y - e),
        ) else {
            continue;
        };
        let (gx, gy) = ((xp - xm) / (2.0 * e), (yp - ym) / (2.0 * e));
        let normal = nalgebra::Vector3::new(-gx, -gy, 1.0).normalize();
        worst = worst.max((normal - sp.normal).norm());
        n += 1;
    }
    eprintln!(
        "curved sample: worst normal error vs finite differences {worst:.2e} over {n} points"
    );
    assert!(n > 250, "{n} points checked");
    assert!(
        worst < 1e-7,
        "normal vs finite differences on the curved road: {worst}"
    );
}

#[test]
fn belgian_block_binary_sample() {
    let path = sample("belgian_block.crg");
    let file = read_crg(&path, CrgNanFill::KeepLast).unwrap();
    assert_eq!(file.format, "KRBI");
    assert_eq!(file.nu, 1001);
    assert_eq!(file.v.len(), 341);
    assert!((file.v[0] + 1.7).abs() < 1e-12 && (file.v[340] - 1.7).abs() < 1e-12);
    assert!((file.u_start - 730.0).abs() < 1e-12 && (file.u_end() - 740.0).abs() < 1e-9);
    // The upstream copy went through a CR-LF → LF conversion: 6 data bytes were lost and put
    // back. Without the repair the phi channel and the heights are garbage from row 93 on.
    assert_eq!(
        file.restored_carriage_returns.len(),
        6,
        "{:?}",
        file.restored_carriage_returns
    );
    let phi = file.phi.as_ref().unwrap();
    assert_eq!(phi[0], file.header.start_phi.unwrap());
    assert_eq!(
        phi[1000],
        file.header.end_phi.unwrap(),
        "last phi must be the header's END_PHI"
    );
    for w in phi.windows(2) {
        assert!((w[1] - w[0]).abs() < 2e-3, "phi jumps by {}", w[1] - w[0]);
    }
    let (lo, hi) = file
        .z
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &z| {
            (l.min(z), h.max(z))
        });
    assert!(file.z.iter().all(|z| z.is_finite()));
    assert!(
        hi - lo < 0.2 && lo > 1.5 && hi < 2.6,
        "heights {lo} .. {hi}"
    );
    for w in file.z.chunks(341) {
        for p in w.windows(2) {
            assert!((p[1] - p[0]).abs() < 0.05, "lateral step {} m", p[1] - p[0]);
        }
    }
    let crg = surface(file.clone());
    // Forward integration of phi (C-API rule) lands on the header's END_X/Y.
    let miss = crg.closure_error().unwrap();
    eprintln!("belgian_block: restored CRs at {:?}, forward phi integration misses END_X/Y by {miss:.3e} m", file.restored_carriage_returns);
    assert!(miss < 1e-9, "reference line misses END_X/Y by {miss} m");
    let (px, py) = crg.reference_line();
    assert_eq!(
        (px[0], py[0]),
        (file.header.start_x.unwrap(), file.header.start_y.unwrap())
    );
    assert_eq!(
        (px[1000], py[1000]),
        (file.header.end_x.unwrap(), file.header.end_y.unwrap())
    );
    // Heights at the reference line nodes are the centre long section.
    let road = build(&RoadConfig::crg(&path, 1.0)).unwrap();
    for i in [0, 1, 250, 500, 999, 1000] {
        let h = road.height(px[i], py[i]).unwrap();
        assert!(
            (h - file.node(i, 170)).abs() < 1e-12,
            "row {i}: {h} vs {}",
            file.node(i, 170)
        );
    }
    let s = road.surface(px[500] + 0.3, py[500] - 0.2).unwrap();
    assert!(s.normal.z > 0.9 && (s.normal.norm() - 1.0).abs() < 1e-14);
}

/// handmade_straight.crg rewritten with binary data of the given format.
fn straight_as_binary(double: bool) -> Vec<u8> {
    let path = sample("handmade_straight.crg");
    let text = std::fs::read_to_string(&path).unwrap();
    let (head, _) = text.split_once("$$$$$$$$10").unwrap();
    let code = if double { "#:KDBI" } else { "#:KRBI" };
    let head = head.replace("#:LRFI", code);
    let mut bytes = head.into_bytes();
    bytes.extend_from_slice(
        b"$$$$$$$$10$$$$$$$$20$$$$$$$$30$$$$$$$$40$$$$$$$$50$$$$$$$$60$$$$$$$$70$$$$$$$$80\n",
    );
    let mut data = Vec::new();
    for row in lrfi_rows(&path, 7) {
        for v in row {
            if double {
                data.extend_from_slice(&v.to_be_bytes());
            } else {
                data.extend_from_slice(&(v as f32).to_be_bytes());
            }
        }
    }
    while data.len() % 80 != 0 {
        let nan = if double {
            f64::NAN.to_be_bytes().to_vec()
        } else {
            f32::NAN.to_be_bytes().to_vec()
        };
        data.extend_from_slice(&nan);
    }
    bytes.extend_from_slice(&data);
    bytes
}

#[test]
fn binary_and_ascii_give_the_same_heights() {
    let ascii = read_crg(&sample("handmade_straight.crg"), CrgNanFill::KeepLast).unwrap();
    let kdbi = parse_crg(
        Path::new("straight_kdbi.crg"),
        &straight_as_binary(true),
        CrgNanFill::KeepLast,
    )
    .unwrap();
    let krbi = parse_crg(
        Path::new("straight_krbi.crg"),
        &straight_as_binary(false),
        CrgNanFill::KeepLast,
    )
    .unwrap();
    assert_eq!(kdbi.format, "KDBI");
    assert_eq!(krbi.format, "KRBI");
    assert_eq!(kdbi.z, ascii.z);
    assert_eq!(kdbi.nan_cells, ascii.nan_cells);
    assert_eq!(krbi.nan_cells, ascii.nan_cells);
    let (a, d, r) = (surface(ascii.clone()), surface(kdbi), surface(krbi));
    for k in 0..500 {
        let (x, y) = (0.044 * k as f64, -1.5 + 3.0 * ((k * 13 % 97) as f64) / 96.0);
        let ha = a.height(x, y).unwrap();
        assert_eq!(d.height(x, y).unwrap(), ha);
        // Single precision: half an ulp of the largest height (0.033 m).
        assert!((r.height(x, y).unwrap() - ha).abs() < 2e-9);
    }
}

fn expect_parse_error(result: Result<CrgFile, RoadError>, file: &str, line: usize) -> String {
    match result {
        Err(e @ RoadError::Parse { .. }) => {
            let text = e.to_string();
            assert!(text.contains(&format!("{file}:{line}:")), "{text}");
            text
        }
        other => panic!("expected a parse error at {file}:{line}, got {other:?}"),
    }
}

#[test]
fn errors_name_the_file_and_line() {
    let missing = read_crg(Path::new("/nonexistent/road.crg"), CrgNanFill::KeepLast).unwrap_err();
    assert!(matches!(missing, RoadError::Io { .. }));
    assert!(missing.to_string().contains("/nonexistent/road.crg"));
    let via_build = build(&RoadConfig::crg("/nonexistent/road.crg", 1.0))
        .err()
        .unwrap();
    assert!(via_build.to_string().contains("/nonexistent/road.crg"));

    let text = std::fs::read_to_string(sample("handmade_straight.crg")).unwrap();
    let line_of = |needle: &str| text.lines().position(|l| l.contains(needle)).unwrap() + 1;
    let p = Path::new("bad.crg");

    let bad = text.replace(
        "REFERENCE_LINE_INCREMENT = 1.0",
        "REFERENCE_LINE_INCREMENT = 1.O",
    );
    let msg = expect_parse_error(
        parse_crg(p, bad.as_bytes(), CrgNanFill::KeepLast),
        "bad.crg",
        line_of("REFERENCE_LINE_INCREMENT"),
    );
    assert!(msg.contains("REFERENCE_LINE_INCREMENT"), "{msg}");

    let bad = text.replace(" 0.0000000 0.0000000 0.0000000 0.0111111 0.0000000 0.0000000 0.0000000\n 0.0000000 0.0000000 0.0111111 0.0111111",
        " 0.0000000 0.0000000 0.0000000 0.01x1111 0.0000000 0.0000000 0.0000000\n 0.0000000 0.0000000 0.0111111 0.0111111");
    assert_ne!(bad, text);
    let line = bad.lines().position(|l| l.contains("0.01x1111")).unwrap() + 1;
    let msg = expect_parse_error(
        parse_crg(p, bad.as_bytes(), CrgNanFill::KeepLast),
        "bad.crg",
        line,
    );
    assert!(msg.contains(":31:"), "column of the 4th field: {msg}");

    let bad = text.replace("D:long section 7,m", "D:long section 7,km");
    expect_parse_error(
        parse_crg(p, bad.as_bytes(), CrgNanFill::KeepLast),
        "bad.crg",
        line_of("D:long section 7,m"),
    );

    let bad = text.replace("D:long section 7,m", "D:reference line curvature,1/m");
    expect_parse_error(
        parse_crg(p, bad.as_bytes(), CrgNanFill::KeepLast),
        "bad.crg",
        line_of("D:long section 7,m"),
    );

    // A row missing: the header's u range no longer matches.
    let cut = text.trim_end().rsplit_once('\n').unwrap().0.to_string() + "\n";
    let err = parse_crg(p, cut.as_bytes(), CrgNanFill::KeepLast)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("bad.crg") && err.contains("22 data rows"),
        "{err}"
    );

    // An absurd u range for binary data: refused.
    let mut bin = straight_as_binary(true);
    let at = bin
        .windows(24)
        .position(|w| w.starts_with(b"REFERENCE_LINE_END_U"))
        .unwrap();
    bin.splice(
        at..at + 31,
        b"REFERENCE_LINE_END_U     = 9e30".iter().copied(),
    );
    let err = parse_crg(Path::new("huge.crg"), &bin, CrgNanFill::KeepLast)
        .unwrap_err()
        .to_string();
    assert!(err.contains("huge.crg") && err.contains("rows"), "{err}");

    // No separator.
    let err = parse_crg(
        p,
        text.split_once("$$$$$$$$10").unwrap().0.as_bytes(),
        CrgNanFill::KeepLast,
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("bad.crg") && err.contains("$$$$"), "{err}");

    // Binary data cut short by more than a record: refused, not guessed.
    let mut bin = straight_as_binary(false);
    bin.truncate(bin.len() - 200);
    let err = parse_crg(Path::new("short.crg"), &bin, CrgNanFill::KeepLast)
        .unwrap_err()
        .to_string();
    assert!(err.contains("short.crg"), "{err}");
}

#[test]
fn placement_moves_the_road_rigidly() {
    let path = sample("handmade_curved_banked_sloped.crg");
    let file = read_crg(&path, CrgNanFill::KeepLast).unwrap();
    let base = surface(file.clone());
    let placement = CrgPlacement {
        dx: 100.0,
        dy: -20.0,
        dz: 1.5,
        dphi: 0.7,
    };
    let moved = CrgSurface::new(file, placement).unwrap();
    let (c, s) = (0.7f64.cos(), 0.7f64.sin());
    for k in 0..200 {
        let (x, y) = (0.5 + 0.1 * k as f64, -1.0 + 0.01 * k as f64);
        let Some((z, g)) = base.evaluate(x, y) else {
            continue;
        };
        let (wx, wy) = (100.0 + c * x - s * y, -20.0 + s * x + c * y);
        let (zm, gm) = moved.evaluate(wx, wy).unwrap();
        assert!((zm - z - 1.5).abs() < 1e-12);
        let (gx, gy) = (c * g[0] - s * g[1], s * g[0] + c * g[1]);
        assert!((gm[0] - gx).abs() < 1e-9 && (gm[1] - gy).abs() < 1e-9);
    }
}

/// handmade_straight.crg with its data rewritten as ASCII of the given format.
fn straight_as_ascii(code: &str) -> String {
    let path = sample("handmade_straight.crg");
    let text = std::fs::read_to_string(&path).unwrap();
    let (head, _) = text.split_once("$$$$$$$$10").unwrap();
    let mut out = head.replace("#:LRFI", &format!("#:{code}"));
    out += "$$$$$$$$10$$$$$$$$20$$$$$$$$30$$$$$$$$40$$$$$$$$50$$$$$$$$60$$$$$$$$70$$$$$$$$80\n";
    let (width, long) = (
        if code.contains('D') { 20 } else { 10 },
        code.starts_with('L'),
    );
    let per_line = 80 / width;
    let field = |v: f64| {
        if v.is_nan() {
            format!("{:>width$}", "*missing*")
        } else {
            format!("{v:>width$.prec$}", prec = if width == 20 { 15 } else { 7 })
        }
    };
    let mut fields_in_line = 0;
    for row in lrfi_rows(&path, 7) {
        for v in row {
            out += &field(v);
            fields_in_line += 1;
            if fields_in_line == per_line {
                out.push('\n');
                fields_in_line = 0;
            }
        }
        if long && fields_in_line > 0 {
            out.push('\n');
            fields_in_line = 0;
        }
    }
    if fields_in_line > 0 {
        out.push('\n');
    }
    out
}

#[test]
fn kernel_and_double_ascii_formats_read_like_lrfi() {
    let lrfi = read_crg(&sample("handmade_straight.crg"), CrgNanFill::KeepLast).unwrap();
    for code in ["KRFI", "LDFI", "KDFI"] {
        let text = straight_as_ascii(code);
        let file = parse_crg(Path::new("fmt.crg"), text.as_bytes(), CrgNanFill::KeepLast).unwrap();
        assert_eq!(file.format, code);
        assert_eq!(file.z, lrfi.z, "{code}");
        assert_eq!(file.nan_cells, lrfi.nan_cells, "{code}");
    }
    // Modifiers would change the road: refused with the line.
    let text = std::fs::read_to_string(sample("handmade_straight.crg")).unwrap();
    let bad = text.replace(
        "$ROAD_CRG                ",
        "$ROAD_CRG_MODS\nSCALE_Z_GRID = 2.0\n$ROAD_CRG                ",
    );
    let line = bad
        .lines()
        .position(|l| l.starts_with("SCALE_Z_GRID"))
        .unwrap()
        + 1;
    expect_parse_error(
        parse_crg(Path::new("mods.crg"), bad.as_bytes(), CrgNanFill::KeepLast),
        "mods.crg",
        line,
    );
}

/// A KRBI file of 5 long sections × `rows` cross sections whose values contain 0x0D 0x0A
/// byte pairs.
fn binary_with_crlf_pairs(rows: usize) -> (Vec<u8>, Vec<f64>) {
    let mut head = String::from("$ROAD_CRG\nREFERENCE_LINE_START_U = 0.0\n");
    head += &format!(
        "REFERENCE_LINE_END_U = {}\nREFERENCE_LINE_INCREMENT = 0.5\n",
        (rows - 1) as f64 * 0.5
    );
    head +=
        "LONG_SECTION_V_RIGHT = -1.0\nLONG_SECTION_V_LEFT = 1.0\nLONG_SECTION_V_INCREMENT = 0.5\n";
    head += "$KD_DEFINITION\n#:KRBI\nU:reference line u,m,0.0,0.5\n";
    for k in 1..=5 {
        head += &format!("D:long section {k},m\n");
    }
    head +=
        "$\n$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$\n";
    let mut values = Vec::new();
    let mut data = Vec::new();
    for i in 0..rows {
        for j in 0..5 {
            // Every 7th value holds the pair (0x3C0D0A11 ≈ 0.0086 m), others smooth heights.
            let v = if (i * 5 + j) % 7 == 3 {
                f32::from_be_bytes([0x3c, 0x0d, 0x0a, 0x11])
            } else {
                (0.01 * (i as f32 * 0.3).sin() + 0.002 * j as f32) + 0.02
            };
            values.push(v as f64);
            data.extend_from_slice(&v.to_be_bytes());
        }
    }
    while data.len() % 80 != 0 {
        data.extend_from_slice(&f32::NAN.to_be_bytes());
    }
    let mut bytes = head.into_bytes();
    bytes.extend_from_slice(&data);
    (bytes, values)
}

#[test]
fn binary_damaged_by_crlf_conversion_is_restored_or_refused() {
    let (intact, values) = binary_with_crlf_pairs(40);
    let file = parse_crg(Path::new("intact.crg"), &intact, CrgNanFill::KeepLast).unwrap();
    assert_eq!(file.z, values);
    assert!(file.restored_carriage_returns.is_empty());

    // What a CR-LF → LF text conversion does to it.
    let mut damaged = Vec::new();
    let mut k = 0;
    while k < intact.len() {
        if intact[k] == b'\r' && intact.get(k + 1) == Some(&b'\n') {
            k += 1;
            continue;
        }
        damaged.push(intact[k]);
        k += 1;
    }
    let lost = intact.len() - damaged.len();
    assert!(lost >= 10, "{lost} pairs");
    let file = parse_crg(Path::new("damaged.crg"), &damaged, CrgNanFill::KeepLast).unwrap();
    assert_eq!(file.restored_carriage_returns.len(), lost);
    assert_eq!(file.z, values, "restored data equals the original");

    // Beyond repair (bytes lost elsewhere too): refused with the file named.
    let mut worse = damaged.clone();
    let at = worse.len() - 300;
    worse.remove(at);
    let err = parse_crg(Path::new("worse.crg"), &worse, CrgNanFill::KeepLast);
    match err {
        Err(e) => assert!(e.to_string().contains("worse.crg"), "{e}"),
        Ok(f) => panic!(
            "damaged beyond repair but read: {} restored",
            f.restored_carriage_returns.len()
        ),
    }
}

/// An LDFI file: header keys, channel definitions and rows of values (20-character fields).
fn ldfi(keys: &[(&str, f64)], channels: &[&str], rows: &[Vec<f64>]) -> String {
    let mut text = String::from("$CT\nsynthetic road\n$ROAD_CRG\n");
    for (k, v) in keys {
        text += &format!("{k} = {v:e}\n");
    }
    text += "$KD_DEFINITION\n#:LDFI\n";
    for c in channels {
        text += &format!("D:{c}\n");
    }
    text += "$\n$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$\n";
    for row in rows {
        for (k, v) in row.iter().enumerate() {
            text += &format!("{v:>20.13e}");
            if k % 4 == 3 || k + 1 == row.len() {
                text.push('\n');
            }
        }
    }
    text
}

#[test]
fn u_turn_reference_line_maps_both_ways() {
    // A half circle of 30 m (heading 0 → π) with sections at v = −2 … 2: five chunks.
    let (nu, du) = (61usize, 0.5);
    let rows: Vec<Vec<f64>> = (0..nu)
        .map(|i| {
            let phi = PI_F * i as f64 / (nu - 1) as f64;
            let mut r = vec![phi];
            r.extend(
                (0..5).map(|j| 0.01 * i as f64 + 0.002 * j as f64 + 0.001 * (i as f64 * 0.7).sin()),
            );
            r
        })
        .collect();
    let keys = [
        ("REFERENCE_LINE_START_U", 0.0),
        ("REFERENCE_LINE_END_U", (nu - 1) as f64 * du),
        ("REFERENCE_LINE_INCREMENT", du),
        ("REFERENCE_LINE_START_X", 5.0),
        ("REFERENCE_LINE_START_Y", -3.0),
        ("REFERENCE_LINE_START_PHI", 0.0),
        ("LONG_SECTION_V_RIGHT", -2.0),
        ("LONG_SECTION_V_LEFT", 2.0),
        ("LONG_SECTION_V_INCREMENT", 1.0),
    ];
    let channels = [
        "reference line phi,rad",
        "long section 1,m",
        "long section 2,m",
        "long section 3,m",
        "long section 4,m",
        "long section 5,m",
    ];
    let text = ldfi(&keys, &channels, &rows);
    let file = parse_crg(
        Path::new("uturn.crg"),
        text.as_bytes(),
        CrgNanFill::KeepLast,
    )
    .unwrap();
    assert_eq!(file.format, "LDFI");
    let crg = surface(file.clone());
    let (px, py) = crg.reference_line();
    // Left normals of the node bisector tangents.
    let normal = |i: usize| {
        let (a, b) = (i.saturating_sub(1), (i + 1).min(nu - 1));
        let (tx, ty) = (px[b] - px[a], py[b] - py[a]);
        let l = tx.hypot(ty);
        (-ty / l, tx / l)
    };
    let mut rng = 0x1234_5678_u64;
    let mut next = || {
        rng = rng
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((rng >> 11) as f64) / ((1u64 << 53) as f64)
    };
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        let (u, v) = (next() * 30.0, -2.0 + 4.0 * next());
        let i = ((u / du).floor() as usize).min(nu - 2);
        let t = u / du - i as f64;
        let (na, nb) = (normal(i), normal(i + 1));
        let (nx, ny) = ((1.0 - t) * na.0 + t * nb.0, (1.0 - t) * na.1 + t * nb.1);
        let l = nx.hypot(ny);
        let x = px[i] + t * (px[i + 1] - px[i]) + v * nx / l;
        let y = py[i] + t * (py[i + 1] - py[i]) + v * ny / l;
        let (ub, vb) = crg.uv(x, y).unwrap();
        worst = worst.max((ub - u).abs()).max((vb - v).abs());
        let (z, _) = crg.evaluate(x, y).unwrap();
        assert!((z - crg.evaluate_uv(u, v).unwrap().0).abs() < 1e-9);
    }
    eprintln!("U-turn: (u, v) → (x, y) → (u, v) round trip error ≤ {worst:.1e} m");
    assert!(worst < 1e-9, "{worst}");
    // The end point: the C-API rule p[i] = p[i−1] + Δu (cos φ[i], sin φ[i]); a half circle
    // of radius 30/π, so the end lies across the start (to within the rule's O(Δu) shift).
    let (mut ex, mut ey) = (5.0, -3.0);
    for row in &rows[1..] {
        ex += du * row[0].cos();
        ey += du * row[0].sin();
    }
    assert!((px[nu - 1] - ex).abs() < 1e-12 && (py[nu - 1] - ey).abs() < 1e-12);
    let r = 30.0 / PI_F;
    assert!(
        (ey - (-3.0 + 2.0 * r)).abs() < 0.01 && (ex - 5.0).abs() < du,
        "{ex} {ey}"
    );
    // Points in the middle of the circle (beyond v = 2 on the inside) are off the road.
    assert!(crg.evaluate(5.0, -3.0 + r).is_none());
}

#[test]
fn reference_line_from_x_y_channels() {
    let (c, s) = (0.6f64.cos(), 0.6f64.sin());
    let rows: Vec<Vec<f64>> = (0..11)
        .map(|i| {
            vec![
                1.0 + i as f64 * c,
                2.0 + i as f64 * s,
                0.1 * i as f64,
                0.2 * i as f64,
            ]
        })
        .collect();
    let keys = [
        ("REFERENCE_LINE_START_U", 0.0),
        ("REFERENCE_LINE_END_U", 10.0),
        ("REFERENCE_LINE_INCREMENT", 1.0),
        ("LONG_SECTION_V_RIGHT", -1.0),
        ("LONG_SECTION_V_LEFT", 1.0),
        ("LONG_SECTION_V_INCREMENT", 2.0),
    ];
    let text = ldfi(
        &keys,
        &[
            "reference line x,m",
            "reference line y,m",
            "long section 1,m",
            "long section 2,m",
        ],
        &rows,
    );
    let crg =
        surface(parse_crg(Path::new("xy.crg"), text.as_bytes(), CrgNanFill::KeepLast).unwrap());
    // z = 0.1 u at v = −1, 0.2 u at v = +1: at u = 4, v = 0.5 → 0.4·0.25 + 0.8·0.75.
    let (x, y) = (1.0 + 4.0 * c - 0.5 * s, 2.0 + 4.0 * s + 0.5 * c);
    let (z, g) = crg.evaluate(x, y).unwrap();
    assert!((z - (0.1 + 0.6)).abs() < 1e-13, "{z}");
    // ∂z/∂u = 0.175, ∂z/∂v = 0.2 turned into x, y.
    let (gu, gv) = (0.1 * 0.25 + 0.2 * 0.75, 0.2);
    assert!((g[0] - (gu * c - gv * s)).abs() < 1e-12 && (g[1] - (gu * s + gv * c)).abs() < 1e-12);
}

/// `build_embedded` (generated code: the file's bytes compiled in) answers as `build` (the
/// file read) on a curved, banked, sloped CRG road.
#[test]
fn crg_road_from_embedded_bytes_equals_the_file() {
    let path = sample("handmade_curved_banked_sloped.crg");
    let bytes = std::fs::read(&path).unwrap();
    let config = vdyn_runtime::road::RoadConfig::crg(&path, 0.8);
    let read = vdyn_runtime::road::build(&config).unwrap();
    let embedded = vdyn_runtime::road::build_embedded(&config, &bytes).unwrap();
    let mut on_road = 0;
    for i in 0..40 {
        for j in -4..=4 {
            let (x, y) = (0.5 * f64::from(i), 0.4 * f64::from(j));
            let a = read.surface(x, y);
            assert_eq!(a, embedded.surface(x, y), "at ({x}, {y})");
            on_road += usize::from(a.is_some());
        }
    }
    assert!(on_road > 40, "{on_road} points on the road");
}
