//! Output sets written as a whole (docs/cli.md § "Limits and failure behaviour").
//!
//! [`write_set`] renders nothing itself: it takes the finished bytes of every file, writes
//! them into a *fresh* temporary directory created in the target's parent (unpredictable
//! name, created exclusively with mode 0700, so a planted file or symlink makes the creation
//! fail instead of being followed), syncs them, and only then publishes them:
//!
//! - target missing → the temporary directory is renamed to the target (one atomic step);
//! - target holds only files lob writes ([`crate::output::RUN_FILES`]) → the old directory is
//!   renamed aside, the new one renamed in, the old one removed: the set is replaced whole;
//! - target holds other files → refused unless `--force`; with `--force` each new file is
//!   renamed into the target (every file already complete on disk, so a full disk cannot
//!   leave old and new files mixed; other files are left alone);
//! - target is a symbolic link or not a directory → refused.
//!
//! Before it is published the directory gets the mode a directory made by the user would
//! have (0777 less the umask, e.g. 0755). On any error before publishing, the temporary
//! directory is removed and the target is untouched; a writer that loses a race with
//! another publishing the same directory says so.

use std::hash::{BuildHasher, Hasher};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, Once};

/// The temporary directories being staged now. An interrupt (SIGINT, SIGTERM, SIGHUP)
/// while one exists removes them all and ends the process with exit 130, so no
/// `.DIR.lob-new-*` is left behind; publishing holds the lock, so an interrupt then waits
/// until the set is published whole (or not at all).
static STAGING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn staging() -> MutexGuard<'static, Vec<PathBuf>> {
    STAGING.lock().unwrap_or_else(|e| e.into_inner())
}

/// Installs the interrupt handler that cleans up [`STAGING`], once, when the first set is
/// staged (a process that already has a handler — `live` — keeps its own).
fn clean_up_on_interrupt() {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            let dirs = staging();
            for d in dirs.iter() {
                let _ = std::fs::remove_dir_all(d);
            }
            std::process::exit(130);
        });
    });
}

/// A pause after the first staged file, from `LOB_TEST_STAGING_PAUSE_MS` (tests only: it
/// lets a test interrupt a write half-way).
fn test_pause() {
    if let Some(ms) = std::env::var("LOB_TEST_STAGING_PAUSE_MS")
        .ok()
        .and_then(|v| v.parse::<u64>().ok())
    {
        std::thread::sleep(std::time::Duration::from_millis(ms.min(60_000)));
    }
}

/// A file could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {path}: {source}")]
pub struct WriteError {
    /// The path.
    pub path: String,
    /// The I/O error.
    #[source]
    pub source: std::io::Error,
}

fn err(path: &Path) -> impl Fn(std::io::Error) -> WriteError + '_ {
    move |source| WriteError {
        path: path.display().to_string(),
        source,
    }
}

fn refuse(path: &Path, msg: String) -> WriteError {
    WriteError {
        path: path.display().to_string(),
        source: std::io::Error::other(msg),
    }
}

/// 128 unpredictable bits as hex (std's `RandomState` keys come from the OS's randomness).
fn random_suffix() -> String {
    let mut out = String::new();
    for salt in 0..2u64 {
        let mut h = std::collections::hash_map::RandomState::new().build_hasher();
        h.write_u64(salt);
        h.write_u32(std::process::id());
        if let Ok(t) = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH) {
            h.write_u128(t.as_nanos());
        }
        out.push_str(&format!("{:016x}", h.finish()));
    }
    out
}

/// Creates a fresh private directory `.{stem}.{tag}-{random}` in `parent`.
fn fresh_dir(parent: &Path, stem: &str, tag: &str) -> Result<PathBuf, WriteError> {
    let mut last = None;
    for _ in 0..8 {
        let p = parent.join(format!(".{stem}.{tag}-{}", random_suffix()));
        let mut b = std::fs::DirBuilder::new();
        #[cfg(unix)]
        std::os::unix::fs::DirBuilderExt::mode(&mut b, 0o700);
        match b.create(&p) {
            Ok(()) => return Ok(p),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(err(&p)(e)),
        }
    }
    Err(err(parent)(last.unwrap_or_else(|| {
        std::io::Error::other("no fresh temporary name")
    })))
}

/// Gives the private directory `dir` the mode a directory made by this process would have
/// (0777 less the umask, e.g. 0755), before it is published under the user's name: the
/// mode of a fresh directory made inside it, which is then removed.
fn give_usual_mode(dir: &Path) -> Result<(), WriteError> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let probe = dir.join(".lob-mode");
        std::fs::create_dir(&probe).map_err(err(&probe))?;
        let mode = std::fs::metadata(&probe)
            .map_err(err(&probe))?
            .permissions()
            .mode()
            & 0o777;
        std::fs::remove_dir(&probe).map_err(err(&probe))?;
        std::fs::set_permissions(dir, std::fs::Permissions::from_mode(mode)).map_err(err(dir))?;
    }
    #[cfg(not(unix))]
    let _ = dir;
    Ok(())
}

