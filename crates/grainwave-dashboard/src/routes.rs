//! The endpoints. Every one is a GET that reads: nothing the server does changes a file
//! or a setting.
//!
//! - `/` the page; `/assets/NAME` its files (a fixed table)
//! - `/events` the event stream (`text/event-stream`): a `reset` event, then the whole log
//!   and the latest events, `caught_up`, then every new one as it is published, and `end`
//!   when the work is over; a comment every 15 s keeps proxies from closing it
//! - `/api/history` the same as one JSON object (for scripts and tests)
//! - `/api/record/N` record N's waveforms (tof dashboards), made on request
//! - `/download/NAME` a file the owner allowed by name
//!
//! Anything else, `..` or encoded variants included, is 404: no request names a path that
//! is joined to a folder.
use crate::Shared;
use axum::Router;
use axum::body::Body;
use axum::extract::{Path, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use std::sync::Arc;
use std::time::Duration;

/// The largest chunk the stream sends at once [bytes].
const CHUNK_BYTES: usize = 256 * 1024;

pub(crate) fn router(shared: Arc<Shared>) -> Router {
    Router::new()
        .route("/", get(index))
        .route("/assets/{name}", get(asset))
        .route("/events", get(events))
        .route("/api/history", get(history))
        .route("/api/record/{index}", get(record))
        .route("/download/{name}", get(download))
        .fallback(not_found)
        .with_state(shared)
}

fn with_type(status: StatusCode, content_type: &str, body: impl Into<Body>) -> Response {
    let mut r = (status, body.into()).into_response();
    if let Ok(v) = HeaderValue::from_str(content_type) {
        r.headers_mut().insert(header::CONTENT_TYPE, v);
    }
    r.headers_mut()
        .insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
    r.headers_mut()
        .insert("x-content-type-options", HeaderValue::from_static("nosniff"));
    r
}

async fn not_found() -> Response {
    with_type(StatusCode::NOT_FOUND, "text/plain; charset=utf-8", "not found\n")
}

async fn index(State(s): State<Arc<Shared>>) -> Response {
    with_type(
        StatusCode::OK,
        "text/html; charset=utf-8",
        crate::assets::page(s.page),
    )
}

async fn asset(Path(name): Path<String>) -> Response {
    match crate::assets::get(&name) {
        Some((t, b)) => with_type(StatusCode::OK, t, b),
        None => not_found().await,
    }
}

async fn events(State(s): State<Arc<Shared>>) -> Response {
    let hub = s.hub.clone();
    let rx = hub.subscribe();
    let start = Pos {
        first: true,
        caught_up: false,
        done: false,
        cursor: crate::hub::Cursor::default(),
    };
    let stream = futures_util::stream::unfold((start, rx), move |(mut p, mut rx)| {
        let hub = hub.clone();
        async move {
            if p.first {
                p.first = false;
                return Some((
                    Ok::<_, std::convert::Infallible>("event: reset\ndata: {}\n\n".to_string()),
                    (p, rx),
                ));
            }
            if p.done {
                return None;
            }
            loop {
                rx.borrow_and_update();
                let (chunk, closed, at_end) = hub.since_to_end(p.cursor, CHUNK_BYTES);
                let mut text = String::new();
                if let Some((t, c)) = chunk {
                    text = t;
                    p.cursor = c;
                }
                // once the history has been sent: the page may say "live", or a snapshot
                // (`?snapshot=1`) may stop listening
                if at_end && !p.caught_up {
                    p.caught_up = true;
                    text.push_str("event: caught_up\ndata: {}\n\n");
                }
                if !text.is_empty() {
                    return Some((Ok(text), (p, rx)));
                }
                if closed {
                    p.done = true;
                    return Some((Ok("event: end\ndata: {}\n\n".to_string()), (p, rx)));
                }
                match tokio::time::timeout(Duration::from_secs(15), rx.changed()).await {
                    Ok(Ok(())) => {}
                    // the dashboard is gone
                    Ok(Err(_)) => return None,
                    Err(_) => return Some((Ok(": keep-alive\n\n".to_string()), (p, rx))),
                }
            }
        }
    });
    let mut r = with_type(StatusCode::OK, "text/event-stream", Body::from_stream(stream));
    // a reverse proxy (nginx) must pass events on at once
    r.headers_mut()
        .insert("x-accel-buffering", HeaderValue::from_static("no"));
    r
}

/// Where one event stream is.
struct Pos {
    /// the `reset` event is still to be sent
    first: bool,
    /// `caught_up` has been sent
    caught_up: bool,
    /// `end` has been sent
    done: bool,
    cursor: crate::hub::Cursor,
}

async fn history(State(s): State<Arc<Shared>>) -> Response {
    let mut body = s.hub.history();
    body["page"] = s.page.name().into();
    with_type(StatusCode::OK, "application/json", body.to_string())
}

async fn record(State(s): State<Arc<Shared>>, Path(index): Path<String>) -> Response {
    let Ok(i) = index.parse::<usize>() else {
        return not_found().await;
    };
    let Some(loader) = s.loader() else {
        return not_found().await;
    };
    match tokio::task::spawn_blocking(move || loader(i)).await {
        Ok(Ok(Some(v))) => with_type(StatusCode::OK, "application/json", v.to_string()),
        Ok(Ok(None)) => not_found().await,
        Ok(Err(e)) => with_type(
            StatusCode::INTERNAL_SERVER_ERROR,
            "application/json",
            serde_json::json!({ "error": e }).to_string(),
        ),
        Err(_) => with_type(
            StatusCode::INTERNAL_SERVER_ERROR,
            "application/json",
            serde_json::json!({ "error": "the record could not be read" }).to_string(),
        ),
    }
}

async fn download(State(s): State<Arc<Shared>>, Path(name): Path<String>) -> Response {
    let Some(path) = s.download(&name) else {
        return not_found().await;
    };
    let t = match path.extension().and_then(|e| e.to_str()) {
        Some("csv") => "text/csv; charset=utf-8",
        Some("json") => "application/json",
        Some("png") => "image/png",
        Some("svg") => "image/svg+xml",
        _ => "application/octet-stream",
    };
    let read = tokio::task::spawn_blocking(move || std::fs::read(&path)).await;
    match read {
        Ok(Ok(bytes)) => {
            let mut r = with_type(StatusCode::OK, t, bytes);
            if let Ok(v) = HeaderValue::from_str(&format!("attachment; filename=\"{name}\"")) {
                r.headers_mut().insert(header::CONTENT_DISPOSITION, v);
            }
            r
        }
        // allowed, but not written yet
        _ => not_found().await,
    }
}
