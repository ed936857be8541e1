//! Slurm: the `sweep.sbatch` job-array script, submitting it with `sbatch`, and reading the
//! queue with `squeue`.
//!
//! Each array task runs `grainwave sweep --variant $SLURM_ARRAY_TASK_ID --threads
//! $SLURM_CPUS_PER_TASK DIR`, through `exec`, so that the SIGTERM Slurm sends at the time
//! limit reaches grainwave, which removes its unfinished output (the checkpoint stays).
use crate::RunError;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The job-array script's file name inside a sweep folder.
pub const SCRIPT_FILE: &str = "sweep.sbatch";

/// The `#SBATCH` settings of a sweep.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SlurmOptions {
    /// `--partition`
    pub partition: Option<String>,
    /// `--time` (Slurm's forms: `MM`, `MM:SS`, `HH:MM:SS`, `D-HH`, `D-HH:MM`, `D-HH:MM:SS`)
    pub time: Option<String>,
    /// `--cpus-per-task`: the threads each variant runs on
    pub cpus_per_task: usize,
    /// at most this many array tasks at once (`%M`)
    pub max_parallel: Option<usize>,
    /// extra `#SBATCH` lines (accounts, QoS), checked by [`extra_lines`]
    pub extra: Vec<String>,
    /// the grainwave binary the tasks run (the script lets `$GRAINWAVE` override it)
    pub binary: PathBuf,
}

fn bad(path: &Path, message: String, help: &str) -> RunError {
    RunError::Sweep {
        path: path.to_path_buf(),
        message,
        help: help.to_string(),
    }
}

/// Checks a Slurm time limit: `MM`, `MM:SS`, `HH:MM:SS`, `D-HH`, `D-HH:MM`, `D-HH:MM:SS`.
pub fn check_time(t: &str) -> Result<(), String> {
    let digits = |s: &str| !s.is_empty() && s.len() <= 4 && s.chars().all(|c| c.is_ascii_digit());
    let ok = match t.split_once('-') {
        Some((d, rest)) => {
            digits(d) && {
                let p: Vec<&str> = rest.split(':').collect();
                (1..=3).contains(&p.len()) && p.iter().all(|s| digits(s))
            }
        }
        None => {
            let p: Vec<&str> = t.split(':').collect();
            (1..=3).contains(&p.len()) && p.iter().all(|s| digits(s))
        }
    };
    if ok {
        Ok(())
    } else {
        Err(format!(
            "--time {t}: not a Slurm time limit; use MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS (e.g. 02:00:00)"
        ))
    }
}

/// The `#SBATCH` lines of an `--sbatch-extra` file: `#SBATCH` lines, comments and blank
/// lines; anything else (a command, `--array` or `--output`, which the script sets) is an
/// error naming the line.
pub fn extra_lines(file: &Path) -> Result<Vec<String>, RunError> {
    let text = std::fs::read_to_string(file).map_err(|e| {
        bad(
            file,
            format!("cannot read the --sbatch-extra file: {e}"),
            "give a text file of #SBATCH lines, e.g. `#SBATCH --account=granular`",
        )
    })?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || (l.starts_with('#') && !l.starts_with("#SBATCH")) {
            continue;
        }
        let Some(opt) = l.strip_prefix("#SBATCH") else {
            return Err(bad(
                file,
                format!("line {}: `{l}` is not an #SBATCH line", i + 1),
                "the file holds only #SBATCH lines (e.g. `#SBATCH --account=granular`, `#SBATCH --qos=long`); set up modules in the site's profile or with $GRAINWAVE",
            ));
        };
        let opt = opt.trim();
        for own in [
            "--array",
            "-a",
            "--output",
            "-o",
            "--chdir",
            "-D",
            "--cpus-per-task",
            "-c",
        ] {
            if opt == own || opt.starts_with(&format!("{own}=")) || opt.starts_with(&format!("{own} ")) {
                return Err(bad(
                    file,
                    format!("line {}: `{l}` sets {own}, which grainwave writes itself", i + 1),
                    "use --max-parallel for the array's throttle and --cpus-per-task for threads",
                ));
            }
        }
        out.push(format!("#SBATCH {opt}"));
    }
    Ok(out)
}

/// Single-quotes `s` for the shell.
fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// The `--array` value for `indices` (ranges joined: `0-3,7,9-11`) with the throttle.
pub fn array_spec(indices: &[usize], max_parallel: Option<usize>) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < indices.len() {
        let mut j = i;
        while j + 1 < indices.len() && indices[j + 1] == indices[j] + 1 {
            j += 1;
        }
        parts.push(if j > i {
            format!("{}-{}", indices[i], indices[j])
        } else {
            indices[i].to_string()
        });
        i = j + 1;
    }
    let mut s = parts.join(",");
    if let Some(m) = max_parallel {
        s.push_str(&format!("%{m}"));
    }
    s
}

