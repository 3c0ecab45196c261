//! Files and output folders written whole or not at all.
//!
//! Three shapes, all on the same idea (build beside the target, in the same folder so on the
//! same file system, then rename: a rename is atomic, so a reader, an error or a kill sees the
//! old state or the new one, never a part):
//!
//! - [`write_file`] / [`write_file_with`]: one file. The bytes go to a temporary file next to
//!   the target (made by `tempfile`, which picks a fresh name and deletes it again if anything
//!   fails), are synced to disk, and the temporary file is renamed over the target.
//! - [`OutputDir`]: the files of one command's `--out` folder, staged in a hidden folder
//!   inside it and moved into place only by [`OutputDir::commit`]; dropped without a commit,
//!   it leaves nothing.
//! - [`StagedDir`]: a whole folder (a batch run's), built under a staging folder and renamed
//!   into place by [`StagedDir::commit`], replacing an older one.
//!
//! ```
//! use rodwear_output::atomic::{write_file, OutputDir};
//! let tmp = tempfile::tempdir().unwrap();
//! write_file(&tmp.path().join("table.csv"), "a,b\n1,2\n").unwrap();
//!
//! let mut out = OutputDir::new(&tmp.path().join("out")).unwrap();
//! out.write("summary.json", "{}").unwrap();
//! let written = out.commit().unwrap();
//! assert_eq!(written, vec![tmp.path().join("out/summary.json")]);
//! ```

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// A file or folder could not be written (or moved into place).
#[derive(Debug, thiserror::Error)]
#[error("cannot {action} {}: {source}", path.display())]
pub struct AtomicError {
    /// What was being done: "create", "write", "move into place", "remove".
    pub action: &'static str,
    /// The path it was done to.
    pub path: PathBuf,
    #[source]
    pub source: io::Error,
}

impl AtomicError {
    fn new(action: &'static str, path: &Path, source: io::Error) -> Self {
        AtomicError {
            action,
            path: path.to_path_buf(),
            source,
        }
    }
}

/// Write `bytes` to `path` whole or not at all. The folder of `path` must exist; an existing
/// file at `path` is replaced. The file gets the permissions `fs::write` would give it.
pub fn write_file(path: &Path, bytes: impl AsRef<[u8]>) -> Result<(), AtomicError> {
    write_file_with(path, |w| w.write_all(bytes.as_ref()))
}

/// Write `path` whole or not at all with a writer (a CSV writer, a serializer): `write`
/// gets a buffered writer on the temporary file; if it returns an error, nothing is written
/// and `path` keeps what it held before.
pub fn write_file_with(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), AtomicError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "file".into());
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // As fs::write: 0o666 less the umask (tempfile's own default is 0o600).
        builder.permissions(fs::Permissions::from_mode(0o666));
    }
    let tmp = builder
        .tempfile_in(dir)
        .map_err(|e| AtomicError::new("create", path, e))?;
    let written = (|| {
        let mut w = io::BufWriter::new(tmp.as_file());
        write(&mut w)?;
        w.flush()?;
        drop(w);
        tmp.as_file().sync_all()
    })();
    // On an error `tmp` is dropped here, which deletes the temporary file.
    written.map_err(|e| AtomicError::new("write", path, e))?;
    tmp.persist(path)
        .map_err(|e| AtomicError::new("move into place", path, e.error))?;
    Ok(())
}

/// The files of one output folder, staged in a hidden folder inside it
/// (`.rodwear-staging-…`) and moved into place only when [`commit`](Self::commit) is called,
/// so an error (or a kill) before that leaves no partial output. Dropped without a commit,
/// the staging folder is removed. The staging folder's name holds the writer's pid
/// (`.rodwear-staging-<pid>-<random>`): a later [`OutputDir::new`] on the same folder removes
/// the staging folders of processes that are gone (killed before they could clean up; on
/// Linux, where `/proc/<pid>` tells), and nothing else.
pub struct OutputDir {
    out: PathBuf,
    staging: tempfile::TempDir,
    files: Vec<String>,
}

