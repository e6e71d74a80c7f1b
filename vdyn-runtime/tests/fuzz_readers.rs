//! Fuzzing the runtime's file readers (method in `fuzz_support/mod.rs`): `.tir` property
//! files, table CSV, Wavefront OBJ road meshes and OpenCRG roads. Each must, on mutated real
//! files, return a value or a typed error: no panic, no input up to 1 MB taking over 1 s, no
//! allocation that a header claims rather than the data holds. Inputs that once failed are
//! kept under `tests/fuzz_regressions/<reader>/` and replayed.

#[path = "support/fuzz.rs"]
mod fuzz_support;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use fuzz_support::{
    check_input, check_regressions, fuzz, grow, largest_allocation, thread_cpu_time, Reader,
};
use vdyn_runtime::road::config::{CrgNanFill, CrgPlacement};
use vdyn_runtime::road::crg::parse_crg;
use vdyn_runtime::road::crg_road::CrgSurface;
use vdyn_runtime::road::friction::FrictionMap;
use vdyn_runtime::road::mesh::MeshRoad;
use vdyn_runtime::table::Table;
use vdyn_runtime::tyre::params::TyreParams;

#[global_allocator]
static ALLOCATOR: fuzz_support::LargestAllocation = fuzz_support::LargestAllocation;

/// Cases per reader in CI (a few seconds each in release); `VDYN_FUZZ_CASES` for longer runs.
const CASES: u32 = 3000;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn regressions(reader: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz_regressions")
        .join(reader)
}

// ---------------------------------------------------------------- .tir

const TIR_TOKENS: &[&str] = &[
    "[SHAPE]\n",
    "{radial width}\n",
    "1.0 1.0\n",
    "[MODEL]\n",
    "FITTYP = 62\n",
    "FITTYP = 1e300\n",
    "UNLOADED_RADIUS = -1\n",
    "FNOMIN = 0\n",
    "LONGVL = 1D+400\n",
    "PROPERTY_FILE_FORMAT = 'MF_05'\n",
    "KEY = 'unterminated\n",
    "[]\n",
    "[UNITS]\nLENGTH = 'mm'\nFORCE = 'kN'\nANGLE = 'deg'\n",
    "$ comment\n",
    "A = 1 2\n",
    "\u{b5}\u{b0}\n",
];

fn tir_reader() -> Reader<'static> {
    let mut seeds = fuzz_support::seeds_in(&repo().join("data/tyres"), ".tir");
    seeds.extend(fuzz_support::seeds_in(&repo().join("models/tyres"), ".tir"));
    Reader {
        name: "tir",
        seeds,
        dictionary: TIR_TOKENS,
        read: &|bytes| {
            TyreParams::from_str(&String::from_utf8_lossy(bytes), Path::new("fuzz.tir"))
                .map(drop)
                .map_err(|e| e.to_string())
        },
    }
}

#[test]
fn fuzz_tir() {
    let reader = tir_reader();
    assert!(reader.seeds.len() >= 4);
    fuzz(&reader, CASES);
}

// ---------------------------------------------------------------- table CSV

const CSV_TOKENS: &[&str] = &[
    "# comment\n",
    "\u{feff}",
    "\"quoted,field\",1,2\n",
    "1e308,1e308,1e308\n",
    "-1e308,0,0\n",
    "nan,inf,-inf\n",
    ",,\n",
    "1,2,3,4,5,6,7,8,9,10\n",
    "x,y\n",
    "\"\n",
    "0,0\n",
];

thread_local! {
    /// Each test thread writes its input to a file of its own (the CSV reader reads a path).
    static CSV_FILE: PathBuf = std::env::temp_dir().join(format!(
        "vdyn-fuzz-{}-{:?}.csv",
        std::process::id(),
        std::thread::current().id()
    ));
}