fn write_new(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let mut f = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)
        .map_err(err(path))?;
    f.write_all(bytes).map_err(err(path))?;
    f.sync_all().map_err(err(path))
}

/// Writes `files` (name, bytes) as one set into `dir`; returns the published paths in order.
/// `owned` names the files lob writes into such a directory; `force` allows publishing into
/// a directory that holds other files too.
pub fn write_set(
    dir: &Path,
    files: &[(&str, Vec<u8>)],
    owned: &[&str],
    force: bool,
) -> Result<Vec<PathBuf>, WriteError> {
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let stem = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| refuse(dir, "an output directory needs a name".to_string()))?;
    // What is there now (never following a symlink).
    let existing = match std::fs::symlink_metadata(dir) {
        Ok(m) if m.file_type().is_symlink() => {
            return Err(refuse(
                dir,
                "is a symbolic link; give the directory itself".to_string(),
            ))
        }
        Ok(m) if !m.is_dir() => return Err(refuse(dir, "exists and is not a directory".into())),
        Ok(_) => {
            let mut foreign = Vec::new();
            for e in std::fs::read_dir(dir).map_err(err(dir))? {
                let e = e.map_err(err(dir))?;
                let name = e.file_name().to_string_lossy().into_owned();
                let is_file = e.file_type().map(|t| t.is_file()).unwrap_or(false);
                if !(is_file && owned.contains(&name.as_str())) {
                    foreign.push(name);
                }
            }
            foreign.sort();
            Some(foreign)
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(err(dir)(e)),
    };
    if let Some(foreign) = &existing {
        if !foreign.is_empty() && !force {
            let shown: Vec<&str> = foreign.iter().take(5).map(String::as_str).collect();
            return Err(refuse(
                dir,
                format!(
                    "holds {} file(s) lob did not write ({}{}); pass --force to write into it anyway, or choose an empty directory",
                    foreign.len(),
                    shown.join(", "),
                    if foreign.len() > 5 { ", …" } else { "" }
                ),
            ));
        }
    }
    std::fs::create_dir_all(&parent).map_err(err(&parent))?;
    clean_up_on_interrupt();
    let tmp = {
        let mut dirs = staging();
        let tmp = fresh_dir(&parent, &stem, "lob-new")?;
        dirs.push(tmp.clone());
        tmp
    };
    let staged = (|| {
        for (i, (name, bytes)) in files.iter().enumerate() {
            write_new(&tmp.join(name), bytes)?;
            if i == 0 {
                test_pause();
            }
        }
        Ok::<(), WriteError>(())
    })();
    // From here to the end the interrupt handler waits: the set is published whole or
    // removed.
    let mut dirs = staging();
    dirs.retain(|d| d != &tmp);
    let staged = staged.and_then(|()| give_usual_mode(&tmp));
    if let Err(e) = staged {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e);
    }
    let published = match existing {
        None => std::fs::rename(&tmp, dir).map_err(err(dir)),
        Some(foreign) if foreign.is_empty() => swap(&parent, &stem, &tmp, dir),
        Some(_) => {
            // --force: every file is complete on disk; renames need no space.
            let r = files.iter().try_for_each(|(name, _)| {
                std::fs::rename(tmp.join(name), dir.join(name)).map_err(err(&dir.join(name)))
            });
            let _ = std::fs::remove_dir_all(&tmp);
            r
        }
    };
    if published.is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    published.map_err(|e| match e.source.kind() {
        // Another writer published `dir` between the look at it and the rename.
        std::io::ErrorKind::DirectoryNotEmpty | std::io::ErrorKind::AlreadyExists => refuse(
            dir,
            "was written by another process at the same time: its set is in place and this one was not published; run again to replace it".to_string(),
        ),
        _ => e,
    })?;
    Ok(files.iter().map(|(name, _)| dir.join(name)).collect())
}

