//! Shared by the dashboard tests: synthetic records, the CLI started with `--serve`, and a
//! plain HTTP/1.1 client over a socket (GET and event streams).
#![allow(dead_code)]
use grainwave_signal::record::SensorRecord;
use grainwave_signal::synth::{TwoPulse, two_pulse};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

pub const C0: f64 = 150.0;
pub const A_STAR: f64 = 30.0;
pub const D: f64 = 0.04;

/// A record whose delay follows v = c0 (1 + a/a*)^(1/6) at amplitude `a` [m/s²].
pub fn record(i: usize, a: f64) -> SensorRecord {
    let v = C0 * (1.0 + a / A_STAR).powf(1.0 / 6.0);
    let mut r = two_pulse(&TwoPulse {
        n: 8000,
        n_pretrigger: 2000,
        dt_s: 0.992e-6,
        delay_s: D / v,
        amplitude_a: a * 0.01,
        amplitude_b: a * 0.01,
        noise: 0.001 * a * 0.01,
        seed: i as u64,
        ..TwoPulse::default()
    })
    .unwrap();
    r.sensor_positions_m = vec![[0.0, 0.0, 0.01], [0.0, 0.0, 0.01 + D]];
    r.start_unix_s = Some(1_772_359_200.0 + 2.0 * i as f64);
    r
}

/// `n` records over amplitudes 0.5–500 m/s² (shuffled in time) in `dir`, with a
/// `tof.toml` and a phase table for the folder that will be watched.
pub fn write_records(dir: &Path, n: usize) -> Vec<PathBuf> {
    std::fs::create_dir_all(dir).unwrap();
    (0..n)
        .map(|i| {
            let k = (i * 7) % n;
            let a = (0.5f64.ln() + (500.0f64.ln() - 0.5f64.ln()) * (k as f64 + 0.5) / n as f64).exp();
            let p = dir.join(format!("wave_{:03}.npz", i + 1));
            record(i, a).write_npz(&p, false).unwrap();
            p
        })
        .collect()
}

/// The watched folder's settings: sensitivities, filter, fit ranges, and phases from a
/// table (three phases of 20 s each from the first record's time).
pub fn write_config(live: &Path) {
    std::fs::create_dir_all(live).unwrap();
    std::fs::write(
        live.join("tof.toml"),
        "[sensors]\nsensitivity_v_per_m_s2 = [0.01]\n[filter]\ncutoff_hz = 40000.0\n\
         [fit]\nlinear_max_amplitude = 2.0\npower_law_min_amplitude = 100.0\nbins = 8\n\
         [pressure]\nphase_table = \"../phases.csv\"\n",
    )
    .unwrap();
    let t0 = 1_772_359_200.0 - 1.0;
    std::fs::write(
        live.parent().unwrap().join("phases.csv"),
        format!(
            "start,end,phase\n{},{},1g\n{},{},1.8g\n{},{},0g\n",
            t0,
            t0 + 20.0,
            t0 + 20.0,
            t0 + 40.0,
            t0 + 40.0,
            t0 + 200.0
        ),
    )
    .unwrap();
}

/// A started CLI with its dashboard's address (read from its `dashboard: URL` line).
pub struct Served {
    pub child: Child,
    pub addr: SocketAddr,
    pub stderr: std::sync::Arc<std::sync::Mutex<String>>,
}