/// Reads a table file as the model loader would: the header's columns decide the variables
/// (1 and, with 3 or more columns, also 2) and the outputs; a wrong header is read too.
fn read_table(bytes: &[u8]) -> Result<(), String> {
    CSV_FILE.with(|file| {
        std::fs::write(file, bytes).unwrap();
        let text = String::from_utf8_lossy(bytes);
        let header: Vec<String> = text
            .lines()
            .map(str::trim)
            .find(|l| !l.is_empty() && !l.starts_with('#'))
            .map(|l| {
                l.trim_start_matches('\u{feff}')
                    .split(',')
                    .map(|s| s.trim().to_string())
                    .collect()
            })
            .unwrap_or_default();
        let names: Vec<&str> = header.iter().map(String::as_str).collect();
        let mut outcome = Table::from_csv(file, &["x"], &["y"]).map(drop);
        for n_vars in 1..=2 {
            if names.len() > n_vars {
                outcome = Table::from_csv(file, &names[..n_vars], &names[n_vars..]).map(drop);
            }
        }
        outcome.map_err(|e| e.to_string())
    })
}

fn csv_reader() -> Reader<'static> {
    Reader {
        name: "table_csv",
        seeds: fuzz_support::seeds_in(&repo().join("models/tables"), ".csv"),
        dictionary: CSV_TOKENS,
        read: &read_table,
    }
}

#[test]
fn fuzz_table_csv() {
    let reader = csv_reader();
    assert!(reader.seeds.len() >= 10);
    fuzz(&reader, CASES);
}

// ---------------------------------------------------------------- OBJ meshes

const OBJ_TOKENS: &[&str] = &[
    "f 1 2 3\n",
    "f -1 -2 -3\n",
    "f 1 2 1000000000\n",
    "f 0 1 2\n",
    "f 1/1/1 2/2/2 3/3/3\n",
    "f 1 2 3 4 5 6 7 8\n",
    "v 1e308 1e308 0\n",
    "v -1e308 0 1e308\n",
    "v nan nan nan\n",
    "v 1e-300 1e-300 0\n",
    "v 1e308 0 0\nv 1e308 1 0\nv 1e308 0 1\nf -1 -2 -3\n",
    "v -1e308 0 0\nv -1e308 1 0\nv -1e308 0 1\nf -1 -2 -3\n",
    "v 1 2\n",
    "vt 0 0\n",
    "vn 0 0 1\n",
    "usemtl asphalt\n",
    "usemtl\n",
    "o other\n",
    "g group\n",
    "mtllib other.mtl\n",
    "l 1 2\n",
    "p 1\n",
    "s off\n",
];

/// A bumpy `n × n` grid road (both diagonals, two materials, relative indices in one half).
fn grid_obj(n: usize, cell: f64) -> String {
    let mut text = String::from("# fuzz seed\no road\n");
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (i as f64 * cell, j as f64 * cell);
            writeln!(
                text,
                "v {x} {y} {}",
                0.02 * (x * 0.7).sin() * (y * 1.3).cos()
            )
            .unwrap();
        }
    }
    writeln!(text, "vn 0 0 1").unwrap();
    let id = |i: usize, j: usize| j * n + i + 1;
    for j in 0..n - 1 {
        writeln!(
            text,
            "usemtl {}",
            if j % 2 == 0 { "asphalt" } else { "ice" }
        )
        .unwrap();
        for i in 0..n - 1 {
            if i % 2 == 0 {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                writeln!(text, "f {a}//1 {b}//1 {c}//1 {d}//1").unwrap();
            } else {
                let last = (n * n) as i64;
                let rel = |k: usize| k as i64 - last - 1;
                let (a, b, c) = (rel(id(i, j)), rel(id(i + 1, j)), rel(id(i, j + 1)));
                writeln!(text, "f {a} {b} {c}").unwrap();
            }
        }
    }
    text
}

fn read_obj(bytes: &[u8]) -> Result<(), String> {
    let friction = FrictionMap::new(1.0, &[]).unwrap();
    let materials = [("asphalt".to_string(), 1.0), ("ice".to_string(), 0.1)];
    MeshRoad::from_text(
        Path::new("fuzz.obj"),
        &String::from_utf8_lossy(bytes),
        friction,
        &materials,
        None,
    )
    .map(drop)
    .map_err(|e| e.to_string())
}

