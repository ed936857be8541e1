//! The dashboard's endpoints over real sockets: the page and its assets, the event stream
//! (live, late clients, several at once), downloads, record loading, refusals.
use grainwave_dashboard::{Dashboard, Page, parse_address};
use serde_json::json;
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

/// One GET with `Connection: close`: (status, head, body).
fn get(addr: SocketAddr, path: &str) -> (u16, String, Vec<u8>) {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut buf = Vec::new();
    s.read_to_end(&mut buf).unwrap();
    let split = buf
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("a response head");
    let head = String::from_utf8_lossy(&buf[..split]).to_string();
    let status = head.split(' ').nth(1).unwrap().parse().unwrap();
    let mut body = buf[split + 4..].to_vec();
    if head.to_ascii_lowercase().contains("transfer-encoding: chunked") {
        body = dechunk(&body);
    }
    (status, head, body)
}

fn dechunk(mut b: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    while let Some(eol) = b.windows(2).position(|w| w == b"\r\n") {
        let n = usize::from_str_radix(std::str::from_utf8(&b[..eol]).unwrap().trim(), 16).unwrap();
        if n == 0 {
            break;
        }
        out.extend_from_slice(&b[eol + 2..eol + 2 + n]);
        b = &b[eol + 2 + n + 2..];
    }
    out
}

/// An open event stream; `until` reads until `needle` has arrived (or panics after `limit`).
struct Stream {
    s: TcpStream,
    text: String,
}

impl Stream {
    fn open(addr: SocketAddr) -> Stream {
        let mut s = TcpStream::connect(addr).unwrap();
        s.set_read_timeout(Some(Duration::from_millis(50))).unwrap();
        write!(s, "GET /events HTTP/1.1\r\nHost: {addr}\r\n\r\n").unwrap();
        Stream {
            s,
            text: String::new(),
        }
    }

    fn until(&mut self, needle: &str, limit: Duration) -> Duration {
        let t0 = Instant::now();
        let mut buf = [0u8; 65536];
        while !self.text.contains(needle) {
            assert!(
                t0.elapsed() < limit,
                "`{needle}` not in the stream after {limit:?}: {}",
                self.text
            );
            match self.s.read(&mut buf) {
                Ok(0) => panic!("stream closed before `{needle}`: {}", self.text),
                Ok(n) => self.text.push_str(&String::from_utf8_lossy(&buf[..n])),
                Err(_) => {}
            }
        }
        t0.elapsed()
    }
}

fn start(page: Page) -> Dashboard {
    Dashboard::start(parse_address("127.0.0.1:0", false).unwrap(), page).unwrap()
}

#[test]
fn page_and_assets_are_served_from_the_binary() {
    let d = start(Page::Tof);
    let (st, head, body) = get(d.address(), "/");
    assert_eq!(st, 200);
    assert!(head.contains("text/html"));
    let html = String::from_utf8(body).unwrap();
    assert!(html.contains("/assets/uPlot.iife.min.js") && html.contains("data-page=\"tof\""));
    for a in [
        "uPlot.iife.min.js",
        "uPlot.min.css",
        "dashboard.js",
        "tof.js",
        "run.js",
        "dashboard.css",
        "uPlot.LICENSE",
    ] {
        let (st, _, body) = get(d.address(), &format!("/assets/{a}"));
        assert_eq!(st, 200, "{a}");
        assert!(body.len() > 100, "{a}");
    }
    // no reference to anything outside the server (no CDN)
    assert!(!html.contains("http://") && !html.contains("https://"), "{html}");
    let run = start(Page::Run);
    let (_, _, body) = get(run.address(), "/");
    assert!(String::from_utf8(body).unwrap().contains("data-page=\"run\""));
}

#[test]
fn traversal_and_unknown_paths_are_404() {
    let d = start(Page::Tof);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("results.csv"), "a,b\n1,2\n").unwrap();
    std::fs::write(dir.path().join("secret.txt"), "no").unwrap();
    d.allow_download("results.csv", dir.path().join("results.csv"));
    let (st, head, body) = get(d.address(), "/download/results.csv");
    assert_eq!((st, body.as_slice()), (200, b"a,b\n1,2\n".as_slice()));
    assert!(head.contains("text/csv") && head.contains("attachment"));
    for p in [
        "/../../etc/passwd",
        "/assets/../../etc/passwd",
        "/assets/..%2F..%2Fetc%2Fpasswd",
        "/assets/%2e%2e/%2e%2e/etc/passwd",
        "/assets/%2e%2e%2f%2e%2e%2fetc%2fpasswd",
        "/assets/....//....//etc/passwd",
        "/download/..%2Fsecret.txt",
        "/download/secret.txt",
        "/download/%2Fetc%2Fpasswd",
        "/download/results.csv/../secret.txt",
        "/assets/",
        "/assets/tof.html",
        "/etc/passwd",
        "/api/record/0",
        "/api/record/-1",
        "/api/record/..%2F..",
        "/%00",
    ] {
        let (st, _, body) = get(d.address(), p);
        assert_eq!(st, 404, "{p}: {}", String::from_utf8_lossy(&body));
        assert!(!String::from_utf8_lossy(&body).contains("root:"), "{p}");
    }
    // a download allowed before its file exists: 404 until it is written
    d.allow_download("summary.json", dir.path().join("summary.json"));
    assert_eq!(get(d.address(), "/download/summary.json").0, 404);
    std::fs::write(dir.path().join("summary.json"), "{}").unwrap();
    assert_eq!(get(d.address(), "/download/summary.json").0, 200);
}

