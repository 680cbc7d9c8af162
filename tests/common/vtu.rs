//! A minimal reader of the VTU and PVD files sphdem writes, independent of
//! the writer: XML header scanned as text, raw appended arrays read by their
//! offsets and UInt64 byte counts.

use std::path::Path;

pub struct Array {
    pub section: &'static str,
    pub name: String,
    pub ty: String,
    pub components: usize,
    pub bytes: Vec<u8>,
}

impl Array {
    pub fn f64s(&self) -> Vec<f64> {
        assert_eq!(self.ty, "Float64", "{}", self.name);
        self.bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect()
    }
    pub fn i64s(&self) -> Vec<i64> {
        assert_eq!(self.ty, "Int64", "{}", self.name);
        self.bytes
            .chunks_exact(8)
            .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
            .collect()
    }
    pub fn u8s(&self) -> Vec<u8> {
        assert_eq!(self.ty, "UInt8", "{}", self.name);
        self.bytes.clone()
    }
}

pub struct Vtu {
    pub n_points: usize,
    pub arrays: Vec<Array>,
}

impl Vtu {
    pub fn get(&self, name: &str) -> &Array {
        self.arrays
            .iter()
            .find(|a| a.name == name)
            .unwrap_or_else(|| panic!("no array `{name}`"))
    }
    pub fn names(&self, section: &str) -> Vec<&str> {
        self.arrays
            .iter()
            .filter(|a| a.section == section)
            .map(|a| a.name.as_str())
            .collect()
    }
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

/// The value of ` name="..."` in an XML tag.
pub fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    Some(&tag[start..start + tag[start..].find('"')?])
}

/// Every `<tag .../>` element of `text`.
pub fn elements<'a>(text: &'a str, tag: &str) -> Vec<&'a str> {
    let open = format!("<{tag} ");
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find(&open) {
        let end = i + rest[i..].find("/>").unwrap();
        out.push(&rest[i..end]);
        rest = &rest[end..];
    }
    out
}

pub fn read_vtu(path: &Path) -> Vtu {
    let bytes = std::fs::read(path).unwrap();
    let marker = b"<AppendedData encoding=\"raw\">";
    let at = find(&bytes, marker).expect("an AppendedData element");
    let header = std::str::from_utf8(&bytes[..at]).unwrap();
    assert!(header.starts_with("<?xml version=\"1.0\"?>\n<VTKFile "));
    let file = header.find("<VTKFile ").map(|i| &header[i..]).unwrap();
    let file = &file[..file.find('>').unwrap()];
    assert_eq!(attr(file, "type"), Some("UnstructuredGrid"));
    assert_eq!(attr(file, "byte_order"), Some("LittleEndian"));
    assert_eq!(attr(file, "header_type"), Some("UInt64"));
    let piece = &header[header.find("<Piece ").unwrap()..];
    let piece = &piece[..piece.find('>').unwrap()];
    let n_points: usize = attr(piece, "NumberOfPoints").unwrap().parse().unwrap();
    let n_cells: usize = attr(piece, "NumberOfCells").unwrap().parse().unwrap();
    assert_eq!(n_cells, n_points, "one vertex cell per point");
    // Only whitespace between the element and the `_` that starts the data.
    let after = at + marker.len();
    let underscore = after + bytes[after..].iter().position(|&b| b == b'_').unwrap();
    assert!(bytes[after..underscore].iter().all(u8::is_ascii_whitespace));
    let base = underscore + 1;
    // The section whose opening tag comes last before the array.
    let section_of = |pos: usize| {
        ["PointData", "Points", "Cells"]
            .into_iter()
            .filter_map(|s| Some((header[..pos].rfind(&format!("<{s}>"))?, s)))
            .max()
            .expect("a DataArray inside a section")
            .1
    };
    let mut arrays = Vec::new();
    let mut spans = Vec::new();
    let mut rest = 0;
    for tag in elements(header, "DataArray") {
        let pos = rest + header[rest..].find(tag).unwrap();
        rest = pos + tag.len();
        assert_eq!(attr(tag, "format"), Some("appended"));
        let offset: usize = attr(tag, "offset").unwrap().parse().unwrap();
        let start = base + offset;
        let len = u64::from_le_bytes(bytes[start..start + 8].try_into().unwrap()) as usize;
        spans.push((offset, 8 + len));
        let ty = attr(tag, "type").unwrap().to_string();
        let components: usize = attr(tag, "NumberOfComponents").map_or(1, |c| c.parse().unwrap());
        let width = match ty.as_str() {
            "Float64" | "Int64" => 8,
            "UInt8" => 1,
            t => panic!("unexpected type {t}"),
        };
        let name = attr(tag, "Name").unwrap().to_string();
        assert_eq!(len, n_points * components * width, "{name}: byte count");
        arrays.push(Array {
            section: section_of(pos),
            name,
            ty,
            components,
            bytes: bytes[start + 8..start + 8 + len].to_vec(),
        });
    }
    // The blocks tile the appended data exactly, and the file closes after them.
    spans.sort();
    let mut end = 0;
    for (offset, len) in spans {
        assert_eq!(offset, end, "blocks are contiguous");
        end += len;
    }
    assert_eq!(&bytes[base + end..], b"\n  </AppendedData>\n</VTKFile>\n");
    let vtu = Vtu { n_points, arrays };
    assert_eq!(vtu.names("Points"), ["Points"]);
    assert_eq!(vtu.names("Cells"), ["connectivity", "offsets", "types"]);
    let n = n_points as i64;
    assert_eq!(vtu.get("Points").components, 3);
    assert_eq!(vtu.get("connectivity").i64s(), (0..n).collect::<Vec<_>>());
    assert_eq!(vtu.get("offsets").i64s(), (1..=n).collect::<Vec<_>>());
    assert!(vtu.get("types").u8s().iter().all(|&t| t == 1), "VTK_VERTEX");
    vtu
}

