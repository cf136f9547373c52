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
    /// A manifest lists a path outside its folder.
    #[error(
        "{manifest} lists `{entry}`, which {problem}: this tool acts only on paths inside its \
         folder, so the folder's bookkeeping was edited or is not this tool's; nothing was \
         removed (check the folder, then remove its .stationarm/ by hand to start afresh)"
    )]
    BadManifestEntry {
        /// The manifest file.
        manifest: PathBuf,
        /// The entry as written.
        entry: String,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// A path the run would write is not inside its folder (a programming error).
    #[error("internal: output `{entry}` {problem}")]
    Outside {
        /// The path.
        entry: String,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// A symbolic link where the tool keeps its own file or folder.
    #[error(
        "{path} is a symbolic link where this tool keeps its own output; it never follows a \
         link inside its output folder: remove the link or choose another folder"
    )]
    Symlink {
        /// The link.
        path: PathBuf,
    },
    /// Something other than a plain file where the tool keeps its own file.
    #[error("{path} is not a regular file, and this tool keeps its own output there: remove it or choose another folder")]
    NotAFile {
        /// The path.
        path: PathBuf,
    },
    /// A file of the folder's bookkeeping could not be read.
    #[error("cannot read the output folder's {what}: {source}")]
    Bookkeeping {
        /// `manifest`, `lock`.
        what: &'static str,
        /// Why.
        source: crate::input_file::InputFileError,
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
