//! Numeric command-line flags: value parsers that refuse out-of-range values with the valid
//! range, and [`accept_negative_numbers`], which lets every numeric flag take a negative
//! value (`--cutoff-hz -5`) so that the range check, not clap's "use `-- -5`", answers.
//!
//! Every numeric flag of every subcommand names one of these parsers in `value_parser`;
//! clap then reports `invalid value '-5' for '--cutoff-hz <CUTOFF_HZ>': -5 is out of range:
//! a finite number > 0 is needed`. A test in `main.rs` walks every subcommand and checks it.
use grainwave_signal::SignalError;
use std::any::TypeId;
use std::path::Path;

/// A flag (or argument) of the command line that cannot be used. The message starts with the
/// flag as the user typed it, with no internal code in front.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("{flag}: {message}")]
pub struct FlagError {
    /// the flag, e.g. `--channels`
    pub flag: String,
    /// what is wrong
    pub message: String,
    /// what would be valid
    #[help]
    pub help: Option<String>,
}

/// A [`FlagError`] as a report.
pub fn flag_err(flag: &str, message: impl Into<String>, help: &str) -> miette::Report {
    FlagError {
        flag: flag.to_string(),
        message: message.into(),
        help: Some(help.to_string()),
    }
    .into()
}

/// The path the signal crate's configuration checks are given for flags.
pub const COMMAND_LINE: &str = "command line";

/// A configuration error found after the flags were applied (`validate(COMMAND_LINE, ..)`),
/// re-labelled with the flag that sets the key (`flags`: key → flag); other errors pass.
pub fn config_to_flag(e: SignalError, flags: &[(&str, &str)]) -> miette::Report {
    match e {
        SignalError::Config {
            at,
            key,
            message,
            help,
        } if at.path == Path::new(COMMAND_LINE) => {
            let flag = flags
                .iter()
                .find(|(k, _)| *k == key)
                .map(|(_, f)| f.to_string())
                .unwrap_or_else(|| format!("`{key}`"));
            FlagError { flag, message, help }.into()
        }
        e => e.into(),
    }
}

/// The value types of numeric flags.
fn is_numeric(id: &clap::builder::ValueParser) -> bool {
    let t = id.type_id();
    [
        TypeId::of::<f64>(),
        TypeId::of::<usize>(),
        TypeId::of::<u64>(),
        TypeId::of::<u32>(),
        TypeId::of::<u8>(),
        TypeId::of::<i64>(),
    ]
    .iter()
    .any(|x| t == *x)
}

/// True when `arg` takes a number (or a list of numbers).
pub fn is_numeric_arg(arg: &clap::Arg) -> bool {
    !arg.is_positional() && arg.get_action().takes_values() && is_numeric(arg.get_value_parser())
}

/// Lets every numeric flag of `cmd` and of its subcommands take negative values (and
/// comma-separated lists that start with one, `--view -1,1,0,2`).
pub fn accept_negative_numbers(cmd: clap::Command) -> clap::Command {
    cmd.mut_args(|a| {
        if !is_numeric_arg(&a) {
            return a;
        }
        let list = a.get_value_delimiter().is_some();
        a.allow_negative_numbers(true).allow_hyphen_values(list)
    })
    .mut_subcommands(accept_negative_numbers)
}

fn out_of_range(s: &str, range: &str) -> String {
    format!("{s} is out of range: {range} is needed")
}

fn float(s: &str, range: &str, ok: impl Fn(f64) -> bool) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && ok(v) => Ok(v),
        _ => Err(out_of_range(s, range)),
    }
}

fn integer(s: &str, range: &str, ok: impl Fn(i128) -> bool) -> Result<i128, String> {
    let t = s.trim();
    let v = t.parse::<i128>().ok().or_else(|| {
        // `1e3` and `5.0` are integers too
        t.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && v.fract() == 0.0 && v.abs() < 1e30)
            .map(|v| v as i128)
    });
    match v {
        Some(v) if ok(v) => Ok(v),
        _ => Err(out_of_range(s, range)),
    }
}

/// A finite number > 0.
pub fn positive(s: &str) -> Result<f64, String> {
    float(s, "a finite number > 0", |v| v > 0.0)
}

/// A finite number ≥ 0.
pub fn non_negative(s: &str) -> Result<f64, String> {
    float(s, "a finite number ≥ 0", |v| v >= 0.0)
}

/// Any finite number (negative ones included).
pub fn finite(s: &str) -> Result<f64, String> {
    float(s, "a finite number", |_| true)
}

/// A number with 0 < x < 1.
pub fn open_fraction(s: &str) -> Result<f64, String> {
    float(s, "a number with 0 < x < 1", |v| v > 0.0 && v < 1.0)
}

/// A number with 0 < x ≤ 1.
pub fn fraction(s: &str) -> Result<f64, String> {
    float(s, "a number with 0 < x ≤ 1", |v| v > 0.0 && v <= 1.0)
}

/// A Poisson ratio, −1 < ν < 0.5.
pub fn poisson_ratio(s: &str) -> Result<f64, String> {
    float(s, "a Poisson ratio with -1 < ν < 0.5", |v| v > -1.0 && v < 0.5)
}

/// Sizes the process's thread pool (`--threads N`; `None`: all cores) before any work.
pub fn use_threads(threads: Option<usize>) -> miette::Result<()> {
    if let Some(n) = threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| miette::miette!("--threads {n}: cannot start the threads: {e}"))?;
    }
    Ok(())
}