/// The (timestep, file) of every DataSet of a .pvd collection.
pub fn read_pvd(path: &Path) -> Vec<(f64, String)> {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\""));
    assert!(text.trim_end().ends_with("</Collection>\n</VTKFile>"));
    elements(&text, "DataSet")
        .into_iter()
        .map(|tag| {
            (
                attr(tag, "timestep").unwrap().parse().unwrap(),
                attr(tag, "file").unwrap().to_string(),
            )
        })
        .collect()
}

/// Each particle of `v` as one record: its bytes of every point-data array
/// and of its point, in the file's order of arrays.
pub fn particle_records(v: &Vtu) -> Vec<Vec<u8>> {
    let arrays: Vec<&Array> = (v.arrays.iter()).filter(|a| a.section != "Cells").collect();
    (0..v.n_points)
        .map(|k| {
            arrays
                .iter()
                .flat_map(|a| {
                    let width = a.bytes.len() / v.n_points;
                    a.bytes[k * width..(k + 1) * width].iter().copied()
                })
                .collect()
        })
        .collect()
}

/// A parallel VTU: the (type, name, components) of its point-data arrays,
/// and its pieces' paths.
pub fn read_pvtu(path: &Path) -> (Vec<(String, String, usize)>, Vec<std::path::PathBuf>) {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\""));
    assert!(
        text.trim_end()
            .ends_with("</PUnstructuredGrid>\n</VTKFile>")
    );
    let data = &text[text.find("<PPointData>").unwrap()..text.find("</PPointData>").unwrap()];
    let arrays = (elements(data, "PDataArray").into_iter())
        .map(|tag| {
            (
                attr(tag, "type").unwrap().to_string(),
                attr(tag, "Name").unwrap().to_string(),
                attr(tag, "NumberOfComponents").map_or(1, |c| c.parse().unwrap()),
            )
        })
        .collect();
    let dir = path.parent().unwrap();
    let pieces = (elements(&text, "Piece").into_iter())
        .map(|tag| dir.join(attr(tag, "Source").unwrap()))
        .collect();
    (arrays, pieces)
}

/// Whether the pieces of the parallel VTU `pvtu` hold exactly the particles
/// of the VTU `whole`, each with the same bits, and declare its arrays.
pub fn pieces_hold(pvtu: &Path, whole: &Path) -> Result<(), String> {
    let one = read_vtu(whole);
    let (declared, pieces) = read_pvtu(pvtu);
    let arrays: Vec<(String, String, usize)> = (one.arrays.iter())
        .filter(|a| a.section == "PointData")
        .map(|a| (a.ty.clone(), a.name.clone(), a.components))
        .collect();
    if declared != arrays {
        return Err(format!("{}: declares {declared:?}", pvtu.display()));
    }
    let mut many: Vec<Vec<u8>> = Vec::new();
    for piece in &pieces {
        let v = read_vtu(piece);
        if v.names("PointData") != one.names("PointData") {
            return Err(format!("{}: other arrays", piece.display()));
        }
        many.extend(particle_records(&v));
    }
    let mut one = particle_records(&one);
    one.sort();
    many.sort();
    match one == many {
        true => Ok(()),
        false => Err(format!(
            "{}: {} particles in its pieces differ from {}'s {}",
            pvtu.display(),
            many.len(),
            whole.display(),
            one.len()
        )),
    }
}
