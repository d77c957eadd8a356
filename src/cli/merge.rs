//! `railwear merge`: the partitions of a sharded forecast (`railwear
//! forecast --shard k/n`) into the files one unsharded run writes.

use anyhow::Context;
use clap::Args;
use railwear::export::{Format, RunMetadata, write_table};
use std::path::PathBuf;

/// Options of `railwear merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Folders holding the shards' partitions (each shard's --output-dir;
    /// one folder where all shards wrote into the same one).
    #[arg(required = true, value_name = "DIR")]
    dirs: Vec<PathBuf>,
    /// The fleet file the shards ran (TOML); without it, the built-in demo fleet.
    #[arg(long)]
    fleet: Option<PathBuf>,
    /// Folder for the merged exports (created if missing).
    #[arg(long, default_value = "railwear-out")]
    output_dir: PathBuf,
    /// File format of the merged exports.
    #[arg(long, value_enum, default_value = "parquet")]
    format: Format,
}

pub fn run(args: MergeArgs) -> anyhow::Result<()> {
    let fleet = super::load_fleet(args.fleet.as_ref())?;
    let merged = railwear::export::shard::merge(&fleet, &args.dirs)?;
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    let inputs = fleet.input_hashes();
    let meta = RunMetadata::new(&merged.backend, &command, &inputs);
    std::fs::create_dir_all(&args.output_dir)
        .with_context(|| format!("creating {}", args.output_dir.display()))?;
    let mut written = Vec::new();
    for table in &merged.tables {
        written.extend(write_table(table, &args.output_dir, args.format, &meta)?);
    }
    println!(
        "merged {} shards of fleet `{}`: {} wheelsets, {} plan events, {} rail sections",
        merged.shards,
        fleet.name,
        merged.tables[0].len(),
        merged.tables[1].len(),
        merged.tables[4].len()
    );
    println!("{}", super::forecast::exports_line(args.format, &written));
    Ok(())
}
