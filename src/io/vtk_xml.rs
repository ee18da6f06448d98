//! VTK XML files for ParaView (docs/guide.md, "Outputs": particle snapshots also export to
//! VTK): a particle set as an UnstructuredGrid `.vtu` with one VTK_VERTEX cell per
//! particle, so every filter that wants cells (Threshold, Glyph, Clip) works on the
//! points as they are, and a `.pvd` collection that lists such files with their times,
//! so ParaView opens a run as one time series.
//!
//! Layout of a `.vtu`: an XML header, then `<AppendedData encoding="raw">`, `_` and the
//! arrays one after another, each a little-endian UInt64 byte count followed by its
//! bytes (header_type="UInt64", byte_order="LittleEndian"); a DataArray's `offset` is
//! where its count starts, counted from the byte after `_`. Raw rather than base64
//! keeps float64 values exact and files a quarter smaller. Nothing varies but the input:
//! equal particle sets give byte-equal files.

use std::fmt::Write as _;
use std::path::Path;

/// VTK's cell type of a single point.
const VTK_VERTEX: u8 = 1;

/// The values of one point-data array, one tuple per particle in particle order.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// float64 with `components` values per particle, particle-major (VTK's layout).
    Float64 {
        /// Values per particle (1 for a scalar, 3 for a vector).
        components: usize,
        /// `components` x particles values.
        data: Vec<f64>,
    },
    /// int32, one per particle: ids a user colours or thresholds by (materials).
    Int32(Vec<i32>),
}

impl Values {
    /// Values per particle.
    fn components(&self) -> usize {
        match self {
            Values::Float64 { components, .. } => *components,
            Values::Int32(_) => 1,
        }
    }

    /// Number of values.
    fn len(&self) -> usize {
        match self {
            Values::Float64 { data, .. } => data.len(),
            Values::Int32(data) => data.len(),
        }
    }

    /// Bytes of one value.
    fn item_bytes(&self) -> usize {
        match self {
            Values::Float64 { .. } => 8,
            Values::Int32(_) => 4,
        }
    }

    /// VTK's name of the value type.
    fn vtk_type(&self) -> &'static str {
        match self {
            Values::Float64 { .. } => "Float64",
            Values::Int32(_) => "Int32",
        }
    }

    /// The values as little-endian bytes, appended to `out`.
    fn put_bytes(&self, out: &mut Vec<u8>) {
        match self {
            Values::Float64 { data, .. } => data
                .iter()
                .for_each(|v| out.extend_from_slice(&v.to_le_bytes())),
            Values::Int32(data) => data
                .iter()
                .for_each(|v| out.extend_from_slice(&v.to_le_bytes())),
        }
    }
}

/// A named point-data array. The name is a plain identifier (`pressure`), as a script
/// or a ParaView calculator refers to it; the unit goes beside it, as VTK's
/// UNITS_LABEL of the array (which ParaView shows by its colour bar) and as a row of
/// the file's `units` field data.
#[derive(Clone, Debug, PartialEq)]
pub struct PointArray {
    /// Array name: letters, digits and underscores.
    pub name: String,
    /// Its unit (UDUNITS, as in the NetCDF files); empty for a number without one.
    pub units: String,
    /// Its values.
    pub values: Values,
}

/// One particle set at one time: what a `.vtu` holds.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ParticleSet {
    /// Simulated time, s; written as the field `TimeValue`, which ParaView shows as
    /// the time of a lone file.
    pub time: f64,
    /// Positions, m, always 3 components (1D and 2D padded with zeros).
    pub points: Vec<[f64; 3]>,
    /// Point data, in the order ParaView lists them.
    pub arrays: Vec<PointArray>,
    /// Named integers written as one-value Int32 arrays of the field data, such as
    /// `material_gold` = 1: which id of an integer array means what.
    pub ids: Vec<(String, i32)>,
    /// Written as an XML comment at the top (provenance: program, stage, key); any
    /// "--" in it, which XML forbids there, becomes "- -".
    pub comment: String,
}

/// Text safe inside an XML attribute value.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// Text safe inside an XML comment (no "--", no trailing "-").
fn comment_text(s: &str) -> String {
    let mut out = s.to_string();
    while out.contains("--") {
        out = out.replace("--", "- -");
    }
    if out.ends_with('-') {
        out.push(' ');
    }
    out
}