fn obj_reader() -> Reader<'static> {
    Reader {
        name: "obj",
        seeds: vec![
            grid_obj(6, 1.0).into_bytes(),
            grid_obj(12, 0.25).into_bytes(),
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec(),
        ],
        dictionary: OBJ_TOKENS,
        read: &read_obj,
    }
}

#[test]
fn fuzz_obj() {
    fuzz(&obj_reader(), CASES);
}

// ---------------------------------------------------------------- OpenCRG

const CRG_TOKENS: &[&str] = &[
    "$$$$\n",
    "$ROAD_CRG\n",
    "$KD_DEFINITION\n",
    "$ROAD_CRG_MODS\n",
    "$CT\n",
    "$\n",
    "#:KRBI\n",
    "#:LRFI\n",
    "#:KDFI\n",
    "#:LDBI\n",
    "D:long section 1,m\n",
    "D:long section 1000000000,m\n",
    "D:long section at v = 1e308,m\n",
    "D:long section at v = nan,m\n",
    "D:reference line phi,rad\n",
    "D:reference line x,m\n",
    "D:reference line y,m\n",
    "U:reference line u,m,0,0.01\n",
    "REFERENCE_LINE_END_U = 1e9\n",
    "REFERENCE_LINE_END_U = 1e300\n",
    "REFERENCE_LINE_INCREMENT = 1e-300\n",
    "REFERENCE_LINE_START_U = -1e308\n",
    "LONG_SECTION_V_INCREMENT = 1e-300\n",
    "LONG_SECTION_V_LEFT = 1e308\n",
    "LONG_SECTION_V_RIGHT = -1e308\n",
    "REFERENCE_LINE_START_PHI = nan\n",
    "*missing* *missing*\n",
    "**unused**\n",
    "\r\n",
];

fn read_crg(bytes: &[u8]) -> Result<(), String> {
    for nan_fill in [CrgNanFill::KeepLast, CrgNanFill::Value(0.0)] {
        let file = parse_crg(Path::new("fuzz.crg"), bytes, nan_fill).map_err(|e| e.to_string())?;
        // The surface built from the file is part of reading it (reference line, grid).
        CrgSurface::new(file, CrgPlacement::default())?;
    }
    Ok(())
}

/// data/roads/belgian_block.crg (binary `KRBI`, 1001 rows of 342 channels, 1.4 MB) cut to
/// its first 21 rows, so a case costs what the two handmade ASCII roads cost.
fn short_belgian_block() -> Vec<u8> {
    let bytes = std::fs::read(repo().join("data/roads/belgian_block.crg")).unwrap();
    let text: String = bytes.iter().map(|&b| b as char).collect();
    let data_start = text.find("$$$$").unwrap();
    let data_start = data_start + text[data_start..].find('\n').unwrap() + 1;
    let mut header = String::new();
    for line in text[..data_start].lines() {
        if line.starts_with("reference_line_end_u") {
            header.push_str("reference_line_end_u     =  7.3020000000000000e+002\n");
        } else {
            header.push_str(line);
            header.push('\n');
        }
    }
    let rows: usize = 21 * 342 * 4;
    let mut seed: Vec<u8> = header.chars().map(|c| c as u8).collect();
    seed.extend_from_slice(&bytes[data_start..data_start + rows.div_ceil(80) * 80]);
    seed
}

fn crg_reader() -> Reader<'static> {
    let mut seeds = fuzz_support::seeds_in(&repo().join("data/roads"), "handmade_straight.crg");
    seeds.extend(fuzz_support::seeds_in(
        &repo().join("data/roads"),
        "sloped.crg",
    ));
    seeds.push(short_belgian_block());
    Reader {
        name: "crg",
        seeds,
        dictionary: CRG_TOKENS,
        read: &read_crg,
    }
}

