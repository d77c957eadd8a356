//! A table as a Parquet file, written row group by row group (a column
//! chunk per column, snappy-compressed); text as UTF-8 `BYTE_ARRAY (STRING)`,
//! integers as `INT64`, floats as `DOUBLE`, dates as `INT32 (DATE)`;
//! empty cells as nulls of `OPTIONAL` columns; the run's metadata as the
//! file's key-value metadata.

use super::{ColumnType, RunMetadata, Table, TableSchema, Values};
use crate::error::{Error, Result};
use crate::files::AtomicFile;
use parquet::basic::Compression;
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int32Type, Int64Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::parser::parse_message_type;
use std::sync::Arc;

/// Days from 0001-01-01 (chrono's day 1) to the Unix epoch, Parquet's day 0.
const EPOCH_FROM_CE: i32 = 719_163;

fn parquet_error(schema: &TableSchema, e: parquet::errors::ParquetError) -> Error {
    Error::Simulation(format!("writing `{}` as Parquet: {e}", schema.name))
}

/// The Parquet message type of `schema`.
pub fn message_type(schema: &TableSchema) -> String {
    let fields: Vec<String> = schema
        .columns
        .iter()
        .map(|c| {
            let repetition = if c.nullable { "OPTIONAL" } else { "REQUIRED" };
            let physical = match c.kind {
                ColumnType::Text => "BYTE_ARRAY",
                ColumnType::Int => "INT64",
                ColumnType::Float => "DOUBLE",
                ColumnType::Date => "INT32",
            };
            let logical = match c.kind {
                ColumnType::Text => " (STRING)",
                ColumnType::Date => " (DATE)",
                _ => "",
            };
            format!("{repetition} {physical} {}{logical};", c.name)
        })
        .collect();
    format!("message {} {{ {} }}", schema.name, fields.join(" "))
}

/// The definition levels of an optional column (1 present, 0 null); none for a required one.
fn levels<T>(cells: &[Option<T>], nullable: bool) -> Option<Vec<i16>> {
    nullable.then(|| cells.iter().map(|c| i16::from(c.is_some())).collect())
}

/// Writes one column chunk: its present values and, for an optional
/// column, the definition levels (1 present, 0 null).
fn write<T: parquet::data_type::DataType>(
    column: &mut parquet::file::writer::SerializedColumnWriter<'_>,
    values: &[T::T],
    levels: Option<Vec<i16>>,
) -> parquet::errors::Result<usize> {
    column
        .typed::<T>()
        .write_batch(values, levels.as_deref(), None)
}

/// A Parquet file of one schema being written row group by row group
/// into an [`AtomicFile`], with the run's metadata.
pub struct Writer {
    schema: &'static TableSchema,
    inner: SerializedFileWriter<AtomicFile>,
}

impl Writer {
    /// Starts a file of `schema` with `meta`.
    pub fn new(file: AtomicFile, schema: &'static TableSchema, meta: &RunMetadata) -> Result<Self> {
        let err = |e| parquet_error(schema, e);
        let types = Arc::new(parse_message_type(&message_type(schema)).map_err(err)?);
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_key_value_metadata(Some(
                meta.entries
                    .iter()
                    .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
                    .collect(),
            ))
            .build();
        let inner = SerializedFileWriter::new(file, types, Arc::new(props)).map_err(err)?;
        Ok(Self { schema, inner })
    }

