//! Errors of the output folder and of writing outputs.

use std::path::PathBuf;

/// Why an output folder cannot be used or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// The output path is empty.
    #[error("the output folder is empty: name a folder (e.g. -o out/walk)")]
    EmptyPath,
    /// The output path is the file system's root.
    #[error("refusing to write into {path}, the root of the file system: name a folder")]
    RootPath {
        /// Path given.
        path: PathBuf,
    },
    /// The output path is a file.
    #[error("output folder {path} exists and is not a folder")]
    NotAFolder {
        /// Path given.
        path: PathBuf,
    },
    /// The folder holds something no earlier run of this tool wrote.
    #[error(
        "output folder {path} holds `{example}`, which no earlier run wrote; choose another \
         folder, or pass --force to write next to it (files this tool did not write are never \
         deleted or overwritten)"
    )]
    Foreign {
        /// Folder.
        path: PathBuf,
        /// One foreign entry, relative to the folder.
        example: String,
    },
    /// The folder holds the outputs of another kind of run.
    #[error(
        "output folder {path} holds the outputs of `{kind}` (e.g. {example}); this run would \
         replace them: choose another folder, or pass --force to replace them"
    )]
    OtherRun {
        /// Folder.
        path: PathBuf,
        /// The earlier run's kind (`walk`, `walk sweep`, `walk merge`).
        kind: String,
        /// One of its files.
        example: String,
    },
    /// A file this run writes exists and is not an earlier run's.
    #[error("output folder {path} holds `{file}`, which this run would overwrite and no earlier run wrote; choose another folder")]
    Clash {
        /// Folder.
        path: PathBuf,
        /// The file.
        file: String,
    },
    /// Another run holds the folder.
    #[error("output folder {path} is in use by another run (pid {pid}, started {started}); wait for it or choose another folder")]
    InUse {
        /// Folder.
        path: PathBuf,
        /// The holder's process id.
        pid: u32,
        /// When it started (UTC).
        started: String,
    },
    /// A file system operation failed.
    #[error("cannot write output {path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file was written that the run did not declare (a programming error).
    #[error("internal: output `{file}` was not declared before writing")]
    Undeclared {
        /// The file.
        file: String,
    },
    /// An output could not be encoded.
    #[error("cannot encode {file}: {message}")]
    Encode {
        /// The file.
        file: String,
        /// Why.
        message: String,
    },
}

/// `io::Error` → [`OutputError::Io`] at `path`.
pub(crate) fn io_at(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> OutputError {
    let path = path.into();
    move |source| OutputError::Io { path, source }
}