#[test]
fn fuzz_crg() {
    let reader = crg_reader();
    assert_eq!(reader.seeds.len(), 3);
    for seed in &reader.seeds {
        assert_eq!(check_input(&reader, seed), Ok(true), "every seed is a road");
    }
    fuzz(&reader, CASES);
}

// ---------------------------------------------------------------- the harness

/// The harness fails on a reader that panics on some input the mutations reach (here: a
/// table section header), and on one that hangs.
#[test]
#[should_panic(expected = "panicked: a table")]
fn harness_finds_a_panicking_reader() {
    let reader = Reader {
        name: "panics_on_tables",
        seeds: vec![b"[MODEL]\nA = 1\n".to_vec()],
        dictionary: &["{a b}\n"],
        read: &|bytes| {
            assert!(!bytes.contains(&b'{'), "a table");
            Ok(())
        },
    };
    fuzz(&reader, 500);
}

#[test]
fn harness_finds_a_hanging_reader() {
    let reader = Reader {
        name: "hangs_on_nan",
        seeds: vec![],
        dictionary: &[],
        read: &|bytes| {
            if bytes == b"NaN" {
                // A computational hang: spins past the CPU-time bound.
                let start = thread_cpu_time();
                while thread_cpu_time() - start < std::time::Duration::from_millis(1100) {
                    std::hint::black_box(0u64);
                }
            }
            Ok(())
        },
    };
    assert_eq!(check_input(&reader, b"1.5"), Ok(true));
    let err = check_input(&reader, b"NaN").unwrap_err();
    assert!(err.contains("a hang"), "{err}");
}

// ---------------------------------------------------------------- kept inputs

#[test]
fn fuzz_regressions_replay() {
    let mut replayed = 0;
    for reader in [tir_reader(), csv_reader(), obj_reader(), crg_reader()] {
        replayed += check_regressions(&reader, &regressions(reader.name));
    }
    eprintln!("{replayed} kept inputs replayed");
}

// ---------------------------------------------------------------- 1 MB inputs

/// Each reader reads a well-formed input of about 1 MB within the time bound.
#[test]
fn one_megabyte_inputs_within_the_time_bound() {
    const MB: usize = 1 << 20;
    let check = |reader: Reader, input: &[u8]| {
        let start = std::time::Instant::now();
        check_input(&reader, input).unwrap();
        eprintln!(
            "{}: {} bytes in {:.1?}",
            reader.name,
            input.len(),
            start.elapsed()
        );
    };
    let tir =
        std::fs::read_to_string(repo().join("data/tyres/MagicFormula52_Parameters.tir")).unwrap();
    // A long table section appended to a real file.
    let big_tir = grow(
        &format!("{tir}\n[EXTRA_TABLE]\n{{a b c}}\n"),
        "1.0 2.0 3.0\n",
        "",
        MB,
    );
    check(tir_reader(), &big_tir);

    let mut rows = String::from("x,y\n");
    let mut k = 0;
    while rows.len() < MB {
        writeln!(rows, "{},{}", k, (k as f64 * 0.01).sin()).unwrap();
        k += 1;
    }
    check(csv_reader(), rows.as_bytes());

    let obj = grid_obj(130, 0.1);
    assert!(obj.len() > MB / 2, "{} bytes", obj.len());
    check(obj_reader(), obj.as_bytes());

    // belgian_block.crg is a real 1.4 MB binary road.
    let crg = std::fs::read(repo().join("data/roads/belgian_block.crg")).unwrap();
    check(crg_reader(), &crg);
    // and handmade_straight.crg (ASCII `LRFI`) made 16000 rows long, about 1 MB.
    let straight =
        std::fs::read_to_string(repo().join("data/roads/handmade_straight.crg")).unwrap();
    let (head, data) = straight.split_at(straight.find("\n$$$$").unwrap() + 1);
    let (separator, data) = data.split_at(data.find('\n').unwrap() + 1);
    let rows = 16000;
    let head = head
        .replace(
            "REFERENCE_LINE_END_U     = 22.0",
            &format!("REFERENCE_LINE_END_U = {}", rows - 1),
        )
        .replace(
            "REFERENCE_LINE_END_X     = 22.0",
            &format!("REFERENCE_LINE_END_X = {}", rows - 1),
        );
    let mut long = head + separator;
    for line in data
        .lines()
        .filter(|l| !l.trim().is_empty())
        .cycle()
        .take(rows)
    {
        long.push_str(line);
        long.push('\n');
    }
    assert!(long.len() > 1_000_000, "{} bytes", long.len());
    read_crg(long.as_bytes()).unwrap();
    check(crg_reader(), long.as_bytes());
}

