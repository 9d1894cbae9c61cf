//! Streaming CSV of the samples of one run: every signal of `Sample::COLUMNS`, one row every
//! `every` steps, written as it runs (constant memory).
use std::io::{BufWriter, Write};
use strato_core::Sample;

/// A CSV sink.
pub struct CsvSink {
    out: BufWriter<std::fs::File>,
    every: u64,
    k: u64,
    line: String,
}

impl CsvSink {
    /// Creates the file and writes the header.
    pub fn create(path: &std::path::Path, every: u64) -> std::io::Result<Self> {
        let mut out = BufWriter::with_capacity(1 << 20, std::fs::File::create(path)?);
        writeln!(out, "{}", Sample::COLUMNS.join(","))?;
        Ok(Self { out, every: every.max(1), k: 0, line: String::with_capacity(2048) })
    }

    /// Writes the sample if it falls on the row interval.
    pub fn push(&mut self, s: &Sample) -> std::io::Result<()> {
        let due = self.k % self.every == 0;
        self.k += 1;
        if !due {
            return Ok(());
        }
        use std::fmt::Write as _;
        self.line.clear();
        for (i, v) in s.values().iter().enumerate() {
            if i > 0 {
                self.line.push(',');
            }
            let _ = write!(self.line, "{v}");
        }
        self.line.push('\n');
        self.out.write_all(self.line.as_bytes())
    }

    /// Flushes the file.
    pub fn finish(mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}
