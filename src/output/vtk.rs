//! ParaView files: VTK XML PolyData (`.vtp`) and a `.pvd` collection that groups them.
//!
//! A particle snapshot is one `.vtp` with a vertex cell per particle and every numeric
//! column of its table as point data; fissures are a `.vtp` of line cells. Data arrays
//! are written in VTK's inline `binary` encoding (base64 of a UInt64 byte count and the
//! little-endian values): exact (NaN and every bit of a double survive, which ASCII
//! does not promise: ParaView's ASCII parser refuses `nan`) and a third the size.
//! String columns are written as Int32 codes (0, 1, … in the order `codes` gives),
//! named in an XML comment at the top of the file; boolean columns as 0/1.

use super::table::{ColumnData, Table};
use anyhow::{Result, bail};
use base64::Engine;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

/// Codes for the string column `name`: the value list, in code order. Columns not
/// listed get their distinct values in order of appearance.
pub type Codes<'a> = &'a [(&'a str, &'a [&'a str])];

/// One data array of a piece: little-endian values of one VTK type.
struct Array {
    name: String,
    vtk_type: &'static str,
    components: usize,
    bytes: Vec<u8>,
}

impl Array {
    fn f64(name: &str, components: usize, values: impl IntoIterator<Item = f64>) -> Array {
        let bytes = values.into_iter().flat_map(f64::to_le_bytes).collect();
        Array { name: name.to_string(), vtk_type: "Float64", components, bytes }
    }

    fn i64(name: &str, values: impl IntoIterator<Item = i64>) -> Array {
        let bytes = values.into_iter().flat_map(i64::to_le_bytes).collect();
        Array { name: name.to_string(), vtk_type: "Int64", components: 1, bytes }
    }

    fn i32(name: &str, values: impl IntoIterator<Item = i32>) -> Array {
        let bytes = values.into_iter().flat_map(i32::to_le_bytes).collect();
        Array { name: name.to_string(), vtk_type: "Int32", components: 1, bytes }
    }

    fn xml(&self, out: &mut String) {
        let mut block = (self.bytes.len() as u64).to_le_bytes().to_vec();
        block.extend_from_slice(&self.bytes);
        let data = base64::engine::general_purpose::STANDARD.encode(block);
        let _ = writeln!(
            out,
            "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"binary\">{data}</DataArray>",
            self.vtk_type,
            escape(&self.name),
            self.components
        );
    }
}

/// The point-data arrays of `table` (all columns but `skip`), and a note naming the
/// codes of its string columns.
fn point_arrays(table: &Table, skip: &[&str], codes: Codes) -> Result<(Vec<Array>, Vec<String>)> {
    let mut arrays = Vec::new();
    let mut notes = Vec::new();
    for name in table.names() {
        if skip.contains(&name) {
            continue;
        }
        let data = table.column(name).expect("listed column");
        let array = match data {
            ColumnData::F64(v) => Array::f64(name, 1, v.iter().copied()),
            ColumnData::OptF64(v) => Array::f64(name, 1, v.iter().map(|x| x.unwrap_or(f64::NAN))),
            ColumnData::I64(v) => Array::i64(name, v.iter().copied()),
            ColumnData::OptI64(v) => Array::i64(name, v.iter().map(|x| x.unwrap_or(-1))),
            ColumnData::U64(v) => Array::i64(name, v.iter().map(|&x| x as i64)),
            ColumnData::Bool(v) => Array::i32(name, v.iter().map(|&b| b as i32)),
            ColumnData::Str(v) => string_codes(name, v.iter().map(String::as_str), codes, &mut notes)?,
            ColumnData::OptStr(v) => {
                string_codes(name, v.iter().map(|s| s.as_deref().unwrap_or("")), codes, &mut notes)?
            }
        };
        arrays.push(array);
    }
    Ok((arrays, notes))
}

fn string_codes<'a>(
    name: &str,
    values: impl Iterator<Item = &'a str> + Clone,
    codes: Codes,
    notes: &mut Vec<String>,
) -> Result<Array> {
    let list: Vec<&str> = match codes.iter().find(|(n, _)| *n == name) {
        Some((_, list)) => list.to_vec(),
        None => {
            let mut seen: Vec<&str> = Vec::new();
            for v in values.clone() {
                if !seen.contains(&v) {
                    seen.push(v);
                }
            }
            seen
        }
    };
    let mut out = Vec::new();
    for v in values {
        let Some(code) = list.iter().position(|&c| c == v) else {
            bail!("column {name}: value {v:?} has no code (codes: {list:?})")
        };
        out.push(code as i32);
    }
    let legend: Vec<String> = list.iter().enumerate().map(|(k, v)| format!("{k} = {v}")).collect();
    notes.push(format!("{name}: {}", legend.join(", ")));
    Ok(Array::i32(name, out))
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A PolyData file with `points` (x, y; z = 0), `cells` of one kind (`Verts` or
/// `Lines`: connectivity and end offsets), point and cell arrays, and text notes (XML
/// comments before the data, which every reader skips).
struct Piece<'a> {
    points: &'a [[f64; 2]],
    cell_kind: &'static str,
    connectivity: Vec<i64>,
    offsets: Vec<i64>,
    point_data: Vec<Array>,
    cell_data: Vec<Array>,
    notes: Vec<String>,
}

impl Piece<'_> {
    fn xml(&self) -> String {
        let mut s = String::from("<?xml version=\"1.0\"?>\n");
        for note in &self.notes {
            let _ = writeln!(s, "<!-- {} -->", note.replace("--", "- -"));
        }
        s += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <PolyData>\n";
        let n_cells = self.offsets.len();
        let (verts, lines) = if self.cell_kind == "Verts" { (n_cells, 0) } else { (0, n_cells) };
        let _ = writeln!(
            s,
            "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{verts}\" NumberOfLines=\"{lines}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">",
            self.points.len()
        );
        s += "      <PointData>\n";
        self.point_data.iter().for_each(|a| a.xml(&mut s));
        s += "      </PointData>\n      <CellData>\n";
        self.cell_data.iter().for_each(|a| a.xml(&mut s));
        s += "      </CellData>\n      <Points>\n";
        Array::f64("Points", 3, self.points.iter().flat_map(|p| [p[0], p[1], 0.0])).xml(&mut s);
        let _ = writeln!(s, "      </Points>\n      <{}>", self.cell_kind);
        Array::i64("connectivity", self.connectivity.iter().copied()).xml(&mut s);
        Array::i64("offsets", self.offsets.iter().copied()).xml(&mut s);
        let _ = writeln!(s, "      </{}>\n    </Piece>\n  </PolyData>\n</VTKFile>", self.cell_kind);
        s
    }
}

fn write_text(path: &Path, text: &str) -> Result<()> {
    super::write_atomic(path, |f| Ok(f.write_all(text.as_bytes())?))
}

/// Writes the rows of `table` as points at (`x`, `y`) with every other column as
/// point data.
pub fn write_points(path: &Path, table: &Table, (x, y): (&str, &str), codes: Codes) -> Result<()> {
    let coord = |name: &str| match table.column(name) {
        Some(ColumnData::F64(v)) => Ok(v.clone()),
        _ => bail!("the table has no F64 column {name}"),
    };
    let (xs, ys) = (coord(x)?, coord(y)?);
    let points: Vec<[f64; 2]> = xs.iter().zip(&ys).map(|(&a, &b)| [a, b]).collect();
    let n = points.len() as i64;
    let (point_data, notes) = point_arrays(table, &[x, y], codes)?;
    let piece = Piece {
        points: &points,
        cell_kind: "Verts",
        connectivity: (0..n).collect(),
        offsets: (1..=n).collect(),
        point_data,
        cell_data: Vec::new(),
        notes,
    };
    write_text(path, &piece.xml())
}

/// Writes segments (x0, y0, x1, y1) as line cells, with per-segment cell data.
pub fn write_segments(path: &Path, segments: &[[f64; 4]], cell_data: &[(&str, Vec<f64>)]) -> Result<()> {
    let points: Vec<[f64; 2]> = segments.iter().flat_map(|s| [[s[0], s[1]], [s[2], s[3]]]).collect();
    let n = segments.len() as i64;
    let piece = Piece {
        points: &points,
        cell_kind: "Lines",
        connectivity: (0..2 * n).collect(),
        offsets: (1..=n).map(|k| 2 * k).collect(),
        point_data: Vec::new(),
        cell_data: cell_data.iter().map(|(name, v)| Array::f64(name, 1, v.iter().copied())).collect(),
        notes: Vec::new(),
    };
    write_text(path, &piece.xml())
}

/// One dataset of a `.pvd` collection: its time (or a level's factor), part number and
/// file (relative to the `.pvd`).
pub struct DataSet<'a> {
    pub time: f64,
    pub part: usize,
    pub file: &'a str,
}

/// A `.pvd` collection: ParaView opens it as one time series of (multi-part) datasets.
pub fn write_collection(path: &Path, sets: &[DataSet]) -> Result<()> {
    let mut s =
        String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n  <Collection>\n");
    for d in sets {
        let _ = writeln!(s, "    <DataSet timestep=\"{}\" part=\"{}\" file=\"{}\"/>", d.time, d.part, escape(d.file));
    }
    s += "  </Collection>\n</VTKFile>\n";
    write_text(path, &s)
}
