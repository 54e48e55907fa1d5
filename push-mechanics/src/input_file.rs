//! Reading a file a user names (a scenario, a settings file, a map and its image): regular
//! files only, read through a size limit, optionally confined to a folder.
//!
//! The file's reported length is never trusted: `/dev/zero` and `/proc` files report 0,
//! and a FIFO would block its reader forever. The file type is checked before the file is
//! opened (opening a FIFO blocks) and again on the open handle.

use crate::Error;
use std::io::Read;
use std::path::{Path, PathBuf};

/// Largest settings or scenario file (JSON or YAML) read: 4 MiB.
pub const MAX_SETTINGS_BYTES: u64 = 4 << 20;
/// Largest data file read (a map image, a results shard): 256 MiB.
pub const MAX_DATA_BYTES: u64 = 256 << 20;

/// Why a named file was not read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum FileProblem {
    /// Not a regular file: a directory, a FIFO, a socket or a device.
    #[error("is a {0}, not a regular file")]
    NotRegular(&'static str),
    /// Longer than the limit for its kind.
    #[error("is longer than {limit} bytes")]
    TooLarge {
        /// The limit (bytes).
        limit: u64,
    },
    /// A text file that is not UTF-8.
    #[error("is not UTF-8 text")]
    NotUtf8,
    /// Outside the folder reads are confined to.
    #[error("is outside {}", root.display())]
    OutsideRoot {
        /// The folder.
        root: PathBuf,
    },
    /// The operating system refused (missing, no permission, …).
    #[error("cannot be read: {0}")]
    Io(std::io::ErrorKind),
}

/// Reads the file at `path`, at most `limit` bytes, refusing anything but a regular file
/// and, with `root`, anything that does not resolve to a path under `root`.
///
/// ```
/// use push_mechanics::{read_user_file, Error, FileProblem, MAX_SETTINGS_BYTES};
/// let err = read_user_file(std::path::Path::new("/dev/zero"), MAX_SETTINGS_BYTES, None);
/// # #[cfg(unix)]
/// assert!(matches!(err, Err(Error::File { problem: FileProblem::NotRegular(_), .. })));
/// ```
pub fn read_user_file(path: &Path, limit: u64, root: Option<&Path>) -> Result<Vec<u8>, Error> {
    let fail = |problem| Error::File {
        path: path.to_path_buf(),
        problem,
    };
    let io = |e: std::io::Error| fail(FileProblem::Io(e.kind()));
    // `metadata` follows links without opening, so a FIFO is refused before it can block.
    let meta = std::fs::metadata(path).map_err(io)?;
    regular(&meta).map_err(fail)?;
    if let Some(root) = root {
        let (file, root) = (
            path.canonicalize().map_err(io)?,
            root.canonicalize().map_err(io)?,
        );
        if !file.starts_with(&root) {
            return Err(fail(FileProblem::OutsideRoot { root }));
        }
    }
    let file = std::fs::File::open(path).map_err(io)?;
    // The path may have been replaced between the two looks: check what was opened.
    regular(&file.metadata().map_err(io)?).map_err(fail)?;
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(fail(FileProblem::TooLarge { limit }));
    }
    Ok(bytes)
}

/// [`read_user_file`] for a UTF-8 text file.
pub fn read_user_text(path: &Path, limit: u64, root: Option<&Path>) -> Result<String, Error> {
    String::from_utf8(read_user_file(path, limit, root)?).map_err(|_| Error::File {
        path: path.to_path_buf(),
        problem: FileProblem::NotUtf8,
    })
}

fn regular(meta: &std::fs::Metadata) -> Result<(), FileProblem> {
    let t = meta.file_type();
    if t.is_file() {
        return Ok(());
    }
    if t.is_dir() {
        return Err(FileProblem::NotRegular("directory"));
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        for (is, name) in [
            (t.is_fifo(), "FIFO"),
            (t.is_socket(), "socket"),
            (t.is_char_device(), "character device"),
            (t.is_block_device(), "block device"),
        ] {
            if is {
                return Err(FileProblem::NotRegular(name));
            }
        }
    }
    Err(FileProblem::NotRegular("special file"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problem(r: Result<Vec<u8>, Error>) -> FileProblem {
        match r {
            Err(Error::File { problem, .. }) => problem,
            other => panic!("expected a file error, got {other:?}"),
        }
    }

    #[test]
    fn reads_a_regular_file_within_its_limit_and_refuses_one_byte_more() {
        let dir = std::env::temp_dir().join(format!("push-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("ten.txt");
        std::fs::write(&f, b"0123456789").unwrap();
        assert_eq!(read_user_file(&f, 10, None).unwrap().len(), 10);
        assert_eq!(
            problem(read_user_file(&f, 9, None)),
            FileProblem::TooLarge { limit: 9 }
        );
        assert_eq!(read_user_text(&f, 10, Some(&dir)).unwrap(), "0123456789");
        assert!(matches!(
            problem(read_user_file(&f, 10, Some(Path::new("/usr")))),
            FileProblem::OutsideRoot { .. }
        ));
        assert_eq!(
            problem(read_user_file(&dir, 10, None)),
            FileProblem::NotRegular("directory")
        );
        assert_eq!(
            problem(read_user_file(&dir.join("missing"), 10, None)),
            FileProblem::Io(std::io::ErrorKind::NotFound)
        );
        std::fs::write(&f, [0xff, 0xfe]).unwrap();
        assert!(matches!(
            read_user_text(&f, 10, None),
            Err(Error::File {
                problem: FileProblem::NotUtf8,
                ..
            })
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn refuses_devices_without_reading_them() {
        // /dev/zero reports a length of 0 and never ends; /dev/urandom likewise.
        for dev in ["/dev/zero", "/dev/urandom"] {
            assert_eq!(
                problem(read_user_file(Path::new(dev), MAX_DATA_BYTES, None)),
                FileProblem::NotRegular("character device")
            );
        }
    }

    #[cfg(unix)]
    #[test]
    fn refuses_a_fifo_without_blocking() {
        let dir = std::env::temp_dir().join(format!("push-fifo-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("fifo");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            assert_eq!(
                problem(read_user_file(&fifo, 10, None)),
                FileProblem::NotRegular("FIFO")
            );
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