// ---------------------------------------------------------------- claims of a gigabyte

/// A 1 GB claim in an OpenCRG header (the u range asking for 10⁹ rows) is an error, before
/// the rows are allocated: binary (rows × record size known up front) and ASCII.
#[test]
fn crg_header_claiming_a_gigabyte_is_refused_before_allocating() {
    // 1e7 m by 0.01 m: 10⁹ rows; 1e300 m: a row count past usize (the ASCII reader's
    // `rows × channels` overflowed, a panic in a debug build: now saturating).
    let claims = ["KRBI", "KDBI", "LRFI", "KRFI"]
        .into_iter()
        .flat_map(|f| [(f, "1e7"), (f, "1e300")]);
    for (format, end_u) in claims {
        let text = format!(
            "$ROAD_CRG\nREFERENCE_LINE_START_U = 0\nREFERENCE_LINE_END_U = {end_u}\n\
             REFERENCE_LINE_INCREMENT = 0.01\nLONG_SECTION_V_RIGHT = -1\n\
             LONG_SECTION_V_INCREMENT = 1\n$\n$KD_DEFINITION\n#:{format}\n\
             D:long section 1,m\nD:long section 2,m\nD:long section 3,m\n$\n$$$$\n"
        );
        let mut bytes = text.into_bytes();
        bytes.extend(std::iter::repeat_n(b'0', 160));
        let (outcome, largest) =
            largest_allocation(|| parse_crg(Path::new("claim.crg"), &bytes, CrgNanFill::KeepLast));
        let err = outcome.expect_err(format);
        assert!(
            largest < 1 << 20,
            "{format}: {largest}-byte allocation ({err})"
        );
    }
}

/// An OBJ face naming vertex 10⁹ (a claim of a 24 GB position array) is an error, not an
/// allocation or an out-of-bounds read.
#[test]
fn obj_face_claiming_a_billion_vertices_is_refused() {
    let text = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 1000000000\n";
    let (outcome, largest) = largest_allocation(|| read_obj(text));
    assert!(outcome.is_err());
    assert!(largest < 1 << 20, "{largest}-byte allocation");
}

/// A face whose relative normal index reaches before the first normal (found by fuzzing: tobj
/// multiplied the wrapped index, an overflow panic in a debug build and a refused file in
/// release) reads: the road uses positions only. Kept input: fuzz_regressions/obj/.
#[test]
fn obj_relative_normal_index_before_the_first_normal_reads() {
    let text = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\nf 1/-7/-5 2/-7/-5 3/-7/-5\n";
    read_obj(text).unwrap();
}

/// Triangles at x = ±1e308 make the mesh's span infinite: the query grid's cell count
/// overflowed (found by a targeted input after the fuzzing campaign; a panic in a debug
/// build; it only wrapped in release). The mesh reads, as one grid cell.
#[test]
fn obj_triangles_at_opposite_ends_of_the_f64_range_read() {
    let text = b"v -1e308 0 0\nv -1e308 1 0\nv -1e308 0 1\nv 1e308 0 0\nv 1e308 1 0\nv 1e308 1 1\nf 1 2 3\nf 4 5 6\n";
    read_obj(text).unwrap();
}
