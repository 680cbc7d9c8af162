//! Hostile input: random and mutated case files, `--set` arguments and
//! `[[initial]]` CSV files. Each must give Ok or an Err with a message that
//! names where it comes from; never a panic, never a hang (each case runs
//! in a forked child under a timeout, which also catches a stack overflow).

use proptest::prelude::*;
use sphdem::case::{self, Override};
use std::path::PathBuf;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 1000,
        timeout: 60_000,
        ..ProptestConfig::default()
    }
}

/// Fragments that stress a TOML parser, the serde layer and the validation.
#[rustfmt::skip]
const TOKENS: &[&str] = &[
    "\"", "'", "'''", "\"\"\"", "[", "]", "[[", "]]", "{", "}", "=", ",", ".", "#", "\n",
    "\r\n", "\t", "\\", "\\u", "-", "+", "_", "0", "-0", "1", "-1", "0x", "0b2", "1e999",
    "-1e999", "nan", "inf", "-inf", "1.", ".5", "99999999999999999999", "true", "True",
    "1979-05-27T07:32:00Z", "\u{0}", "\u{1b}[2J", "\u{feff}", "é", "💧", "\u{202e}", "a.b.c",
    "phase", "[[phase]]", "[output]", "[simulation]", "name = \"boundary\"",
    "format = [\"vtu\"]", "phases = []", "fields = [\"x\"]", "file = \"/nonexistent.csv\"",
    "[[initial]]", "end_time = 0", "spacing = 1e-300", "h = -1",
];

#[derive(Debug, Clone)]
enum Edit {
    Insert(prop::sample::Index, &'static str),
    Delete(prop::sample::Index, usize),
    /// A copy of one line inserted before another.
    DuplicateLine(prop::sample::Index, prop::sample::Index),
    Truncate(prop::sample::Index),
    Junk(prop::sample::Index, String),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<prop::sample::Index>(), prop::sample::select(TOKENS))
            .prop_map(|(i, t)| Edit::Insert(i, t)),
        (any::<prop::sample::Index>(), 1usize..40).prop_map(|(i, n)| Edit::Delete(i, n)),
        (any::<prop::sample::Index>(), any::<prop::sample::Index>())
            .prop_map(|(a, b)| Edit::DuplicateLine(a, b)),
        any::<prop::sample::Index>().prop_map(Edit::Truncate),
        (any::<prop::sample::Index>(), ".{1,8}").prop_map(|(i, s)| Edit::Junk(i, s)),
    ]
}

/// Applies the edits at character positions (text stays valid UTF-8).
fn mutate(text: &str, edits: &[Edit]) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for e in edits {
        let at = |i: &prop::sample::Index, len: usize| i.index(len + 1);
        match e {
            Edit::Insert(i, t) => {
                let k = at(i, chars.len());
                chars.splice(k..k, t.chars());
            }
            Edit::Delete(i, n) => {
                let k = at(i, chars.len());
                chars.drain(k..(k + n).min(chars.len()));
            }
            Edit::DuplicateLine(a, b) => {
                let s: String = chars.iter().collect();
                let lines: Vec<&str> = s.split_inclusive('\n').collect();
                if lines.is_empty() {
                    continue;
                }
                let (src, dst) = (a.index(lines.len()), b.index(lines.len()));
                let mut out: Vec<&str> = lines.clone();
                out.insert(dst, lines[src]);
                chars = out.concat().chars().collect();
            }
            Edit::Truncate(i) => chars.truncate(at(i, chars.len())),
            Edit::Junk(i, s) => {
                let k = at(i, chars.len());
                chars.splice(k..k, s.chars());
            }
        }
    }
    chars.into_iter().collect()
}

fn example() -> impl Strategy<Value = &'static str> {
    prop::sample::select(
        sphdem::examples::EXAMPLES
            .iter()
            .map(|e| e.2)
            .collect::<Vec<_>>(),
    )
}

