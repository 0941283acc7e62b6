//! Parquet tables of named columns for data tools (pandas, polars, DuckDB, Arrow).
//!
//! Every column carries its unit in the Arrow field's metadata (key `unit`, UDUNITS-style text
//! such as `m`, `m/s`, `rad/s^2`, `1` for dimensionless) so a reader never has to parse the
//! name's suffix; the file as a whole carries one metadata key, `wakesim`, whose value is a JSON
//! object of what the file is (its kind, the scenario or campaign it came from). One key only:
//! Arrow keeps metadata in hash maps, and a single entry keeps the bytes identical on every run.
//!
//! The CSV files stay the journal every wakesim command reads (a replay, a resumed sweep);
//! these files are written beside them, on request, for analysis.

use arrow_array::{
    Array, ArrayRef, BooleanArray, Float64Array, RecordBatch, StringArray, UInt64Array,
};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;
use std::collections::HashMap;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The metadata key of a column's unit.
pub const UNIT_KEY: &str = "unit";
/// The file-level metadata key.
pub const FILE_KEY: &str = "wakesim";
/// Rows per row group of a streamed table: large enough for fast scans, small enough that a
/// long piloted session does not hold its whole time series in memory.
pub const STREAM_ROWS: usize = 16_384;

/// wakesim's unit-suffix scheme: a column or key name ends in `_` and one of these suffixes, or
/// has none and is dimensionless (or text, or a flag). Longest suffixes first, so `_radps2` is
/// not read as `_s`. Directions are spelled out (`_north`, not `_n`), so `_n` is always newtons;
/// torque is `_n_m` (not `_nm`, which pilots read as nautical miles).
pub const UNIT_SUFFIXES: [(&str, &str); 21] = [
    ("_n_m", "N.m"),
    ("_radps2", "rad/s^2"),
    ("_radps", "rad/s"),
    ("_mps2", "m/s^2"),
    ("_m2ps", "m^2/s"),
    ("_dps2", "deg/s^2"),
    ("_mps", "m/s"),
    ("_dps", "deg/s"),
    ("_rad", "rad"),
    ("_deg", "deg"),
    ("_pct", "%"),
    ("_dots", "dots"),
    ("_kt", "kt"),
    ("_ft", "ft"),
    ("_pa", "Pa"),
    ("_hz", "Hz"),
    ("_kg", "kg"),
    ("_m", "m"),
    ("_s", "s"),
    ("_g", "g0"),
    ("_n", "N"),
];

/// The unit a name's suffix gives it under [`UNIT_SUFFIXES`]; `"1"` (dimensionless) without one.
pub fn unit_of(name: &str) -> &'static str {
    UNIT_SUFFIXES
        .iter()
        .find(|(suffix, _)| name.len() > suffix.len() && name.ends_with(suffix))
        .map_or("1", |(_, unit)| unit)
}

#[derive(Debug, thiserror::Error)]
pub enum ColumnarError {
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: {source}", path.display())]
    Parquet {
        path: PathBuf,
        #[source]
        source: parquet::errors::ParquetError,
    },
    #[error("{}: {source}", path.display())]
    Arrow {
        path: PathBuf,
        #[source]
        source: arrow_schema::ArrowError,
    },
    #[error("{}: column `{column}`: {problem}", path.display())]
    Shape {
        path: PathBuf,
        column: String,
        problem: String,
    },
}

pub type Result<T> = std::result::Result<T, ColumnarError>;

/// A column's values. `None` is an empty cell: a quantity that does not apply to that row.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    F64(Vec<Option<f64>>),
    U64(Vec<Option<u64>>),
    Bool(Vec<Option<bool>>),
    Text(Vec<Option<String>>),
}

impl Values {
    pub fn len(&self) -> usize {
        match self {
            Values::F64(v) => v.len(),
            Values::U64(v) => v.len(),
            Values::Bool(v) => v.len(),
            Values::Text(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn data_type(&self) -> DataType {
        match self {
            Values::F64(_) => DataType::Float64,
            Values::U64(_) => DataType::UInt64,
            Values::Bool(_) => DataType::Boolean,
            Values::Text(_) => DataType::Utf8,
        }
    }

    fn to_array(&self) -> ArrayRef {
        match self {
            Values::F64(v) => Arc::new(Float64Array::from(v.clone())),
            Values::U64(v) => Arc::new(UInt64Array::from(v.clone())),
            Values::Bool(v) => Arc::new(BooleanArray::from(v.clone())),
            Values::Text(v) => Arc::new(StringArray::from(v.clone())),
        }
    }
}

/// One named column with its unit (`None` for text and flags).
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub unit: Option<String>,
    pub values: Values,
}

/// A table: columns of equal length and the file's metadata (a JSON object's text).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub columns: Vec<Column>,
    pub file_metadata: String,
}

impl Table {
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.values.len())
    }

    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    pub fn column_mut(&mut self, name: &str) -> Option<&mut Column> {
        self.columns.iter_mut().find(|c| c.name == name)
    }
}