#[test]
fn only_get_is_served() {
    let d = start(Page::Tof);
    let mut s = TcpStream::connect(d.address()).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    write!(
        s,
        "POST /download/results.csv HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut buf = String::new();
    s.read_to_string(&mut buf).unwrap();
    assert!(buf.starts_with("HTTP/1.1 405"), "{buf}");
}

#[test]
fn events_reach_open_pages_within_a_second_and_late_pages_get_the_history() {
    let d = start(Page::Tof);
    let hub = d.hub();
    hub.set("meta", &json!({ "dir": "flight3" }));
    hub.append("record", &json!({ "index": 0, "speed_m_per_s": 101.5 }));
    let mut a = Stream::open(d.address());
    let mut b = Stream::open(d.address());
    a.until("\"speed_m_per_s\":101.5", Duration::from_secs(2));
    b.until("\"dir\":\"flight3\"", Duration::from_secs(2));
    assert!(a.text.contains("text/event-stream"));
    assert!(a.text.contains("event: reset"));
    // live: both open streams get a new record within a second
    let t0 = Instant::now();
    hub.append("record", &json!({ "index": 1, "speed_m_per_s": 202.25 }));
    hub.set("fits", &json!({ "exponent": 0.1667 }));
    a.until("\"speed_m_per_s\":202.25", Duration::from_secs(1));
    b.until("\"exponent\":0.1667", Duration::from_secs(1));
    assert!(t0.elapsed() < Duration::from_secs(1));
    // a latest event replaces the previous one: a late page sees only the newest
    hub.set("fits", &json!({ "exponent": 0.25 }));
    let mut late = Stream::open(d.address());
    late.until("\"exponent\":0.25", Duration::from_secs(2));
    assert!(!late.text.contains("0.1667"), "{}", late.text);
    assert!(late.text.contains("202.25") && late.text.contains("101.5"));
    // records in order
    assert!(late.text.find("101.5").unwrap() < late.text.find("202.25").unwrap());
    let (st, _, body) = get(d.address(), "/api/history");
    assert_eq!(st, 200);
    let h: serde_json::Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(h["page"], "tof");
    assert_eq!(h["log"].as_array().unwrap().len(), 2);
    assert_eq!(h["log"][1]["data"]["speed_m_per_s"], 202.25);
    assert_eq!(h["latest"]["fits"]["exponent"], 0.25);
}

#[test]
fn a_page_that_goes_away_stops_nothing() {
    let d = start(Page::Tof);
    let hub = d.hub();
    let mut gone = Stream::open(d.address());
    hub.append("record", &json!({ "index": 0 }));
    gone.until("\"index\":0", Duration::from_secs(2));
    drop(gone);
    // publishing goes on, at once, and a new page gets everything
    let t0 = Instant::now();
    for i in 1..1000 {
        hub.append("record", &json!({ "index": i }));
    }
    assert!(t0.elapsed() < Duration::from_secs(1));
    let mut again = Stream::open(d.address());
    again.until("\"index\":999}", Duration::from_secs(5));
    // a half-sent request does not hold the server either
    let mut half = TcpStream::connect(d.address()).unwrap();
    write!(half, "GET /events HTTP/1.1\r\nHo").unwrap();
    assert_eq!(get(d.address(), "/").0, 200);
    drop(half);
}

#[test]
fn a_large_history_is_sent_in_chunks_and_the_server_stops_cleanly() {
    let d = start(Page::Tof);
    let hub = d.hub();
    for i in 0..100_000 {
        hub.append(
            "record",
            &json!({ "index": i, "file": format!("rec{i:06}.npy"), "speed_m_per_s": 100.0 + i as f64 }),
        );
    }
    let (n, bytes) = hub.log_size();
    assert_eq!(n, 100_000);
    assert!(bytes < 100 * 100_000, "{bytes} bytes held");
    let mut s = Stream::open(d.address());
    s.until("rec099999.npy", Duration::from_secs(20));
    assert_eq!(s.text.matches("event: record").count(), 100_000);
    // stop: the stream is told `end` and closed; the thread is joined
    let t0 = Instant::now();
    d.stop();
    s.until("event: end", Duration::from_secs(5));
    assert!(t0.elapsed() < Duration::from_secs(5));
}

#[test]
fn records_are_loaded_on_request() {
    let d = start(Page::Tof);
    d.set_record_loader(std::sync::Arc::new(|i| match i {
        0 => Ok(Some(json!({ "index": 0, "t_us": [0.0, 1.0] }))),
        1 => Err("rec1.npy: unreadable".to_string()),
        _ => Ok(None),
    }));
    let (st, _, body) = get(d.address(), "/api/record/0");
    assert_eq!(st, 200);
    assert_eq!(
        serde_json::from_slice::<serde_json::Value>(&body).unwrap()["t_us"][1],
        1.0
    );
    let (st, _, body) = get(d.address(), "/api/record/1");
    assert_eq!(st, 500);
    assert!(String::from_utf8_lossy(&body).contains("unreadable"));
    assert_eq!(get(d.address(), "/api/record/7").0, 404);
}

#[test]
fn addresses_are_loopback_unless_public() {
    assert!(parse_address("127.0.0.1:8050", false).is_ok());
    assert!(parse_address("[::1]:8050", false).is_ok());
    assert!(parse_address("localhost:0", false).unwrap().ip().is_loopback());
    let e = parse_address("0.0.0.0:8050", false).unwrap_err().to_string();
    assert!(e.contains("--serve-public") && e.contains("0.0.0.0"), "{e}");
    assert!(parse_address("0.0.0.0:8050", true).is_ok());
    let e = parse_address("8050", false).unwrap_err().to_string();
    assert!(e.contains("HOST:PORT"), "{e}");
    // an address in use is an error at start, not later
    let d = start(Page::Run);
    let e = Dashboard::start(d.address(), Page::Run)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains(&d.address().to_string()), "{e}");
}