/// Ok, or an error that says where and what.
fn check_parse(text: &str, sets: &[Override]) -> Result<(), TestCaseError> {
    if let Err(e) = case::parse("case.toml", text, sets) {
        let shown = e.to_string();
        prop_assert!(!e.message.trim().is_empty(), "empty message: {shown}");
        prop_assert!(
            e.source == "case.toml" || e.source.starts_with("--set "),
            "the source is named: {shown}"
        );
        // What the file holds reaches the terminal escaped (a --set echoes
        // the user's own argument).
        if e.source == "case.toml" {
            prop_assert!(
                !shown.chars().any(|c| c.is_control() && c != '\n'),
                "raw control characters: {shown:?}"
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn arbitrary_text_as_a_case_file(text in ".{0,400}") {
        check_parse(&text, &[])?;
    }

    #[test]
    fn mutated_examples(base in example(), edits in prop::collection::vec(edit(), 1..6)) {
        check_parse(&mutate(base, &edits), &[])?;
    }

    #[test]
    fn token_soup(tokens in prop::collection::vec(prop::sample::select(TOKENS), 0..60)) {
        check_parse(&tokens.concat(), &[])?;
    }

    #[test]
    fn set_arguments(
        segments in prop::collection::vec(prop::sample::select(&[
            "simulation", "phase", "block", "output", "boundary", "converter", "domain",
            "kernel", "lance", "0", "1", "7", "-1", "18446744073709551616", "", " ",
            "end_time", "h", "min", "format", "phases", "fields", "name", "x.y", "é",
        ][..]), 0..5),
        eq in any::<bool>(),
        value in prop_oneof![
            prop::sample::select(TOKENS).prop_map(str::to_string),
            prop::collection::vec(prop::sample::select(TOKENS), 0..12).prop_map(|t| t.concat()),
            ".{0,30}",
        ],
    ) {
        let arg = format!("{}{}{value}", segments.join("."), if eq { "=" } else { "" });
        match Override::parse(&arg) {
            Ok(o) => {
                let base = sphdem::examples::find("dam-break").unwrap();
                check_parse(base, &[o])?;
            }
            Err(e) => prop_assert!(e.to_string().contains("KEY=VALUE")),
        }
    }

    #[test]
    fn arbitrary_set_strings(arg in ".{0,60}") {
        if let Ok(o) = Override::parse(&arg) {
            check_parse(sphdem::examples::find("droplet").unwrap(), &[o])?;
        }
    }

    #[test]
    fn arbitrary_bytes_as_a_csv(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        check_csv("bytes", &bytes)?;
    }

    #[test]
    fn mutated_csv(
        rows in prop::collection::vec(prop::array::uniform7(-1e3f64..1e3), 0..8),
        edits in prop::collection::vec(edit(), 1..5),
    ) {
        let mut text = String::from("x,y,z,vx,vy,vz,density\n");
        for r in rows {
            let r: Vec<String> = r.iter().map(|v| v.to_string()).collect();
            text.push_str(&r.join(","));
            text.push('\n');
        }
        check_csv("mutated", mutate(&text, &edits).as_bytes())?;
    }

    /// A real checkpoint with its state bytes flipped, cut or padded and
    /// the header's length and checksum made to match, so the decoder
    /// itself meets the damage: Ok or a message, never a panic or a
    /// runaway allocation (issue 17, item 11).
    #[test]
    fn crc_valid_mutations_of_a_checkpoint(
        flips in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 0..6),
        cut in prop::option::of(any::<prop::sample::Index>()),
        pad in prop::collection::vec(any::<u8>(), 0..8),
    ) {
        let mut payload = checkpoint_payload().to_vec();
        for (at, byte) in flips {
            let k = at.index(payload.len());
            payload[k] ^= byte.max(1);
        }
        if let Some(at) = cut {
            payload.truncate(at.index(payload.len()));
        }
        payload.extend(pad);
        let mut bytes = CHECKPOINT.with(|c| c[..HEADER].to_vec());
        bytes[12..20].copy_from_slice(&(payload.len() as u64).to_le_bytes());
        bytes[20..24].copy_from_slice(&crc32fast::hash(&payload).to_le_bytes());
        bytes.extend(&payload);
        if let Err(m) = sphdem::run::checkpoint::decode(&bytes) {
            prop_assert!(m.starts_with("corrupt checkpoint"), "{m}");
        }
    }
}

/// The checkpoint header: magic, version, payload length, CRC-32.
const HEADER: usize = 24;

thread_local! {
    static CHECKPOINT: Vec<u8> = std::fs::read(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/checkpoint-2d21794/checkpoint.bin"),
    )
    .unwrap();
}

/// The state bytes of the fixture checkpoint.
fn checkpoint_payload() -> Vec<u8> {
    CHECKPOINT.with(|c| c[HEADER..].to_vec())
}

/// A CSV file of its own for each test (tests run in parallel threads).
fn csv_path(test: &str) -> PathBuf {
    std::env::temp_dir().join(format!("sphdem-hostile-{}-{test}.csv", std::process::id()))
}

fn check_csv(test: &str, bytes: &[u8]) -> Result<(), TestCaseError> {
    let path = csv_path(test);
    std::fs::write(&path, bytes).unwrap();
    let result = sphdem::io::read_particle_csv(&path);
    std::fs::remove_file(&path).unwrap();
    if let Err(m) = result {
        let at = format!("{}:", path.display());
        prop_assert!(m.starts_with(&at) && m.len() > at.len() + 2, "{m}");
    }
    Ok(())
}

/// Named kinds of bad input and (a part of) the message each gets; run
/// with --nocapture to print the whole table.
#[test]
fn named_bad_inputs_get_messages() {
    let base = sphdem::examples::find("dam-break").unwrap();
    let with = |from: &str, to: &str| {
        assert!(base.contains(from), "{from}");
        base.replacen(from, to, 1)
    };
    let deep =
        |open: &str, close: &str| format!("x = {}{}\n", open.repeat(50_000), close.repeat(50_000));
    let configs: Vec<(&str, String, &str)> = vec![
        (
            "empty file",
            String::new(),
            "case.toml: missing field `simulation`",
        ),
        (
            "NUL and control bytes",
            "\u{0}\u{1}\u{7f}".into(),
            "case.toml:1: key `\\u{0}\\u{1}\\u{7f}`",
        ),
        (
            "unterminated string",
            with("end_time = 0.2 ", "end_time = \"0.2 "),
            "case.toml:6: key `simulation.end_time`: invalid basic string",
        ),
        (
            "duplicate key",
            with("cfl = 0.2", "cfl = 0.2\ncfl = 0.3"),
            "case.toml:9: key `simulation.cfl`: duplicate key",
        ),
        (
            "duplicate table",
            format!("{base}\n[kernel]\nh = 0.01\n"),
            "key `kernel`: duplicate key",
        ),
        (
            "integer overflow",
            with(
                "open_top = true",
                "open_top = true\nlayers = 99999999999999999999",
            ),
            "key `boundary.layers`: invalid type: integer",
        ),
        (
            "negative unsigned",
            with("open_top = true", "open_top = true\nlayers = -1"),
            "key `boundary.layers`: invalid value: integer `-1`, expected u32",
        ),
        (
            "nan",
            with("h = 0.00714375", "h = nan"),
            "key `kernel.h`: must be a positive length, got NaN",
        ),
        (
            "inf",
            with("end_time = 0.2 ", "end_time = inf "),
            "key `simulation.end_time`: must be a positive number of seconds, got inf",
        ),
        (
            "settling past the end",
            format!("{base}\n[settling]\nuntil = 0.3\ndamping_time = 0.05\n"),
            "key `settling.until`: ends after simulation.end_time (0.2 s), got 0.3",
        ),
        (
            "missing table",
            with("[kernel]\nh = 0.00714375", ""),
            "case.toml: missing field `kernel`",
        ),
        ("byte-order mark", format!("\u{feff}{base}"), "Ok"),
        ("CRLF line ends", base.replace('\n', "\r\n"), "Ok"),
        (
            "right-to-left override in a key",
            with("cfl = 0.2", "c\u{202e}fl = 0.2"),
            "key `simulation.c\\u{202e}fl`: invalid unquoted key",
        ),
        (
            "table redefined as a value",
            format!("phase = 1\n{base}"),
            "key `phase`: duplicate key",
        ),
        (
            "deeply nested arrays",
            deep("[", "]"),
            "cannot recurse further",
        ),
        (
            "deeply nested inline tables",
            deep("{a=", "}"),
            "cannot recurse further",
        ),
        (
            "reserved phase name",
            with("name = \"water\"", "name = \"boundary\""),
            "key `phase.0.name`: `boundary` is not a usable phase name",
        ),
        (
            "terminal escape in a value",
            with("kind = \"liquid\"", "kind = \"\\u001b[2J\""),
            "unknown variant `\\u{1b}[2J`",
        ),
        (
            "unknown output format",
            with("format = [\"vtu\", \"csv\"]", "format = [\"vtu\", \"pdf\"]"),
            "key `output.format`: unknown variant `pdf`",
        ),
    ];
    for (kind, text, want) in &configs {
        let got = match case::parse("case.toml", text, &[]) {
            Ok(_) => "Ok".to_string(),
            Err(e) => e.to_string(),
        };
        println!("| case file | {kind} | {got} |");
        assert!(got.contains(want), "{kind}: `{want}` in `{got}`");
    }
    let deep_set = format!("simulation.end_time={}", "[".repeat(50_000));
    let sets: [(&str, &str); 14] = [
        ("novalue", "--set novalue: expected KEY=VALUE"),
        ("=5", "expected KEY=VALUE"),
        (
            "simulation.end_time=",
            "invalid type: string \"\", expected f64",
        ),
        (
            "phase.99999999999999999999.viscosity=1",
            "`99999999999999999999` is not an index into the array",
        ),
        ("phase.-1.name=x", "`-1` is not an index into the array"),
        (
            "phase.7.name=x",
            "index 7 is out of range (the array has 1 entries)",
        ),
        (
            "simulation.end_time.x=1",
            "the parent of this key is not a table",
        ),
        ("simulation=1", "is a table: set its keys one by one"),
        (
            "phase.0=1",
            "invalid type: integer `1`, expected struct PhaseCfg",
        ),
        (
            "output.format=vtu",
            "holds an array: give a whole one in TOML syntax",
        ),
        (".=1", "unknown field ``"),
        (
            "simulation.end_time=1\n[kernel]\nh = 5",
            "invalid type: string \"1\\n[kernel]\\nh = 5\", expected f64",
        ),
        (
            "domain.periodic=[\"w\"]",
            "unknown variant `w`, expected one of `x`, `y`, `z`",
        ),
        (&deep_set, "invalid type: string \"[[["),
    ];
    for (arg, want) in sets {
        let got = match Override::parse(arg).and_then(|o| case::parse("case.toml", base, &[o])) {
            Ok(_) => "Ok".to_string(),
            Err(e) => e.to_string(),
        };
        let short = |s: &str| s.chars().take(200).collect::<String>().replace('\n', "\\n");
        println!("| --set | `{}` | {} |", short(arg), short(&got));
        assert!(
            got.starts_with("--set ") && got.contains(want),
            "{arg}: `{want}` in `{got}`"
        );
    }
    let csvs: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "empty file",
            vec![],
            ":1: empty file, expected a header x,y,z,...",
        ),
        ("header only", b"x,y,z\n".to_vec(), "Ok (0 rows)"),
        (
            "no z column",
            b"x,y,vz\n1,2,3\n".to_vec(),
            ":1: the header must name the columns x, y and z",
        ),
        (
            "short row",
            b"x,y,z\n1,2\n".to_vec(),
            ":2: 2 fields, the header has 3",
        ),
        (
            "nan",
            b"x,y,z\nnan,0,0\n".to_vec(),
            ":2: column `x`: `nan` is not a finite number",
        ),
        (
            "overflow to inf",
            b"x,y,z\n1e400,0,0\n".to_vec(),
            ":2: column `x`: `1e400` is not a finite number",
        ),
        (
            "zero density",
            b"x,y,z,density\n0,0,0,0\n".to_vec(),
            ":2: column `density`: must be positive",
        ),
        (
            "invalid UTF-8",
            b"x,y,z\n\xff\xfe,0,0\n".to_vec(),
            ":2: not valid UTF-8",
        ),
        (
            "byte-order mark",
            b"\xef\xbb\xbfx,y,z\n1,2,3\n".to_vec(),
            "Ok (1 rows)",
        ),
        (
            "CRLF line ends",
            b"x,y,z\r\n1,2,3\r\n".to_vec(),
            "Ok (1 rows)",
        ),
        (
            "a megabyte without a newline",
            vec![b'1'; 1 << 20],
            ":1: a line longer than 65536 bytes",
        ),
        ("a directory", vec![], ":1: Is a directory"),
        ("/dev/zero", vec![], ":1: a line longer than 65536 bytes"),
    ];
    for (kind, bytes, want) in &csvs {
        let path = match *kind {
            "a directory" => std::env::temp_dir(),
            "/dev/zero" => PathBuf::from("/dev/zero"),
            _ => {
                std::fs::write(csv_path("named"), bytes).unwrap();
                csv_path("named")
            }
        };
        if !path.exists() {
            continue;
        }
        let got = match sphdem::io::read_particle_csv(&path) {
            Ok(rows) => format!("Ok ({} rows)", rows.len()),
            Err(m) => m,
        };
        if path == csv_path("named") {
            std::fs::remove_file(&path).unwrap();
        }
        println!("| CSV | {kind} | {got} |");
        assert!(got.contains(want), "{kind}: `{want}` in `{got}`");
        if !got.starts_with("Ok") {
            assert!(got.starts_with(&format!("{}:", path.display())), "{got}");
        }
    }
}
