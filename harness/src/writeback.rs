//! How a table's bytes reach its file (`atomic_csv.rs`'s writer threads): in large
//! writes, with the kernel asked to start writing the start of the file to disk while the
//! run goes on (docs/performance.md, "End to end").
//!
//! A request to start writeback (`sync_file_range`) makes the writer submit the pages it
//! covers, and it can block while the disk's queue is full. Early in a file that buys
//! time: a small trace's final fsync has less left to wait for (the README's run, 311 kB:
//! 0.96 ms against 1.34 ms with no request before the fsync, the medians of 12 runs). Later
//! on, requests as frequent as the blocks hold the writer up: the Ch. 4 box with a row
//! every step (63 MB of CSV, 29 MB of Parquet) took 0.46–0.56 s and 0.36–0.44 s a run with
//! a request of the whole file after every block of 4,096 values (until session 14),
//! 0.40–0.46 s and 0.25–0.34 s with one every MiB (four runs each, alternating; a request
//! of just the new range every 64 kB was as slow as every block). So the writer asks
//! every 64 kB for the first MiB and every MiB after, each request covering what was
//! written since the last.
//!
//! The Parquet crate flushes its sink after every column chunk, which through a
//! `BufWriter` was a `write` of ≈ 3 kB for each of the box's 347 columns in every row
//! group (8,817 calls a run); [`ParquetSink`] writes 64 kB at a time. Not more: its
//! buffer is memory the process touches for the first time, ≈ 3.8 µs a 4 kB page on
//! this virtual machine, and a MiB of it was a millisecond of every Parquet run
//! (docs/performance.md, "The writer's memory").

use std::fs::File;
use std::io::Write;

/// Written bytes between two writeback requests in the first [`EARLY_BYTES`] of a file,
/// and after them (see the module's documentation).
const EARLY_WRITEBACK_BYTES: u64 = 64 << 10;
const LATE_WRITEBACK_BYTES: u64 = 1 << 20;
const EARLY_BYTES: u64 = 1 << 20;

/// The size of the pieces the Parquet sink writes: its buffer, which never grows.
const SINK_BYTES: usize = 64 << 10;

/// A file written front to back, with the range written since the last request to start
/// its writeback.
pub(crate) struct WrittenFile {
    file: File,
    written: u64,
    requested: u64,
}

impl WrittenFile {
    /// `file`, of which the first `written` bytes are already written (a CSV header).
    pub fn new(file: File, written: u64) -> Self {
        Self {
            file,
            written,
            requested: 0,
        }
    }

    /// Appends `bytes`, then asks the kernel to start writing what was written since the
    /// last request, if enough was (see the module's documentation).
    pub fn write_all(&mut self, bytes: &[u8]) -> std::io::Result<()> {
        self.file.write_all(bytes)?;
        self.written += bytes.len() as u64;
        let outstanding = self.written - self.requested;
        let due = if self.requested < EARLY_BYTES {
            EARLY_WRITEBACK_BYTES
        } else {
            LATE_WRITEBACK_BYTES
        };
        if outstanding >= due {
            start_writeback(&self.file, self.requested, outstanding);
            self.requested = self.written;
        }
        Ok(())
    }

    /// Waits until everything written is on disk (fsync); errors of the writeback
    /// started earlier surface here.
    pub fn sync(self) -> std::io::Result<()> {
        self.file.sync_all()
    }
}

/// Asks the kernel to start writing `len` bytes of `file` from `offset` to disk now,
/// without waiting; an error here would show again at the final fsync, which reports
/// it; elsewhere than Linux, nothing.
fn start_writeback(file: &File, offset: u64, len: u64) {
    #[cfg(target_os = "linux")]
    {
        use std::os::fd::AsRawFd;
        let (offset, len) = (offset as libc::off64_t, len as libc::off64_t);
        // SAFETY: sync_file_range(2) on a file descriptor this function borrows; it
        // reads and writes no memory of ours.
        unsafe {
            libc::sync_file_range(file.as_raw_fd(), offset, len, libc::SYNC_FILE_RANGE_WRITE);
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (file, offset, len);
}

/// What the Parquet writer writes into: its bytes gathered and written to the file in
/// pieces of 64 kB. Its `flush` does nothing, since the crate flushes after every column
/// chunk; [`finish`](Self::finish) writes the rest and syncs the file.
pub(crate) struct ParquetSink {
    file: WrittenFile,
    pending: Vec<u8>,
}

impl ParquetSink {
    pub fn new(file: File) -> Self {
        Self {
            file: WrittenFile::new(file, 0),
            pending: Vec::with_capacity(SINK_BYTES),
        }
    }

    /// Writes what is pending and syncs the file.
    pub fn finish(mut self) -> std::io::Result<()> {
        self.file.write_all(&self.pending)?;
        self.file.sync()
    }
}

impl Write for ParquetSink {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        if self.pending.len() + bytes.len() > SINK_BYTES {
            self.file.write_all(&self.pending)?;
            self.pending.clear();
        }
        if bytes.len() >= SINK_BYTES {
            // A column chunk's page larger than the buffer goes out as it is.
            self.file.write_all(bytes)?;
        } else {
            self.pending.extend_from_slice(bytes);
        }
        Ok(bytes.len())
    }

    /// Nothing: the bytes go out 64 kB at a time, and the rest at `finish`.
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_byte_reaches_the_file_in_order() {
        let dir = std::env::temp_dir().join(format!("slung-writeback-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("sink.bin");
        let mut sink = ParquetSink::new(File::create(&path).unwrap());
        let mut expected = Vec::new();
        // Pieces of many sizes across many buffer boundaries, some larger than the
        // buffer (written as they are).
        for k in 0..4000usize {
            let len = if k % 97 == 0 {
                SINK_BYTES + k
            } else {
                (k * 37) % 3001
            };
            let piece: Vec<u8> = (0..len).map(|i| (i * 31 + k) as u8).collect();
            sink.write_all(&piece).unwrap();
            sink.flush().unwrap();
            expected.extend_from_slice(&piece);
        }
        assert!(expected.len() > 3 * SINK_BYTES);
        sink.finish().unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), expected);

        let path = dir.join("written.bin");
        let mut file = File::create(&path).unwrap();
        file.write_all(b"head\n").unwrap();
        let mut written = WrittenFile::new(file, 5);
        let block = vec![b'7'; 300_001];
        for _ in 0..40 {
            written.write_all(&block).unwrap();
        }
        written.sync().unwrap();
        let back = std::fs::read(&path).unwrap();
        assert_eq!(back.len(), 5 + 40 * 300_001);
        assert!(back.starts_with(b"head\n") && back[5..].iter().all(|&b| b == b'7'));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