/// An integer ≥ 1.
pub fn count(s: &str) -> Result<usize, String> {
    const R: &str = "an integer ≥ 1";
    integer(s, R, |v| v >= 1 && v <= usize::MAX as i128).map(|v| v as usize)
}

/// An integer ≥ 2.
pub fn count2(s: &str) -> Result<usize, String> {
    const R: &str = "an integer ≥ 2";
    integer(s, R, |v| v >= 2 && v <= usize::MAX as i128).map(|v| v as usize)
}

/// An integer ≥ 0.
pub fn index(s: &str) -> Result<usize, String> {
    const R: &str = "an integer ≥ 0";
    integer(s, R, |v| v >= 0 && v <= usize::MAX as i128).map(|v| v as usize)
}

/// An integer ≥ 1 (64-bit).
pub fn count_u64(s: &str) -> Result<u64, String> {
    integer(s, "an integer ≥ 1", |v| v >= 1 && v <= u64::MAX as i128).map(|v| v as u64)
}

/// An integer ≥ 0 (64-bit), e.g. a seed or milliseconds.
pub fn natural_u64(s: &str) -> Result<u64, String> {
    integer(s, "an integer ≥ 0", |v| v >= 0 && v <= u64::MAX as i128).map(|v| v as u64)
}

/// An integer ≥ 1 (32-bit).
pub fn count_u32(s: &str) -> Result<u32, String> {
    integer(s, "an integer ≥ 1", |v| v >= 1 && v <= u32::MAX as i128).map(|v| v as u32)
}

/// Any integer (frame indices relative to a trigger may be negative).
pub fn int(s: &str) -> Result<i64, String> {
    integer(s, "an integer", |v| {
        v >= i64::MIN as i128 && v <= i64::MAX as i128
    })
    .map(|v| v as i64)
}

/// A PNG bit depth, 8 or 16.
pub fn bit_depth(s: &str) -> Result<u8, String> {
    integer(s, "8 or 16", |v| v == 8 || v == 16).map(|v| v as u8)
}

/// A Butterworth filter order, 1 to 24.
pub fn filter_order(s: &str) -> Result<usize, String> {
    integer(s, "an order from 1 to 24", |v| (1..=24).contains(&v)).map(|v| v as usize)
}

/// For the test in `main.rs`: every numeric flag below `root` that lets a negative value
/// reach clap's "unexpected argument", or takes NaN, infinity or an unparsable value
/// without a message naming the flag and the valid range. Empty when all is well.
#[cfg(test)]
pub fn check_all(root: &clap::Command) -> Vec<String> {
    let mut problems = Vec::new();
    let mut seen = 0;
    walk(
        root,
        root,
        &mut vec![root.get_name().to_string()],
        &mut problems,
        &mut seen,
    );
    if seen < 50 {
        problems.push(format!("only {seen} numeric flags found; the walk is broken"));
    }
    problems
}

#[cfg(test)]
fn walk(
    root: &clap::Command,
    cmd: &clap::Command,
    path: &mut Vec<String>,
    problems: &mut Vec<String>,
    seen: &mut usize,
) {
    use clap::error::ErrorKind;
    for a in cmd.get_arguments().filter(|a| is_numeric_arg(a)) {
        *seen += 1;
        let flag = format!("--{}", a.get_long().unwrap_or("?"));
        let at = format!("{} {flag}", path.join(" "));
        let negative = if a.get_value_delimiter().is_some() {
            "-1,2"
        } else {
            "-1"
        };
        for (value, must_refuse) in [(negative, false), ("nan", true), ("1e999", true), ("x", true)] {
            let mut argv = path.clone();
            argv.push(flag.clone());
            argv.push(value.to_string());
            let kind_msg = match root.clone().try_get_matches_from(argv) {
                Ok(_) => None,
                Err(e) => Some((e.kind(), e.to_string())),
            };
            match kind_msg {
                Some((ErrorKind::ValueValidation, m)) if !(m.contains(&flag) && m.contains("is needed")) => {
                    problems.push(format!("{at} {value}: no range in `{}`", m.trim()));
                }
                Some((ErrorKind::ValueValidation, _)) => {}
                Some((ErrorKind::UnknownArgument, m)) => {
                    problems.push(format!("{at} {value}: `{}`", m.trim()));
                }
                _ if must_refuse => problems.push(format!("{at} {value}: accepted")),
                _ => {}
            }
        }
    }
    for sub in cmd.get_subcommands() {
        path.push(sub.get_name().to_string());
        walk(root, sub, path, problems, seen);
        path.pop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges() {
        assert_eq!(positive("2e-4"), Ok(2e-4));
        let e = positive("-1").unwrap_err();
        assert!(e.contains("-1") && e.contains("> 0"), "{e}");
        assert!(positive("nan").is_err() && positive("inf").is_err() && positive("x").is_err());
        assert_eq!(finite("-5"), Ok(-5.0));
        assert_eq!(count("1e3"), Ok(1000));
        assert!(count("0").unwrap_err().contains("≥ 1"));
        assert!(count("-1").is_err() && count("1.5").is_err());
        assert_eq!(index("0"), Ok(0));
        assert_eq!(int("-7"), Ok(-7));
        assert!(bit_depth("12").is_err());
        assert!(poisson_ratio("0.5").is_err());
        assert_eq!(filter_order("4"), Ok(4));
    }
}
