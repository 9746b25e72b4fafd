//! Reading and writing files, once for every input and output.
//!
//! - **Bounded reads** ([`read_text`], [`read_bytes`]): every input file is read through one
//!   limited reader. The limit is enforced on what is read, not on what the file system
//!   says its size is, so a pipe, a FIFO or a device (`/dev/zero`, whose size reads as 0)
//!   stops at the limit with one line naming it, and memory stays bounded.
//! - **Atomic writes**: the new content goes to a temporary file in the target's folder,
//!   is flushed to disk, and is renamed over the target only once complete. A failure at
//!   any step leaves the old file byte for byte and no temporary file behind (the temporary
//!   is removed when it is dropped unwritten).

use std::fs::File;
use std::io::{self, Read, Write};
use std::path::Path;

/// The most bytes a measurements file may have (10,000 rows of full-precision numbers).
pub const MEASUREMENTS_LIMIT: u64 = 16 << 20;
/// The most bytes every other input file may have (designs, reviews, tolerance sets,
/// parts, correlation tables, calibrated machines, error tables).
pub const INPUT_LIMIT: u64 = 4 << 20;

/// A limit in words ("4 MiB").
pub fn limit_text(limit: u64) -> String {
    if limit.is_multiple_of(1 << 20) {
        format!("{} MiB", limit >> 20)
    } else {
        format!("{limit} bytes")
    }
}

/// Reads at most `limit` bytes of `path`; a file (or pipe, FIFO, device) holding more is
/// refused once `limit + 1` bytes have been read: "more than 4 MiB, the limit of …".
pub fn read_bytes(path: &Path, limit: u64) -> io::Result<Vec<u8>> {
    let f = File::open(path)?;
    if f.metadata().is_ok_and(|m| m.is_dir()) {
        return Err(io::Error::other("is a folder, not a file"));
    }
    let mut out = Vec::new();
    f.take(limit + 1).read_to_end(&mut out)?;
    if out.len() as u64 > limit {
        return Err(io::Error::other(format!(
            "more than {}, the limit of the file it is read as",
            limit_text(limit)
        )));
    }
    Ok(out)
}

/// [`read_bytes`] as UTF-8 text.
pub fn read_text(path: &Path, limit: u64) -> io::Result<String> {
    String::from_utf8(read_bytes(path, limit)?)
        .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, format!("not UTF-8 text ({e})")))
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_atomic_with(path, |f| f.write_all(bytes))
}

/// Writes to `path` atomically what `fill` writes into the temporary file; an error from
/// `fill` aborts the write and leaves `path` as it was.
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut File) -> io::Result<()>,
) -> io::Result<()> {
    // A link is written through: the file it points to is replaced, the link stays.
    let resolved;
    let path = match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => {
            resolved = std::fs::canonicalize(path)?;
            resolved.as_path()
        }
        _ => path,
    };
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    // A new file gets the permissions any created file gets (0666 less the umask), not the
    // temporary file's private 0600.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder.tempfile_in(dir)?;
    fill(tmp.as_file_mut())?;
    tmp.as_file_mut().flush()?;
    // The new file keeps the old one's permissions (a temporary file starts at 0600).
    if let Ok(old) = std::fs::metadata(path) {
        std::fs::set_permissions(tmp.path(), old.permissions())?;
    }
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    // The rename itself is durable once the folder is.
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn listing(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_byte_for_byte() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("design.toml");
        let old: Vec<u8> = (0..=255u8).cycle().take(100_000).collect();
        std::fs::write(&p, &old).unwrap();
        // The writer fails half way through the new content.
        let err = write_atomic_with(&p, |f| {
            f.write_all(&[b'x'; 50_000])?;
            Err(io::Error::other("injected failure"))
        })
        .unwrap_err();
        assert!(err.to_string().contains("injected"));
        assert_eq!(std::fs::read(&p).unwrap(), old);
        assert_eq!(listing(dir.path()), vec!["design.toml".to_string()]);
        // A target that cannot be replaced (a folder): the error comes back, nothing is left.
        let sub = dir.path().join("folder");
        std::fs::create_dir(&sub).unwrap();
        std::fs::write(sub.join("inside"), b"keep").unwrap();
        assert!(write_atomic(&sub, b"new").is_err());
        assert_eq!(std::fs::read(sub.join("inside")).unwrap(), b"keep");
        assert_eq!(
            listing(dir.path()),
            vec!["design.toml".to_string(), "folder".to_string()]
        );
        // A folder that does not exist: an error, no file.
        assert!(write_atomic(&dir.path().join("missing/x.png"), b"new").is_err());
        // And a write that succeeds replaces the content whole.
        write_atomic(&p, b"new content").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"new content");
        assert_eq!(listing(dir.path()).len(), 2);
    }

    #[cfg(unix)]
    #[test]
    fn a_new_file_gets_the_permissions_of_any_created_file() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let plain = dir.path().join("plain");
        std::fs::File::create(&plain).unwrap();
        let want = std::fs::metadata(&plain).unwrap().permissions().mode() & 0o777;
        let p = dir.path().join("new.txt");
        write_atomic(&p, b"x").unwrap();
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, want);
    }

    #[cfg(unix)]
    #[test]
    fn permissions_and_links_survive_a_write() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("review.toml");
        std::fs::write(&p, b"old").unwrap();
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o644)).unwrap();
        write_atomic(&p, b"new").unwrap();
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o644);
        // Through a link: the target changes, the link is still a link.
        let link = dir.path().join("link.toml");
        std::os::unix::fs::symlink(&p, &link).unwrap();
        write_atomic(&link, b"via link").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&p).unwrap(), b"via link");
    }
}