impl Served {
    /// Starts `grainwave ARGS` in `cwd` (ARGS include `--serve 127.0.0.1:0`).
    pub fn start(args: &[&str], cwd: &Path) -> Served {
        let mut child = Command::new(env!("CARGO_BIN_EXE_grainwave"))
            .args(args)
            .current_dir(cwd)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let stderr = child.stderr.take().unwrap();
        let (tx, rx) = std::sync::mpsc::channel();
        let log = std::sync::Arc::new(std::sync::Mutex::new(String::new()));
        let l2 = log.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                if let Some(url) = line.strip_prefix("dashboard: http://") {
                    let _ = tx.send(url.trim_end_matches('/').to_string());
                }
                l2.lock().unwrap().push_str(&(line + "\n"));
            }
        });
        let addr = rx
            .recv_timeout(Duration::from_secs(60))
            .unwrap_or_else(|_| panic!("no dashboard line: {}", log.lock().unwrap()));
        Served {
            child,
            addr: addr.parse().unwrap(),
            stderr: log,
        }
    }

    /// Waits for the process to end by itself (at most `limit`).
    pub fn wait(&mut self, limit: Duration) -> std::process::ExitStatus {
        let t0 = Instant::now();
        loop {
            if let Some(s) = self.child.try_wait().unwrap() {
                return s;
            }
            if t0.elapsed() > limit {
                let _ = self.child.kill();
                panic!("still running after {limit:?}: {}", self.stderr.lock().unwrap());
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Drop for Served {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// One GET with `Connection: close`: (status, body).
pub fn get(addr: SocketAddr, path: &str) -> (u16, Vec<u8>) {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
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
    let head = String::from_utf8_lossy(&buf[..split]).to_ascii_lowercase();
    let status = head.split(' ').nth(1).unwrap().parse().unwrap();
    let mut body = buf[split + 4..].to_vec();
    if head.contains("transfer-encoding: chunked") {
        let mut out = Vec::new();
        let mut b = body.as_slice();
        while let Some(eol) = b.windows(2).position(|w| w == b"\r\n") {
            let n = usize::from_str_radix(std::str::from_utf8(&b[..eol]).unwrap().trim(), 16).unwrap();
            if n == 0 {
                break;
            }
            out.extend_from_slice(&b[eol + 2..eol + 2 + n]);
            b = &b[eol + 2 + n + 2..];
        }
        body = out;
    }
    (status, body)
}

/// `/api/history` as JSON.
pub fn history(addr: SocketAddr) -> serde_json::Value {
    let (st, body) = get(addr, "/api/history");
    assert_eq!(st, 200);
    serde_json::from_slice(&body).unwrap()
}

/// An open `/events` stream.
pub struct Events {
    s: TcpStream,
    pub text: String,
}

impl Events {
    pub fn open(addr: SocketAddr) -> Events {
        let mut s = TcpStream::connect(addr).unwrap();
        s.set_read_timeout(Some(Duration::from_millis(20))).unwrap();
        write!(s, "GET /events HTTP/1.1\r\nHost: {addr}\r\n\r\n").unwrap();
        Events {
            s,
            text: String::new(),
        }
    }

    /// Reads until `needle` is in the stream; panics after `limit`. Returns the wait.
    pub fn until(&mut self, needle: &str, limit: Duration) -> Duration {
        let t0 = Instant::now();
        let mut buf = [0u8; 65536];
        while !self.text.contains(needle) {
            assert!(
                t0.elapsed() < limit,
                "`{needle}` not in the stream after {limit:?}:\n{}",
                self.text
            );
            match self.s.read(&mut buf) {
                Ok(0) => panic!("stream closed before `{needle}`:\n{}", self.text),
                Ok(n) => self.text.push_str(&String::from_utf8_lossy(&buf[..n])),
                Err(_) => {}
            }
        }
        t0.elapsed()
    }

    /// The data of every `event: KIND` so far, parsed.
    pub fn events(&self, kind: &str) -> Vec<serde_json::Value> {
        let head = format!("event: {kind}\ndata: ");
        self.text
            .split("\n\n")
            .filter_map(|e| e.find("event: ").and_then(|i| e[i..].strip_prefix(&head)))
            .filter_map(|d| serde_json::from_str(d.lines().next().unwrap_or("")).ok())
            .collect()
    }
}

/// `results.csv` as rows of (header → cell).
pub fn results_csv(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let mut rd = csv::Reader::from_path(path).unwrap();
    let h: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    rd.records()
        .map(|r| {
            let r = r.unwrap();
            h.iter().cloned().zip(r.iter().map(String::from)).collect()
        })
        .collect()
}