fn field(name: &str, unit: Option<&str>, dt: DataType) -> Field {
    let f = Field::new(name, dt, true);
    match unit {
        Some(u) => f.with_metadata(HashMap::from([(UNIT_KEY.to_string(), u.to_string())])),
        None => f,
    }
}

fn schema(fields: Vec<Field>, file_metadata: &str) -> Arc<Schema> {
    Arc::new(Schema::new_with_metadata(
        fields,
        HashMap::from([(FILE_KEY.to_string(), file_metadata.to_string())]),
    ))
}

fn properties() -> WriterProperties {
    WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_created_by(format!("wakesim {}", env!("CARGO_PKG_VERSION")))
        .build()
}

/// The path a file is written under until it is complete: a crash never leaves a file with the
/// final name that a reader would take for a result.
fn partial_path(path: &Path) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

fn pq(path: &Path) -> impl FnOnce(parquet::errors::ParquetError) -> ColumnarError + '_ {
    move |source| ColumnarError::Parquet {
        path: path.to_path_buf(),
        source,
    }
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ColumnarError + '_ {
    move |source| ColumnarError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Write the footer of `tmp`, put it on disk, and only then give it its final name.
fn complete(w: ArrowWriter<File>, tmp: &Path, path: &Path) -> Result<()> {
    let file = w.into_inner().map_err(pq(tmp))?;
    file.sync_all().map_err(io(tmp))?;
    std::fs::rename(tmp, path).map_err(io(path))
}