/// Replaces the directory `dir` (lob's files only) by `new` as a whole.
fn swap(parent: &Path, stem: &str, new: &Path, dir: &Path) -> Result<(), WriteError> {
    let old = fresh_dir(parent, stem, "lob-old")?;
    // `old` is an empty directory we own: rename(dir, old) replaces it.
    std::fs::rename(dir, &old).map_err(err(dir))?;
    if let Err(e) = std::fs::rename(new, dir) {
        let _ = std::fs::rename(&old, dir);
        return Err(err(dir)(e));
    }
    let _ = std::fs::remove_dir_all(&old);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::write_set;

    const OWNED: [&str; 2] = ["a.txt", "b.txt"];

    fn set(a: &str, b: &str) -> Vec<(&'static str, Vec<u8>)> {
        vec![("a.txt", a.into()), ("b.txt", b.into())]
    }

    fn names(dir: &std::path::Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn creates_then_replaces_the_whole_set_without_leftovers() {
        let root = tempfile::tempdir().unwrap();
        let out = root.path().join("out");
        write_set(&out, &set("1", "2"), &OWNED, false).unwrap();
        write_set(&out, &set("3", "4"), &OWNED, false).unwrap();
        assert_eq!(std::fs::read_to_string(out.join("a.txt")).unwrap(), "3");
        assert_eq!(std::fs::read_to_string(out.join("b.txt")).unwrap(), "4");
        assert_eq!(names(root.path()), ["out"], "no temporary directories left");
        assert_eq!(names(&out), ["a.txt", "b.txt"]);
    }

    #[test]
    fn foreign_files_need_force_and_are_kept() {
        let root = tempfile::tempdir().unwrap();
        let out = root.path().join("out");
        std::fs::create_dir(&out).unwrap();
        std::fs::write(out.join("notes.md"), "mine").unwrap();
        let e = write_set(&out, &set("1", "2"), &OWNED, false).unwrap_err();
        assert!(e.to_string().contains("--force"), "{e}");
        assert!(e.to_string().contains("notes.md"), "{e}");
        assert_eq!(names(&out), ["notes.md"], "refused: nothing written");
        write_set(&out, &set("1", "2"), &OWNED, true).unwrap();
        assert_eq!(names(&out), ["a.txt", "b.txt", "notes.md"]);
        assert_eq!(names(root.path()), ["out"]);
    }

    #[cfg(unix)]
    #[test]
    fn a_symlinked_target_is_refused_and_its_victim_untouched() {
        let root = tempfile::tempdir().unwrap();
        let victim = root.path().join("victim");
        std::fs::create_dir(&victim).unwrap();
        std::fs::write(victim.join("a.txt"), "precious").unwrap();
        let out = root.path().join("out");
        std::os::unix::fs::symlink(&victim, &out).unwrap();
        let e = write_set(&out, &set("1", "2"), &OWNED, true).unwrap_err();
        assert!(e.to_string().contains("symbolic link"), "{e}");
        assert_eq!(
            std::fs::read_to_string(victim.join("a.txt")).unwrap(),
            "precious"
        );
    }

    #[cfg(unix)]
    #[test]
    fn the_published_directory_has_the_usual_mode() {
        use std::os::unix::fs::PermissionsExt;
        let root = tempfile::tempdir().unwrap();
        let usual = root.path().join("usual");
        std::fs::create_dir(&usual).unwrap();
        let want = std::fs::metadata(&usual).unwrap().permissions().mode() & 0o777;
        let out = root.path().join("out");
        write_set(&out, &set("1", "2"), &OWNED, false).unwrap();
        let got = std::fs::metadata(&out).unwrap().permissions().mode() & 0o777;
        assert_eq!(got, want, "{got:o} != {want:o}");
        assert_eq!(names(&out), ["a.txt", "b.txt"], "no probe left");
    }

    #[test]
    fn concurrent_writers_of_one_directory_lose_with_a_clear_message() {
        let root = tempfile::tempdir().unwrap();
        let out = root.path().join("out");
        for _ in 0..20 {
            let _ = std::fs::remove_dir_all(&out);
            let errors: Vec<String> = std::thread::scope(|s| {
                let hs: Vec<_> = (0..6)
                    .map(|_| s.spawn(|| write_set(&out, &set("1", "2"), &OWNED, false)))
                    .collect();
                hs.into_iter()
                    .filter_map(|h| h.join().unwrap().err().map(|e| e.to_string()))
                    .collect()
            });
            assert!(errors.len() < 6, "someone published");
            for e in &errors {
                assert!(!e.contains("os error"), "{e}");
                assert!(e.contains("at the same time"), "{e}");
            }
            assert_eq!(names(&out), ["a.txt", "b.txt"]);
            assert_eq!(names(root.path()), ["out"], "no temporary directories left");
        }
    }

    #[test]
    fn temporary_names_are_unpredictable() {
        let a = super::random_suffix();
        let b = super::random_suffix();
        assert_eq!(a.len(), 32);
        assert_ne!(a, b);
    }

    #[test]
    fn a_failed_write_leaves_the_old_set_untouched() {
        let root = tempfile::tempdir().unwrap();
        let out = root.path().join("out");
        write_set(&out, &set("1", "2"), &OWNED, false).unwrap();
        // A file name the file system refuses makes staging fail part-way.
        let bad = vec![
            ("a.txt", b"new".to_vec()),
            ("no/such/dir.txt", b"x".to_vec()),
        ];
        assert!(write_set(&out, &bad, &OWNED, false).is_err());
        assert_eq!(std::fs::read_to_string(out.join("a.txt")).unwrap(), "1");
        assert_eq!(names(root.path()), ["out"], "temporary directory removed");
    }
}