/// The job-array script for a sweep folder `dir` (absolute) of `n` variants.
pub fn script(dir: &Path, name: &str, n: usize, o: &SlurmOptions) -> String {
    let d = dir.display().to_string();
    let all: Vec<usize> = (0..n).collect();
    let mut s = String::from("#!/bin/bash\n");
    s.push_str(&format!(
        "# grainwave sweep of {name}: {n} variants, one array task each (written by grainwave {}).\n\
         # Submit with `sbatch {d}/{SCRIPT_FILE}` (or `grainwave sweep ... --slurm --submit`); each task\n\
         # runs one variant of manifest.json, skips it when its summary exists, and resumes from\n\
         # checkpoints/ when one is there. `grainwave sweep status {d}` follows it;\n\
         # `grainwave sweep collect {d}` writes sweep.csv and the plots.\n",
        env!("CARGO_PKG_VERSION")
    ));
    let job = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect::<String>();
    s.push_str(&format!("#SBATCH --job-name=grainwave-{job}\n"));
    s.push_str(&format!("#SBATCH --array={}\n", array_spec(&all, o.max_parallel)));
    s.push_str(&format!("#SBATCH --cpus-per-task={}\n", o.cpus_per_task.max(1)));
    s.push_str("#SBATCH --ntasks=1\n");
    if let Some(t) = &o.time {
        s.push_str(&format!("#SBATCH --time={t}\n"));
    }
    if let Some(p) = &o.partition {
        s.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    s.push_str(&format!("#SBATCH --output={d}/logs/%A_%a.out\n"));
    s.push_str(&format!("#SBATCH --chdir={d}\n"));
    for l in &o.extra {
        s.push_str(l);
        s.push('\n');
    }
    s.push_str("set -euo pipefail\n");
    s.push_str(&format!(
        "GRAINWAVE=\"${{GRAINWAVE:-{}}}\"\n",
        o.binary.display().to_string().replace('"', "\\\"")
    ));
    s.push_str(&format!(
        "exec \"$GRAINWAVE\" sweep --variant \"$SLURM_ARRAY_TASK_ID\" --threads \"${{SLURM_CPUS_PER_TASK:-1}}\" {}\n",
        quote(&d)
    ));
    s
}

/// Whether `program` is on the PATH.
pub fn on_path(program: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|paths| {
        std::env::split_paths(&paths).any(|p| {
            let f = p.join(program);
            f.is_file()
                && std::fs::metadata(&f).is_ok_and(|m| {
                    use std::os::unix::fs::PermissionsExt;
                    m.permissions().mode() & 0o111 != 0
                })
        })
    })
}

/// Submits `DIR/sweep.sbatch` for the array `spec` with `sbatch --parsable`; returns the
/// job id.
pub fn submit(dir: &Path, spec: &str) -> Result<String, RunError> {
    let script = dir.join(SCRIPT_FILE);
    let out = Command::new("sbatch")
        .arg("--parsable")
        .arg(format!("--array={spec}"))
        .arg(&script)
        .current_dir(dir)
        .output()
        .map_err(|e| {
            bad(
                &script,
                format!("cannot start sbatch: {e}"),
                "submit the script where Slurm is: sbatch DIR/sweep.sbatch",
            )
        })?;
    if !out.status.success() {
        return Err(bad(
            &script,
            format!(
                "sbatch refused the job: {}",
                String::from_utf8_lossy(&out.stderr).trim()
            ),
            "check --partition, --time and the --sbatch-extra lines against the site's limits (sinfo, scontrol show partition)",
        ));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let id = text.trim().split(';').next().unwrap_or("").trim().to_string();
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        return Err(bad(
            &script,
            format!("sbatch printed `{}`, not a job id", text.trim()),
            "run sbatch --parsable by hand to see what the site's sbatch prints",
        ));
    }
    Ok(id)
}

/// A task's state in the queue: Slurm's compact code (`PD`, `R`, `CG`, ...).
pub type QueueState = String;

/// The queued and running array tasks of the sweep in `dir` (absolute) by task index, from
/// `squeue`: the jobs in `jobs`, and any job whose working folder is `dir` (the script's
/// `--chdir`, so that a script submitted by hand is found too); `None` when squeue is
/// missing or fails (no cluster here).
pub fn queue(dir: &Path, jobs: &[String]) -> Option<BTreeMap<usize, (String, QueueState)>> {
    if !on_path("squeue") {
        return None;
    }
    let out = Command::new("squeue")
        .args(["-h", "-r", "-o", "%F|%K|%t|%Z"])
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let mut map = BTreeMap::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let p: Vec<&str> = line.trim().splitn(4, '|').collect();
        if p.len() != 4 || !(jobs.iter().any(|j| j == p[0]) || Path::new(p[3]) == dir) {
            continue;
        }
        if let Ok(k) = p[1].parse::<usize>() {
            map.insert(k, (p[0].to_string(), p[2].to_string()));
        }
    }
    Some(map)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn array_specs_join_ranges_and_times_follow_slurm() {
        assert_eq!(array_spec(&[0, 1, 2, 3], Some(2)), "0-3%2");
        assert_eq!(array_spec(&[1, 4, 5, 6, 9], None), "1,4-6,9");
        for ok in ["30", "30:00", "02:00:00", "1-12", "1-12:30", "2-00:00:00"] {
            assert!(check_time(ok).is_ok(), "{ok}");
        }
        for no in ["", "2h", "1:2:3:4", "-1", "1-", "a:00"] {
            assert!(check_time(no).is_err(), "{no}");
        }
    }

    #[test]
    fn extra_lines_accept_sbatch_lines_and_name_the_bad_one() {
        let d = tempfile::tempdir().unwrap();
        let f = d.path().join("site.sbatch");
        std::fs::write(
            &f,
            "# our site\n#SBATCH --account=granular\n\n#SBATCH --qos=long\n",
        )
        .unwrap();
        assert_eq!(
            extra_lines(&f).unwrap(),
            vec!["#SBATCH --account=granular", "#SBATCH --qos=long"]
        );
        std::fs::write(&f, "#SBATCH --account=g\nmodule load gcc\n").unwrap();
        let e = extra_lines(&f).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("module load gcc"), "{e}");
        std::fs::write(&f, "#SBATCH --array=0-9\n").unwrap();
        let e = extra_lines(&f).unwrap_err().to_string();
        assert!(e.contains("--array"), "{e}");
    }
}