/// Write `table` to `path` (through a `.partial` file renamed at the end).
pub fn write_table(path: &Path, table: &Table) -> Result<()> {
    let rows = table.rows();
    for c in &table.columns {
        if c.values.len() != rows {
            return Err(ColumnarError::Shape {
                path: path.to_path_buf(),
                column: c.name.clone(),
                problem: format!("{} rows, the first column has {rows}", c.values.len()),
            });
        }
    }
    let fields = table
        .columns
        .iter()
        .map(|c| field(&c.name, c.unit.as_deref(), c.values.data_type()))
        .collect();
    let schema = schema(fields, &table.file_metadata);
    let arrays: Vec<ArrayRef> = table.columns.iter().map(|c| c.values.to_array()).collect();
    let batch =
        RecordBatch::try_new(schema.clone(), arrays).map_err(|source| ColumnarError::Arrow {
            path: path.to_path_buf(),
            source,
        })?;
    let tmp = partial_path(path);
    let result = (|| {
        let file = File::create(&tmp).map_err(io(&tmp))?;
        let mut w = ArrowWriter::try_new(file, schema, Some(properties())).map_err(pq(&tmp))?;
        w.write(&batch).map_err(pq(&tmp))?;
        complete(w, &tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Read a table written by [`write_table`] or [`F64Stream`] (or any Parquet file of float,
/// unsigned, boolean and text columns).
pub fn read_table(path: &Path) -> Result<Table> {
    let file = File::open(path).map_err(io(path))?;
    let builder = ParquetRecordBatchReaderBuilder::try_new(file).map_err(pq(path))?;
    let schema = builder.schema().clone();
    let reader = builder.build().map_err(pq(path))?;
    let mut columns: Vec<Column> = schema
        .fields()
        .iter()
        .map(|f| {
            let values = match f.data_type() {
                DataType::Float64 => Ok(Values::F64(Vec::new())),
                DataType::UInt64 => Ok(Values::U64(Vec::new())),
                DataType::Boolean => Ok(Values::Bool(Vec::new())),
                DataType::Utf8 => Ok(Values::Text(Vec::new())),
                other => Err(ColumnarError::Shape {
                    path: path.to_path_buf(),
                    column: f.name().clone(),
                    problem: format!("type {other} (expected Float64, UInt64, Boolean or Utf8)"),
                }),
            }?;
            Ok(Column {
                name: f.name().clone(),
                unit: f.metadata().get(UNIT_KEY).cloned(),
                values,
            })
        })
        .collect::<Result<_>>()?;
    for batch in reader {
        let batch = batch.map_err(|source| ColumnarError::Arrow {
            path: path.to_path_buf(),
            source,
        })?;
        for (c, a) in columns.iter_mut().zip(batch.columns()) {
            let bad = || ColumnarError::Shape {
                path: path.to_path_buf(),
                column: c.name.clone(),
                problem: "a batch's array does not have the schema's type".into(),
            };
            match &mut c.values {
                Values::F64(v) => {
                    let a = a.as_any().downcast_ref::<Float64Array>().ok_or_else(bad)?;
                    v.extend(a.iter());
                }
                Values::U64(v) => {
                    let a = a.as_any().downcast_ref::<UInt64Array>().ok_or_else(bad)?;
                    v.extend(a.iter());
                }
                Values::Bool(v) => {
                    let a = a.as_any().downcast_ref::<BooleanArray>().ok_or_else(bad)?;
                    v.extend(a.iter());
                }
                Values::Text(v) => {
                    let a = a.as_any().downcast_ref::<StringArray>().ok_or_else(bad)?;
                    v.extend(a.iter().map(|s| s.map(str::to_string)));
                }
            }
        }
    }
    Ok(Table {
        columns,
        file_metadata: schema.metadata().get(FILE_KEY).cloned().unwrap_or_default(),
    })
}

/// A table of float columns written row by row as a run goes, in row groups of
/// [`STREAM_ROWS`]; [`F64Stream::finish`] completes the file. Rows with NaN are written as
/// NaN (a value); a quantity that does not apply is pushed as `None`.
pub struct F64Stream {
    path: PathBuf,
    tmp: PathBuf,
    schema: Arc<Schema>,
    writer: Option<ArrowWriter<File>>,
    buffer: Vec<Vec<Option<f64>>>,
}

impl F64Stream {
    /// Start `path` (as `path.partial` until finished) with these (name, unit) columns.
    pub fn create(path: &Path, columns: &[(&str, &str)], file_metadata: &str) -> Result<F64Stream> {
        let fields = columns
            .iter()
            .map(|(n, u)| field(n, Some(u), DataType::Float64))
            .collect();
        let schema = schema(fields, file_metadata);
        let tmp = partial_path(path);
        let file = File::create(&tmp).map_err(io(&tmp))?;
        let writer =
            ArrowWriter::try_new(file, schema.clone(), Some(properties())).map_err(pq(&tmp))?;
        Ok(F64Stream {
            path: path.to_path_buf(),
            tmp,
            schema,
            writer: Some(writer),
            buffer: vec![Vec::with_capacity(STREAM_ROWS); columns.len()],
        })
    }

    /// Append one row; `row` has one value per column.
    pub fn push(&mut self, row: &[Option<f64>]) -> Result<()> {
        if row.len() != self.buffer.len() {
            return Err(ColumnarError::Shape {
                path: self.path.clone(),
                column: String::new(),
                problem: format!(
                    "a row of {} values for {} columns",
                    row.len(),
                    self.buffer.len()
                ),
            });
        }
        for (col, v) in self.buffer.iter_mut().zip(row) {
            col.push(*v);
        }
        if self.buffer.first().is_some_and(|c| c.len() >= STREAM_ROWS) {
            self.write_buffer()?;
        }
        Ok(())
    }

    fn write_buffer(&mut self) -> Result<()> {
        if self.buffer.first().is_none_or(|c| c.is_empty()) {
            return Ok(());
        }
        let arrays: Vec<ArrayRef> = self
            .buffer
            .iter_mut()
            .map(|c| Arc::new(Float64Array::from(std::mem::take(c))) as ArrayRef)
            .collect();
        let batch = RecordBatch::try_new(self.schema.clone(), arrays).map_err(|source| {
            ColumnarError::Arrow {
                path: self.tmp.clone(),
                source,
            }
        })?;
        let Some(w) = self.writer.as_mut() else {
            return Ok(());
        };
        w.write(&batch).map_err(pq(&self.tmp))?;
        // Close the row group so memory stays bounded by STREAM_ROWS rows.
        w.flush().map_err(pq(&self.tmp))
    }

    /// Write the buffered rows and the footer, then give the file its final name.
    pub fn finish(mut self) -> Result<()> {
        self.write_buffer()?;
        let Some(w) = self.writer.take() else {
            return Ok(());
        };
        complete(w, &self.tmp, &self.path)
    }
}

impl Drop for F64Stream {
    /// An unfinished stream (an error, a panic elsewhere) leaves no file behind.
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        Table {
            columns: vec![
                Column {
                    name: "index".into(),
                    unit: Some("1".into()),
                    values: Values::U64(vec![Some(0), Some(1), Some(2)]),
                },
                Column {
                    name: "alt_loss_m".into(),
                    unit: Some("m".into()),
                    values: Values::F64(vec![Some(1.5), None, Some(-0.1)]),
                },
                Column {
                    name: "vortex_met".into(),
                    unit: None,
                    values: Values::Bool(vec![Some(true), Some(false), None]),
                },
                Column {
                    name: "outcome".into(),
                    unit: None,
                    values: Values::Text(vec![Some("landed".into()), None, Some("crashed".into())]),
                },
            ],
            file_metadata: r#"{"kind":"test"}"#.into(),
        }
    }

    #[test]
    fn suffixes_give_units_longest_first() {
        assert_eq!(unit_of("pdot_radps2"), "rad/s^2");
        assert_eq!(unit_of("p_radps"), "rad/s");
        assert_eq!(unit_of("wake_l_n_m"), "N.m");
        assert_eq!(unit_of("core_left_north_m"), "m");
        assert_eq!(unit_of("wake_fx_n"), "N");
        assert_eq!(unit_of("nz_g"), "g0");
        assert_eq!(unit_of("mach"), "1");
        assert_eq!(unit_of("vortex_axis_north"), "1");
        assert_eq!(unit_of("t_s"), "s");
        // A bare suffix is a name, not a unit.
        assert_eq!(unit_of("_m"), "1");
    }

    #[test]
    fn a_table_reads_back_with_its_units_and_empty_cells() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("t.parquet");
        let t = sample();
        write_table(&p, &t).unwrap();
        assert!(!partial_path(&p).exists());
        assert_eq!(read_table(&p).unwrap(), t);
    }

    #[test]
    fn the_same_table_gives_the_same_bytes() {
        let d = tempfile::tempdir().unwrap();
        let (a, b) = (d.path().join("a.parquet"), d.path().join("b.parquet"));
        write_table(&a, &sample()).unwrap();
        write_table(&b, &sample()).unwrap();
        assert_eq!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    }

    #[test]
    fn columns_of_unequal_length_are_refused_and_nothing_is_written() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("t.parquet");
        let mut t = sample();
        t.columns[1].values = Values::F64(vec![Some(1.0)]);
        let e = write_table(&p, &t).unwrap_err().to_string();
        assert!(e.contains("alt_loss_m"), "{e}");
        assert!(!p.exists() && !partial_path(&p).exists());
    }

    #[test]
    fn a_stream_spans_row_groups_and_an_unfinished_one_leaves_nothing() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("ts.parquet");
        let mut s = F64Stream::create(&p, &[("t_s", "s"), ("h_m", "m")], "{}").unwrap();
        let n = STREAM_ROWS * 2 + 5;
        for i in 0..n {
            let h = if i % 7 == 0 {
                None
            } else {
                Some(i as f64 * 0.5)
            };
            s.push(&[Some(i as f64 * 0.005), h]).unwrap();
        }
        assert!(!p.exists(), "not complete before finish");
        s.finish().unwrap();
        let t = read_table(&p).unwrap();
        assert_eq!(t.rows(), n);
        assert_eq!(t.column("h_m").unwrap().unit.as_deref(), Some("m"));
        let Values::F64(h) = &t.column("h_m").unwrap().values else {
            panic!("h_m is not float")
        };
        assert_eq!(h[7], None);
        assert_eq!(h[n - 1], Some((n - 1) as f64 * 0.5));

        let q = d.path().join("cut.parquet");
        let mut s = F64Stream::create(&q, &[("t_s", "s")], "{}").unwrap();
        s.push(&[Some(1.0)]).unwrap();
        assert!(s.push(&[Some(1.0), Some(2.0)]).is_err());
        assert!(s.push(&[]).is_err());
        drop(s);
        assert!(!q.exists() && !partial_path(&q).exists());
    }

    #[test]
    fn a_damaged_file_is_an_error_naming_it() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("t.parquet");
        write_table(&p, &sample()).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
        let e = read_table(&p).unwrap_err().to_string();
        assert!(e.contains("t.parquet"), "{e}");
    }
}