impl OutputDir {
    /// Prepare staging inside `out` (created if needed).
    pub fn new(out: &Path) -> Result<Self, AtomicError> {
        fs::create_dir_all(out).map_err(|e| AtomicError::new("create", out, e))?;
        remove_stale_staging(out);
        let staging = tempfile::Builder::new()
            .prefix(&format!("{STAGING_PREFIX}{}-", std::process::id()))
            .tempdir_in(out)
            .map_err(|e| AtomicError::new("create", out, e))?;
        Ok(OutputDir {
            out: out.to_path_buf(),
            staging,
            files: Vec::new(),
        })
    }

    /// The output folder.
    pub fn path(&self) -> &Path {
        &self.out
    }

    /// Stage one file (name relative to the output folder, no subfolders). Staging the same
    /// name again replaces its contents.
    pub fn write(&mut self, name: &str, contents: impl AsRef<[u8]>) -> Result<(), AtomicError> {
        let staged = self.staging.path().join(name);
        // The error names the file the user asked for; the staging folder is gone by then.
        fs::write(&staged, contents)
            .map_err(|e| AtomicError::new("write", &self.out.join(name), e))?;
        if !self.files.iter().any(|f| f == name) {
            self.files.push(name.to_string());
        }
        Ok(())
    }

    /// Move every staged file into place (each replacing an older file of that name), in the
    /// order they were staged; returns their paths.
    pub fn commit(self) -> Result<Vec<PathBuf>, AtomicError> {
        let mut written = Vec::with_capacity(self.files.len());
        for name in &self.files {
            let target = self.out.join(name);
            fs::rename(self.staging.path().join(name), &target)
                .map_err(|e| AtomicError::new("move into place", &target, e))?;
            written.push(target);
        }
        let staging = self.staging.path().to_path_buf();
        self.staging
            .close()
            .map_err(|e| AtomicError::new("remove", &staging, e))?;
        Ok(written)
    }
}

const STAGING_PREFIX: &str = ".rodwear-staging-";

/// The pid in a staging folder's name `.rodwear-staging-<pid>-<random>`, if it has that shape.
fn staging_pid(name: &str) -> Option<u32> {
    let rest = name.strip_prefix(STAGING_PREFIX)?;
    let (pid, random) = rest.split_once('-')?;
    if random.is_empty() || pid.is_empty() || !pid.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    pid.parse().ok()
}

/// Whether process `pid` is certainly gone: only where `/proc` is there to ask (Linux);
/// elsewhere every process counts as alive, so nothing is removed.
fn process_gone(pid: u32) -> bool {
    let proc_root = Path::new("/proc");
    cfg!(target_os = "linux")
        && pid != std::process::id()
        && proc_root.join("self").exists()
        && !proc_root.join(pid.to_string()).exists()
}

/// Remove the staging folders in `out` left by dead processes (best effort: a folder that
/// cannot be removed is left). Only real folders (not links) named as [`OutputDir`] names
/// them are touched.
fn remove_stale_staging(out: &Path) {
    let Ok(entries) = fs::read_dir(out) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(staging_pid) else {
            continue;
        };
        let is_dir = entry.file_type().is_ok_and(|t| t.is_dir());
        if is_dir && process_gone(pid) {
            let _ = fs::remove_dir_all(entry.path());
        }
    }
}

/// A folder built whole under a staging folder, then renamed into place by
/// [`commit`](Self::commit). Dropped without a commit, it is removed.
pub struct StagedDir {
    path: PathBuf,
    committed: bool,
}

impl StagedDir {
    /// A new, empty folder `staging/name` (`staging` is created if needed; a leftover folder
    /// of that name is removed first).
    pub fn new_in(staging: &Path, name: &str) -> Result<Self, AtomicError> {
        let path = staging.join(name);
        if path.exists() {
            fs::remove_dir_all(&path).map_err(|e| AtomicError::new("remove", &path, e))?;
        }
        fs::create_dir_all(&path).map_err(|e| AtomicError::new("create", &path, e))?;
        Ok(StagedDir {
            path,
            committed: false,
        })
    }

    /// Where to write the folder's files.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Rename the folder to `target`. An existing `target` is first moved into `trash` (a
    /// folder on the same file system, created if needed) and deleted there, so `target` is
    /// at every moment absent, the old folder or the new one, each whole.
    pub fn commit(mut self, target: &Path, trash: &Path) -> Result<(), AtomicError> {
        if target.exists() {
            remove_dir_via(target, trash)?;
        }
        fs::rename(&self.path, target)
            .map_err(|e| AtomicError::new("move into place", target, e))?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.path);
        }
    }
}

