//! The one Parquet reader, beside [`crate::csv`]: a file's column names,
//! its key-value metadata and its rows as (column, field) cells. The export
//! tables read back (`export::parquet::read`, typed against their schema)
//! and the fleet's wheelset list (`fleet::inputs`, cells checked one by
//! one) both read through it.

use parquet::errors::ParquetError;
use parquet::file::reader::{FileReader, SerializedFileReader};
pub use parquet::record::{Field, Row};

/// A Parquet file opened from its bytes.
pub struct ParquetFile {
    reader: SerializedFileReader<bytes::Bytes>,
}

impl ParquetFile {
    /// Opens the file `bytes` (its footer and schema read).
    pub fn open(bytes: Vec<u8>) -> Result<Self, ParquetError> {
        Ok(Self {
            reader: SerializedFileReader::new(bytes::Bytes::from(bytes))?,
        })
    }

    /// Its leaf columns' names, in order.
    pub fn columns(&self) -> Vec<String> {
        self.reader
            .metadata()
            .file_metadata()
            .schema_descr()
            .columns()
            .iter()
            .map(|c| c.name().to_string())
            .collect()
    }

    /// Its key-value metadata (an entry without a value as an empty one).
    pub fn metadata(&self) -> Vec<(String, String)> {
        self.reader
            .metadata()
            .file_metadata()
            .key_value_metadata()
            .map(|kv| {
                kv.iter()
                    .map(|e| (e.key.clone(), e.value.clone().unwrap_or_default()))
                    .collect()
            })
            .unwrap_or_default()
    }

    /// Its rows in order, each a list of (column, field) cells.
    pub fn rows(
        &self,
    ) -> Result<impl Iterator<Item = Result<Row, ParquetError>> + '_, ParquetError> {
        self.reader.get_row_iter(None)
    }
}
