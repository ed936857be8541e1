//! Scenario errors: they name the file, line and key (or the `--set` that caused them) and
//! say what would be valid.
use miette::{NamedSource, SourceSpan};

/// Something wrong with a scenario.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("{location}: {message}")]
#[diagnostic(code(grainwave::scenario))]
pub struct ScenarioError {
    /// `file:line:column`, `file` or `--set KEY=VALUE`
    pub location: String,
    /// the key path, when known
    pub key: Option<String>,
    /// what is wrong and what is valid
    pub message: String,
    /// the file text, for the snippet
    #[source_code]
    pub src: Option<NamedSource<String>>,
    /// where in the file
    #[label("here")]
    pub span: Option<SourceSpan>,
    /// a hint
    #[help]
    pub help: Option<String>,
}

impl ScenarioError {
    /// An error in file `name` (text `text`) at byte `span`.
    pub fn in_file(
        name: &str,
        text: &str,
        span: Option<std::ops::Range<usize>>,
        key: Option<String>,
        message: String,
    ) -> Self {
        let location = match &span {
            Some(s) => {
                let (line, col) = line_col(text, s.start);
                format!("{name}:{line}:{col}")
            }
            None => name.to_string(),
        };
        let message = match &key {
            Some(k) if !k.is_empty() => format!("at `{k}`: {message}"),
            _ => message,
        };
        ScenarioError {
            location,
            key,
            message,
            src: span.as_ref().map(|_| NamedSource::new(name, text.to_string())),
            span: span
                .map(|s| SourceSpan::from(s.start..s.end.max(s.start + 1).min(text.len().max(s.start + 1)))),
            help: None,
        }
    }

    /// An error caused by a `--set` override.
    pub fn in_set(raw: &str, key: Option<String>, message: String) -> Self {
        let message = match &key {
            Some(k) if !k.is_empty() => format!("at `{k}`: {message}"),
            _ => message,
        };
        ScenarioError {
            location: format!("--set {raw}"),
            key,
            message,
            src: None,
            span: None,
            help: None,
        }
    }

    /// Adds a hint.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
}

/// 1-based line and column of byte offset `pos`.
pub fn line_col(text: &str, pos: usize) -> (usize, usize) {
    let pos = pos.min(text.len());
    let before = &text[..pos];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map(|l| l.chars().count()).unwrap_or(0) + 1;
    (line, col)
}
