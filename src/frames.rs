//! Writing frames: PNG encoding and file writing on worker threads, fed through a bounded queue
//! by the thread that renders (and owns the GL context).
//!
//! - Memory stays flat: at most `queue` frames wait, plus one per worker being encoded; the
//!   renderer blocks when the queue is full.
//! - Order on disk: frame `k` is always `frame_<k>.png`, whatever worker writes it.
//! - Nothing lost or duplicated: [`FrameWriter::finish`] (also run on drop) closes the queue
//!   and joins every worker, so all submitted frames are on disk when it returns; the first
//!   write error is returned there, and later submissions fail fast.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use crate::render::{write_png, RenderError};

/// One frame to write.
struct Job {
    index: usize,
    rgb: Vec<u8>,
}

/// How frames are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WriteMode {
    /// On `n` worker threads (n ≥ 1) behind a bounded queue.
    Pipelined {
        /// Worker threads.
        workers: usize,
        /// Frames that may wait in the queue.
        queue: usize,
    },
    /// Encoded and written by the caller, one frame at a time.
    Sequential,
}

impl Default for WriteMode {
    /// One worker per available core (at least one) and a queue of twice that.
    fn default() -> Self {
        let workers = std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .max(1);
        WriteMode::Pipelined {
            workers,
            queue: 2 * workers,
        }
    }
}

/// Writes numbered PNG frames into a folder.
pub struct FrameWriter {
    dir: PathBuf,
    width: u32,
    height: u32,
    compression: png::Compression,
    sender: Option<SyncSender<Job>>,
    workers: Vec<JoinHandle<()>>,
    error: Arc<Mutex<Option<RenderError>>>,
    submitted: usize,
}

/// The file name of frame `index`.
pub fn frame_name(index: usize) -> String {
    format!("frame_{index:06}.png")
}

impl FrameWriter {
    /// A writer into `dir` (which must exist) for frames of `width` × `height` RGB pixels.
    pub fn new(
        dir: &Path,
        width: u32,
        height: u32,
        compression: png::Compression,
        mode: WriteMode,
    ) -> Self {
        let error = Arc::new(Mutex::new(None));
        let (sender, workers) = match mode {
            WriteMode::Sequential => (None, Vec::new()),
            WriteMode::Pipelined { workers, queue } => {
                let (tx, rx) = sync_channel::<Job>(queue.max(1));
                let rx = Arc::new(Mutex::new(rx));
                let handles = (0..workers.max(1))
                    .map(|_| {
                        let rx: Arc<Mutex<Receiver<Job>>> = Arc::clone(&rx);
                        let error = Arc::clone(&error);
                        let dir = dir.to_path_buf();
                        std::thread::spawn(move || loop {
                            let job = match rx.lock() {
                                Ok(guard) => guard.recv(),
                                Err(_) => return,
                            };
                            let Ok(job) = job else { return }; // queue closed and drained
                            let path = dir.join(frame_name(job.index));
                            if let Err(e) = write_png(&path, &job.rgb, width, height, compression) {
                                if let Ok(mut slot) = error.lock() {
                                    slot.get_or_insert(e);
                                }
                            }
                        })
                    })
                    .collect();
                (Some(tx), handles)
            }
        };
        Self {
            dir: dir.to_path_buf(),
            width,
            height,
            compression,
            sender,
            workers,
            error,
            submitted: 0,
        }
    }

    /// Frames submitted so far; the next one gets this index.
    pub fn submitted(&self) -> usize {
        self.submitted
    }

    fn take_error(&self) -> Option<RenderError> {
        self.error.lock().ok().and_then(|mut slot| slot.take())
    }

    /// Queues (or, sequentially, writes) the next frame: RGB pixels, row-major from the top.
    pub fn submit(&mut self, rgb: &[u8]) -> Result<(), RenderError> {
        if let Some(e) = self.take_error() {
            return Err(e);
        }
        let index = self.submitted;
        match &self.sender {
            None => {
                let path = self.dir.join(frame_name(index));
                write_png(&path, rgb, self.width, self.height, self.compression)?;
            }
            Some(tx) => {
                tx.send(Job {
                    index,
                    rgb: rgb.to_vec(),
                })
                .map_err(|_| RenderError::Gl("frame writer threads stopped".into()))?;
            }
        }
        self.submitted += 1;
        Ok(())
    }

    /// Waits until every submitted frame is on disk; returns how many there are, or the first
    /// error a worker met.
    pub fn finish(&mut self) -> Result<usize, RenderError> {
        self.sender = None; // closes the queue; workers drain it and stop
        for handle in self.workers.drain(..) {
            if handle.join().is_err() {
                return Err(RenderError::Gl("a frame writer thread panicked".into()));
            }
        }
        match self.take_error() {
            Some(e) => Err(e),
            None => Ok(self.submitted),
        }
    }
}

impl Drop for FrameWriter {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pipelined_and_sequential_write_the_same_files() {
        let (w, h) = (8u32, 4u32);
        let frames: Vec<Vec<u8>> = (0..20u8)
            .map(|k| vec![k.wrapping_mul(13); (w * h * 3) as usize])
            .collect();
        let mut outputs = Vec::new();
        for mode in [
            WriteMode::Sequential,
            WriteMode::Pipelined {
                workers: 3,
                queue: 2,
            },
        ] {
            let dir = tempfile::tempdir().unwrap();
            let mut writer = FrameWriter::new(dir.path(), w, h, png::Compression::Fast, mode);
            for f in &frames {
                writer.submit(f).unwrap();
            }
            assert_eq!(writer.finish().unwrap(), frames.len());
            let files: Vec<Vec<u8>> = (0..frames.len())
                .map(|k| std::fs::read(dir.path().join(frame_name(k))).unwrap())
                .collect();
            assert!(!dir.path().join(frame_name(frames.len())).exists());
            outputs.push(files);
        }
        assert_eq!(outputs[0], outputs[1]);
    }

    #[test]
    fn a_write_error_is_reported_and_stops_the_run() {
        let dir = tempfile::tempdir().unwrap();
        let gone = dir.path().join("gone");
        let mut writer =
            FrameWriter::new(&gone, 2, 2, png::Compression::Fast, WriteMode::default());
        let px = vec![0u8; 12];
        let mut failed = false;
        for _ in 0..50 {
            if writer.submit(&px).is_err() {
                failed = true;
                break;
            }
        }
        assert!(failed || writer.finish().is_err());
    }
}