/// Remove the folder `dir` at once: rename it into `trash` (created if needed, on the same
/// file system), then delete it there. A failure to delete after the rename is ignored (the
/// trash is emptied later), a failure to rename is an error.
pub fn remove_dir_via(dir: &Path, trash: &Path) -> Result<(), AtomicError> {
    fs::create_dir_all(trash).map_err(|e| AtomicError::new("create", trash, e))?;
    let name = dir
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_else(|| "dir".into());
    let t = trash.join(name);
    if t.exists() {
        let _ = fs::remove_dir_all(&t);
    }
    fs::rename(dir, &t).map_err(|e| AtomicError::new("remove", dir, e))?;
    let _ = fs::remove_dir_all(&t);
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn output_dir_removes_staging_of_dead_processes_only() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        fs::create_dir_all(&out).unwrap();
        // A pid above the Linux maximum (4194304) is never alive.
        let dead = out.join(".rodwear-staging-99999999-abc123");
        fs::create_dir_all(dead.join("inner")).unwrap();
        fs::write(dead.join("inner/big.csv"), "partial").unwrap();
        let alive = out.join(format!(".rodwear-staging-{}-xyz", std::process::id()));
        fs::create_dir_all(&alive).unwrap();
        // Not the pattern: left alone.
        let other = [
            ".rodwear-staging-abc",
            ".rodwear-staging-99999999",
            "keep.csv",
        ];
        fs::create_dir_all(out.join(other[0])).unwrap();
        fs::create_dir_all(out.join(other[1])).unwrap();
        fs::write(out.join(other[2]), "x").unwrap();
        let mut o = OutputDir::new(&out).unwrap();
        o.write("summary.json", "{}").unwrap();
        o.commit().unwrap();
        let left = names(&out);
        let own = alive.file_name().unwrap().to_string_lossy().into_owned();
        if cfg!(target_os = "linux") {
            assert!(!dead.exists(), "stale staging folder left: {left:?}");
        }
        for keep in [own.as_str(), other[0], other[1], other[2], "summary.json"] {
            assert!(left.iter().any(|n| n == keep), "{keep} removed: {left:?}");
        }
        // Our own, committed staging folder is gone; nothing else appeared.
        assert_eq!(left.len(), if cfg!(target_os = "linux") { 5 } else { 6 });
    }

    #[test]
    fn staging_names_carry_the_pid() {
        let tmp = tempfile::tempdir().unwrap();
        let o = OutputDir::new(tmp.path()).unwrap();
        let n = names(tmp.path());
        assert_eq!(n.len(), 1);
        assert_eq!(staging_pid(&n[0]), Some(std::process::id()));
        drop(o);
        assert!(names(tmp.path()).is_empty());
        assert_eq!(staging_pid(".rodwear-staging-12-"), None);
        assert_eq!(staging_pid(".rodwear-staging--x"), None);
        assert_eq!(staging_pid(".rodwear-staging-1a-x"), None);
    }

    #[test]
    fn write_file_creates_and_replaces_whole() {
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("a.csv");
        write_file(&p, "first\n").unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "first\n");
        write_file(&p, b"second, longer\n").unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "second, longer\n");
        assert_eq!(names(tmp.path()), ["a.csv"]);
    }

    #[cfg(unix)]
    #[test]
    fn write_file_gives_the_permissions_of_fs_write() {
        use std::os::unix::fs::PermissionsExt;
        let tmp = tempfile::tempdir().unwrap();
        let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
        fs::write(&a, "x").unwrap();
        write_file(&b, "x").unwrap();
        let mode = |p: &Path| fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&a), mode(&b));
    }

    #[test]
    fn a_writer_error_leaves_the_old_file_and_no_temporary() {
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("t.csv");
        let err = write_file_with(&p, |w| {
            w.write_all(b"partial")?;
            Err(io::Error::other("disk on fire"))
        })
        .unwrap_err();
        assert!(err.to_string().contains("disk on fire"), "{err}");
        assert!(!p.exists());
        assert!(names(tmp.path()).is_empty(), "{:?}", names(tmp.path()));

        write_file(&p, "old").unwrap();
        let _ = write_file_with(&p, |w| {
            w.write_all(b"new but broken")?;
            Err(io::Error::other("no"))
        })
        .unwrap_err();
        assert_eq!(fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(names(tmp.path()), ["t.csv"]);
    }

    #[test]
    fn a_missing_folder_is_an_error_naming_the_file() {
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("no/such/folder/x.csv");
        let err = write_file(&p, "x").unwrap_err();
        assert_eq!(err.path, p);
        assert!(!p.exists());
    }

    #[cfg(unix)]
    #[test]
    fn a_read_only_folder_leaves_nothing() {
        use std::os::unix::fs::PermissionsExt;
        let tmp = tempfile::tempdir().unwrap();
        let ro = tmp.path().join("ro");
        fs::create_dir(&ro).unwrap();
        fs::write(ro.join("keep.csv"), "old").unwrap();
        fs::set_permissions(&ro, fs::Permissions::from_mode(0o555)).unwrap();
        // Root ignores permissions: then there is nothing to test.
        let probe = ro.join(".probe");
        if fs::write(&probe, "").is_ok() {
            let _ = fs::remove_file(&probe);
            fs::set_permissions(&ro, fs::Permissions::from_mode(0o755)).unwrap();
            return;
        }
        let err = write_file(&ro.join("keep.csv"), "new").unwrap_err();
        assert_eq!(err.action, "create");
        assert!(OutputDir::new(&ro).is_err());
        let listed = names(&ro);
        fs::set_permissions(&ro, fs::Permissions::from_mode(0o755)).unwrap();
        assert_eq!(listed, ["keep.csv"]);
        assert_eq!(fs::read_to_string(ro.join("keep.csv")).unwrap(), "old");
    }

    #[test]
    fn output_dir_dropped_without_commit_leaves_nothing() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        {
            let mut d = OutputDir::new(&out).unwrap();
            d.write("nodes.csv", "x").unwrap();
            d.write("summary.json", "{}").unwrap();
        }
        assert!(names(&out).is_empty(), "{:?}", names(&out));
    }

    #[test]
    fn output_dir_commit_moves_every_file_and_removes_staging() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        fs::create_dir(&out).unwrap();
        fs::write(out.join("nodes.csv"), "old").unwrap();
        fs::write(out.join("other.txt"), "kept").unwrap();
        let mut d = OutputDir::new(&out).unwrap();
        d.write("nodes.csv", "first").unwrap();
        d.write("nodes.csv", "new").unwrap();
        d.write("b.json", "{}").unwrap();
        // Nothing visible before the commit.
        assert_eq!(fs::read_to_string(out.join("nodes.csv")).unwrap(), "old");
        let written = d.commit().unwrap();
        assert_eq!(written, [out.join("nodes.csv"), out.join("b.json")]);
        assert_eq!(names(&out), ["b.json", "nodes.csv", "other.txt"]);
        assert_eq!(fs::read_to_string(out.join("nodes.csv")).unwrap(), "new");
    }

    #[test]
    fn staged_dir_replaces_the_old_folder_whole() {
        let tmp = tempfile::tempdir().unwrap();
        let (staging, trash) = (tmp.path().join(".staging"), tmp.path().join(".trash"));
        let target = tmp.path().join("runs/r1");
        fs::create_dir_all(&target).unwrap();
        fs::write(target.join("stale.csv"), "old").unwrap();
        let s = StagedDir::new_in(&staging, "r1").unwrap();
        fs::write(s.path().join("run.json"), "{}").unwrap();
        s.commit(&target, &trash).unwrap();
        assert_eq!(names(&target), ["run.json"]);
        assert!(names(&staging).is_empty());
        assert!(names(&trash).is_empty());
    }

    #[test]
    fn staged_dir_dropped_without_commit_is_removed() {
        let tmp = tempfile::tempdir().unwrap();
        let staging = tmp.path().join(".staging");
        {
            let s = StagedDir::new_in(&staging, "r1").unwrap();
            fs::write(s.path().join("half.csv"), "x").unwrap();
        }
        assert!(names(&staging).is_empty());
    }
}
