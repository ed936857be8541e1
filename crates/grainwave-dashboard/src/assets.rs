//! The page's files, compiled into the binary: the only files the server serves besides
//! the downloads its owner allows ([`crate::Dashboard::allow_download`]).

/// (name under `/assets/`, content type, bytes).
const ASSETS: &[(&str, &str, &[u8])] = &[
    (
        "dashboard.css",
        "text/css; charset=utf-8",
        include_bytes!("../assets/dashboard.css"),
    ),
    (
        "dashboard.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../assets/dashboard.js"),
    ),
    (
        "tof.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../assets/tof.js"),
    ),
    (
        "run.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../assets/run.js"),
    ),
    (
        "uPlot.iife.min.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../assets/uPlot.iife.min.js"),
    ),
    (
        "uPlot.min.css",
        "text/css; charset=utf-8",
        include_bytes!("../assets/uPlot.min.css"),
    ),
    (
        "uPlot.LICENSE",
        "text/plain; charset=utf-8",
        include_bytes!("../assets/uPlot.LICENSE"),
    ),
];

/// The page of `/` for each kind of dashboard.
pub(crate) fn page(kind: crate::Page) -> &'static str {
    match kind {
        crate::Page::Tof => include_str!("../assets/tof.html"),
        crate::Page::Run => include_str!("../assets/run.html"),
    }
}

/// The asset called exactly `name` (no path is ever joined).
pub(crate) fn get(name: &str) -> Option<(&'static str, &'static [u8])> {
    ASSETS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, t, b)| (*t, *b))
}