/// The appended-data section being built: blocks of a UInt64 byte count and the bytes.
#[derive(Default)]
struct Appended(Vec<u8>);

impl Appended {
    /// Append a block of `len` bytes that `fill` writes; its offset.
    fn block(&mut self, len: usize, fill: impl FnOnce(&mut Vec<u8>)) -> usize {
        let offset = self.0.len();
        self.0.extend_from_slice(&(len as u64).to_le_bytes());
        fill(&mut self.0);
        debug_assert_eq!(self.0.len(), offset + 8 + len, "block length");
        offset
    }
}

/// The bytes of `set` as a `.vtu` file; an error if an array does not have one tuple
/// per particle.
pub fn vtu_bytes(set: &ParticleSet) -> Result<Vec<u8>, String> {
    let n = set.points.len();
    for a in &set.arrays {
        if a.name.is_empty()
            || !a
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_')
        {
            return Err(format!(
                "VTK array '{}': a name is letters, digits and underscores",
                a.name
            ));
        }
        let c = a.values.components();
        if c == 0 || a.values.len() != n * c {
            return Err(format!(
                "VTK array '{}': {} values for {n} particles of {c} components",
                a.name,
                a.values.len()
            ));
        }
    }
    let mut data = Appended::default();
    // The header up to the field data, then the piece: the ids' blocks go after every
    // other (meshio renumbers offsets as it reads and mistakes a small early block's
    // new offset for a later block's), so their lines are written once those are.
    let (mut xml, mut piece) = (String::new(), String::new());
    let line = |out: &mut String, text: String| {
        out.push_str(&text);
        out.push('\n');
    };
    line(&mut xml, r#"<?xml version="1.0"?>"#.into());
    if !set.comment.is_empty() {
        line(&mut xml, format!("<!-- {} -->", comment_text(&set.comment)));
    }
    line(
        &mut xml,
        r#"<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">"#
            .into(),
    );
    line(&mut xml, "  <UnstructuredGrid>".into());
    line(&mut xml, "    <FieldData>".into());
    let offset = data.block(8, |b| b.extend_from_slice(&set.time.to_le_bytes()));
    line(
        &mut xml,
        format!(
            r#"      <DataArray type="Float64" Name="TimeValue" NumberOfTuples="1" format="appended" offset="{offset}"/>"#
        ),
    );
    line(
        &mut piece,
        format!(r#"    <Piece NumberOfPoints="{n}" NumberOfCells="{n}">"#),
    );
    line(&mut piece, "      <PointData>".into());
    for a in &set.arrays {
        let bytes = a.values.len() * a.values.item_bytes();
        let offset = data.block(bytes, |b| a.values.put_bytes(b));
        let head = format!(
            r#"        <DataArray type="{}" Name="{}" NumberOfComponents="{}" format="appended" offset="{offset}""#,
            a.values.vtk_type(),
            a.name,
            a.values.components()
        );
        if a.units.is_empty() {
            line(&mut piece, format!("{head}/>"));
        } else {
            line(
                &mut piece,
                format!(
                    r#"{head}><InformationKey name="UNITS_LABEL" location="vtkDataArray">{}</InformationKey></DataArray>"#,
                    escape(&a.units)
                ),
            );
        }
    }
    line(&mut piece, "      </PointData>".into());
    line(&mut piece, "      <Points>".into());
    let offset = data.block(n * 24, |b| {
        for p in &set.points {
            p.iter().for_each(|v| b.extend_from_slice(&v.to_le_bytes()));
        }
    });
    line(
        &mut piece,
        format!(
            r#"        <DataArray type="Float64" Name="Points" NumberOfComponents="3" format="appended" offset="{offset}"/>"#
        ),
    );
    line(&mut piece, "      </Points>".into());
    line(&mut piece, "      <Cells>".into());
    // Cell i is the vertex of point i: connectivity 0..n, each cell ending one further.
    let ints = |b: &mut Vec<u8>, from: i64| {
        (from..from + n as i64).for_each(|k| b.extend_from_slice(&k.to_le_bytes()))
    };
    let offset = data.block(n * 8, |b| ints(b, 0));
    line(
        &mut piece,
        format!(
            r#"        <DataArray type="Int64" Name="connectivity" format="appended" offset="{offset}"/>"#
        ),
    );
    let offset = data.block(n * 8, |b| ints(b, 1));
    line(
        &mut piece,
        format!(
            r#"        <DataArray type="Int64" Name="offsets" format="appended" offset="{offset}"/>"#
        ),
    );
    let offset = data.block(n, |b| b.resize(b.len() + n, VTK_VERTEX));
    line(
        &mut piece,
        format!(
            r#"        <DataArray type="UInt8" Name="types" format="appended" offset="{offset}"/>"#
        ),
    );
    line(&mut piece, "      </Cells>".into());
    line(&mut piece, "    </Piece>".into());
    line(&mut piece, "  </UnstructuredGrid>".into());
    for (name, id) in &set.ids {
        let offset = data.block(4, |b| b.extend_from_slice(&id.to_le_bytes()));
        line(
            &mut xml,
            format!(
                r#"      <DataArray type="Int32" Name="{}" NumberOfTuples="1" format="appended" offset="{offset}"/>"#,
                escape(name)
            ),
        );
    }
    line(&mut xml, "    </FieldData>".into());
    xml.push_str(&piece);
    xml.push_str("  <AppendedData encoding=\"raw\">\n   _");
    let mut bytes = xml.into_bytes();
    bytes.extend_from_slice(&data.0);
    bytes.extend_from_slice(b"\n  </AppendedData>\n</VTKFile>\n");
    Ok(bytes)
}

/// Write `set` to `path` (replacing it) as a `.vtu` file.
pub fn write_vtu(path: &Path, set: &ParticleSet) -> Result<(), String> {
    let bytes = vtu_bytes(set).map_err(|e| format!("{}: {e}", path.display()))?;
    crate::engine::atomic::write(path, bytes)
}

/// The text of a `.pvd` collection: each (time in s, file name relative to the `.pvd`)
/// as one DataSet, in the order given. Times are written in Rust's shortest form that
/// reads back to the same f64.
pub fn pvd_text(entries: &[(f64, &str)]) -> String {
    let mut xml = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, file) in entries {
        // Writing into a String cannot fail.
        let _ = writeln!(
            xml,
            r#"    <DataSet timestep="{t:e}" group="" part="0" file="{}"/>"#,
            escape(file)
        );
    }
    xml.push_str("  </Collection>\n</VTKFile>\n");
    xml
}

/// Write a `.pvd` collection of `entries` (see [`pvd_text`]) to `path`.
pub fn write_pvd(path: &Path, entries: &[(f64, &str)]) -> Result<(), String> {
    crate::engine::atomic::write(path, pvd_text(entries))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three particles in a row, with every kind of array.
    fn tiny() -> ParticleSet {
        ParticleSet {
            time: 1.234_567_890_123e-10,
            points: vec![[0.0, 0.0, 0.0], [1e-7, -2.5e-8, 0.0], [2e-7, 0.1, 3.0]],
            arrays: vec![
                PointArray {
                    name: "density".into(),
                    units: "kg m-3".into(),
                    values: Values::Float64 {
                        components: 1,
                        data: vec![1000.0, 19320.0, 1_000.000_000_000_1],
                    },
                },
                PointArray {
                    name: "velocity".into(),
                    units: "m s-1".into(),
                    values: Values::Float64 {
                        components: 3,
                        data: vec![
                            -2000.0,
                            0.0,
                            0.0,
                            1.0,
                            2.0,
                            3.0,
                            f64::MIN_POSITIVE,
                            0.0,
                            -0.0,
                        ],
                    },
                },
                PointArray {
                    name: "material".into(),
                    units: String::new(),
                    values: Values::Int32(vec![0, 1, 0]),
                },
            ],
            ids: vec![("material_water".into(), 0), ("material_gold".into(), 1)],
            comment: "test -- set".into(),
        }
    }

    /// The value of attribute `name` in an XML tag.
    fn attr<'a>(tag: &'a str, name: &str) -> &'a str {
        let start = tag
            .find(&format!(" {name}=\""))
            .unwrap_or_else(|| panic!("no {name} in {tag}"))
            + name.len()
            + 3;
        &tag[start..start + tag[start..].find('"').unwrap()]
    }

    /// A DataArray as read back: its attributes and the bytes of its block.
    struct Parsed {
        vtk_type: String,
        name: String,
        components: usize,
        bytes: Vec<u8>,
    }

    /// Parse a `.vtu` as a reader would: NumberOfPoints and NumberOfCells, and every
    /// DataArray's block found by its offset, its byte count checked against its type
    /// and components, the blocks filling the appended section exactly.
    fn parse(file: &[u8]) -> (usize, usize, Vec<Parsed>) {
        let marker = b"<AppendedData encoding=\"raw\">";
        let at = file
            .windows(marker.len())
            .position(|w| w == marker)
            .expect("AppendedData");
        let header = std::str::from_utf8(&file[..at]).unwrap();
        let underscore = at + file[at..].iter().position(|&b| b == b'_').unwrap();
        assert!(
            file[at + marker.len()..underscore]
                .iter()
                .all(|b| b.is_ascii_whitespace())
        );
        let data = &file[underscore + 1..];
        let tail = b"\n  </AppendedData>\n</VTKFile>\n";
        assert!(data.ends_with(tail));
        let data = &data[..data.len() - tail.len()];
        let piece = &header[header.find("<Piece").unwrap()..];
        let piece = &piece[..piece.find('>').unwrap()];
        let points: usize = attr(piece, "NumberOfPoints").parse().unwrap();
        let cells: usize = attr(piece, "NumberOfCells").parse().unwrap();
        let mut arrays = vec![];
        let mut blocks = vec![];
        for tag in header.split("<DataArray").skip(1) {
            let tag = tag[..tag.find('>').unwrap()].trim_end_matches('/');
            assert_eq!(attr(tag, "format"), "appended");
            let offset: usize = attr(tag, "offset").parse().unwrap();
            let len = u64::from_le_bytes(data[offset..offset + 8].try_into().unwrap()) as usize;
            let name = attr(tag, "Name").to_string();
            let field = tag.contains("NumberOfTuples");
            let components = if field {
                assert_eq!(attr(tag, "NumberOfTuples"), "1");
                1
            } else if tag.contains("NumberOfComponents") {
                attr(tag, "NumberOfComponents").parse().unwrap()
            } else {
                1
            };
            let vtk_type = attr(tag, "type").to_string();
            let size = match vtk_type.as_str() {
                "Float64" | "Int64" => 8,
                "Int32" => 4,
                "UInt8" => 1,
                other => panic!("type {other}"),
            };
            let tuples = if field { 1 } else { points };
            assert_eq!(len, tuples * components * size, "byte count of {name}");
            arrays.push(Parsed {
                vtk_type,
                name,
                components,
                bytes: data[offset + 8..offset + 8 + len].to_vec(),
            });
            blocks.push((offset, offset + 8 + len));
        }
        blocks.sort();
        let mut end = 0;
        for (start, stop) in blocks {
            assert_eq!(start, end, "blocks follow each other");
            end = stop;
        }
        assert_eq!(end, data.len(), "the blocks fill the appended data");
        (points, cells, arrays)
    }

    fn f64s(b: &[u8]) -> Vec<f64> {
        b.chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect()
    }

    fn i64s(b: &[u8]) -> Vec<i64> {
        b.chunks_exact(8)
            .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
            .collect()
    }

    #[test]
    fn vtu_parses_back_to_the_same_values() {
        let set = tiny();
        let file = vtu_bytes(&set).unwrap();
        let (points, cells, arrays) = parse(&file);
        assert_eq!((points, cells), (3, 3));
        let names: Vec<&str> = arrays.iter().map(|a| a.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "TimeValue",
                "material_water",
                "material_gold",
                "density",
                "velocity",
                "material",
                "Points",
                "connectivity",
                "offsets",
                "types"
            ]
        );
        assert_eq!(f64s(&arrays[0].bytes), [set.time]);
        assert_eq!(arrays[1].bytes, 0i32.to_le_bytes());
        assert_eq!(arrays[2].bytes, 1i32.to_le_bytes());
        let arrays = &arrays[2..];
        for (a, want) in arrays[1..4].iter().zip(&set.arrays) {
            assert_eq!(a.vtk_type, want.values.vtk_type());
            assert_eq!(a.components, want.values.components());
            let back = match &want.values {
                Values::Float64 { components, .. } => Values::Float64 {
                    components: *components,
                    data: f64s(&a.bytes),
                },
                Values::Int32(_) => Values::Int32(
                    a.bytes
                        .chunks_exact(4)
                        .map(|c| i32::from_le_bytes(c.try_into().unwrap()))
                        .collect(),
                ),
            };
            // Bit for bit (-0.0 included): compare the bytes the values make.
            let (mut x, mut y) = (vec![], vec![]);
            back.put_bytes(&mut x);
            want.values.put_bytes(&mut y);
            assert_eq!(x, y, "{}", want.name);
            assert_eq!(back, want.values);
        }
        assert_eq!(arrays[4].components, 3);
        assert_eq!(f64s(&arrays[4].bytes), set.points.concat());
        assert_eq!(i64s(&arrays[5].bytes), [0, 1, 2]);
        assert_eq!(i64s(&arrays[6].bytes), [1, 2, 3]);
        assert_eq!(arrays[7].bytes, [VTK_VERTEX; 3]);
        let header = String::from_utf8_lossy(&file[..200]);
        assert!(header.contains("<!-- test - - set -->"), "{header}");
        let text = String::from_utf8_lossy(&file);
        assert!(
            text.contains(r#"Name="density" NumberOfComponents="1" format="appended" offset="16"><InformationKey name="UNITS_LABEL" location="vtkDataArray">kg m-3</InformationKey></DataArray>"#),
            "{text}"
        );
        let material = text
            .lines()
            .find(|l| l.contains(r#"Name="material""#))
            .unwrap();
        assert!(
            material.ends_with("/>"),
            "an array without a unit has no UNITS_LABEL: {material}"
        );
    }

    #[test]
    fn equal_sets_give_equal_bytes() {
        let a = vtu_bytes(&tiny()).unwrap();
        assert_eq!(a, vtu_bytes(&tiny()).unwrap());
        let dir = tempfile::tempdir().unwrap();
        let (p, q) = (dir.path().join("a.vtu"), dir.path().join("b.vtu"));
        write_vtu(&p, &tiny()).unwrap();
        write_vtu(&q, &tiny()).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), a);
        assert_eq!(std::fs::read(&q).unwrap(), a);
        let mut other = tiny();
        other.points[1][2] = 1e-300;
        assert_ne!(a, vtu_bytes(&other).unwrap());
    }

    #[test]
    fn empty_set_is_a_valid_file() {
        let set = ParticleSet {
            time: 0.0,
            ..ParticleSet::default()
        };
        let (points, cells, arrays) = parse(&vtu_bytes(&set).unwrap());
        assert_eq!((points, cells, arrays.len()), (0, 0, 5));
    }

    #[test]
    fn array_of_the_wrong_length_is_refused() {
        let mut set = tiny();
        set.arrays[1].values = Values::Float64 {
            components: 3,
            data: vec![0.0; 8],
        };
        let e = vtu_bytes(&set).unwrap_err();
        assert!(e.contains("velocity': 8 values for 3 particles"), "{e}");
        let mut set = tiny();
        set.arrays[0].name = "density (kg m-3)".into();
        let e = vtu_bytes(&set).unwrap_err();
        assert!(e.contains("letters, digits and underscores"), "{e}");
    }

    #[test]
    fn pvd_lists_each_file_with_a_time_that_reads_back() {
        let times = [2e-10, 0.1 + 0.2, 1.6e-9];
        let text = pvd_text(&[
            (times[0], "snapshot_000.vtu"),
            (times[1], "snapshot_001.vtu"),
            (times[2], "snapshot_002.vtu"),
        ]);
        let sets: Vec<&str> = text.lines().filter(|l| l.contains("<DataSet")).collect();
        assert_eq!(sets.len(), 3);
        for (k, (l, t)) in sets.iter().zip(times).enumerate() {
            assert_eq!(attr(l, "timestep").parse::<f64>().unwrap(), t);
            assert_eq!(attr(l, "file"), format!("snapshot_{k:03}.vtu"));
        }
        assert!(text.contains(r#"timestep="2e-10""#), "{text}");
        assert!(text.starts_with("<?xml") && text.ends_with("</VTKFile>\n"));
    }
}