    /// Writes `table`'s rows (of this file's schema) as one row group.
    pub fn write_group(&mut self, table: &Table) -> Result<()> {
        let err = |e| parquet_error(self.schema, e);
        let mut group = self.inner.next_row_group().map_err(err)?;
        let mut k = 0;
        while let Some(mut column) = group.next_column().map_err(err)? {
            let nullable = table.schema.columns[k].nullable;
            match &table.columns[k] {
                Values::Text(cells) => {
                    let values: Vec<ByteArray> = cells
                        .iter()
                        .flatten()
                        .map(|s| ByteArray::from(s.as_str()))
                        .collect();
                    let def = levels(cells, nullable);
                    write::<ByteArrayType>(&mut column, &values, def).map_err(err)?;
                }
                Values::Int(cells) => {
                    let values: Vec<i64> = cells.iter().flatten().copied().collect();
                    let def = levels(cells, nullable);
                    write::<Int64Type>(&mut column, &values, def).map_err(err)?;
                }
                Values::Float(cells) => {
                    let values: Vec<f64> = cells.iter().flatten().copied().collect();
                    let def = levels(cells, nullable);
                    write::<DoubleType>(&mut column, &values, def).map_err(err)?;
                }
                Values::Date(cells) => {
                    use chrono::Datelike;
                    let values: Vec<i32> = cells
                        .iter()
                        .flatten()
                        .map(|d| d.num_days_from_ce() - EPOCH_FROM_CE)
                        .collect();
                    let def = levels(cells, nullable);
                    write::<Int32Type>(&mut column, &values, def).map_err(err)?;
                }
            }
            column.close().map_err(err)?;
            k += 1;
        }
        group.close().map_err(err)?;
        Ok(())
    }

    /// Writes the footer and puts the file under its final name.
    pub fn finish(self) -> Result<()> {
        let schema = self.schema;
        self.inner
            .into_inner()
            .map_err(|e| parquet_error(schema, e))?
            .commit()
    }
}

/// A Parquet date (days since the Unix epoch) as a calendar date.
pub fn date_from_days(days: i32) -> Option<chrono::NaiveDate> {
    chrono::NaiveDate::from_num_days_from_ce_opt(days + EPOCH_FROM_CE)
}

/// A Parquet file of ours read back: the table of `schema` (its columns
/// by name and type, as [`to_bytes`] writes them) and the file's key-value
/// metadata. `file` names the file in errors.
pub fn read(
    bytes: Vec<u8>,
    schema: &'static super::TableSchema,
    file: &str,
) -> Result<(Table, RunMetadata)> {
    use crate::parquet_rows::{Field, ParquetFile};
    let bad = |what: String| Error::Simulation(format!("{file}: {what}"));
    let reader =
        ParquetFile::open(bytes).map_err(|e| bad(format!("not a readable Parquet file: {e}")))?;
    let names = reader.columns();
    let expected: Vec<&str> = schema.columns.iter().map(|c| c.name).collect();
    if names != expected {
        return Err(bad(format!(
            "columns {names:?}; expected the `{}` table's {expected:?}",
            schema.name
        )));
    }
    let meta = RunMetadata {
        entries: reader.metadata(),
    };
    let mut table = Table::new(schema);
    let rows = reader
        .rows()
        .map_err(|e| bad(format!("reading rows: {e}")))?;
    for (i, row) in rows.enumerate() {
        let row = row.map_err(|e| bad(format!("row {}: {e}", i + 1)))?;
        let mut cells = Vec::with_capacity(expected.len());
        for ((name, field), spec) in row.get_column_iter().zip(schema.columns) {
            cells.push(match (field, spec.kind) {
                (Field::Null, _) if spec.nullable => super::Value::Null,
                (Field::Str(s), ColumnType::Text) => super::Value::Text(s.clone()),
                (Field::Long(v), ColumnType::Int) => super::Value::Int(*v),
                (Field::Double(v), ColumnType::Float) => super::Value::Float(*v),
                (Field::Date(d), ColumnType::Date) => match date_from_days(*d) {
                    Some(d) => super::Value::Date(d),
                    None => {
                        return Err(bad(format!(
                            "row {}, `{name}`: day {d} out of the calendar",
                            i + 1
                        )));
                    }
                },
                (other, kind) => {
                    return Err(bad(format!(
                        "row {}, `{name}`: {other:?}; expected {}{}",
                        i + 1,
                        kind.name(),
                        if spec.nullable { " or empty" } else { "" }
                    )));
                }
            });
        }
        table.push(cells);
    }
    Ok((table, meta))
}
