//! The live page of `grainwave tof --watch --serve` and `grainwave run --serve`: a small
//! HTTP server on its own thread (axum on a one-thread tokio runtime), the page's HTML, JS
//! and CSS compiled in (with uPlot, vendored from npm: `assets/README.md`), and events
//! pushed to every open page by server-sent events.
//!
//! The owner (the CLI, or any Rust caller) publishes JSON events to the [`Hub`] as its work
//! goes: publishing takes a lock, pushes and returns; it never waits for a browser, and the
//! work goes on if the server or a browser fails. A page opened late is sent everything
//! published so far ([`hub`]).
//!
//! **Safety.** [`parse_address`] accepts loopback addresses only unless `public` is set;
//! every endpoint reads (`routes`); files are served only from the compiled-in table and
//! from the downloads the owner allowed by name, never by joining a requested path.
//!
//! The events each page understands are documented in `docs/dashboard.md`.
mod assets;
pub mod hub;
mod routes;

pub use hub::Hub;
use std::collections::BTreeMap;
use std::net::{SocketAddr, ToSocketAddrs};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// What can go wrong starting a dashboard.
#[derive(Debug, thiserror::Error)]
pub enum DashboardError {
    /// a bad address
    #[error("{0}")]
    Address(String),
    /// the address could not be bound
    #[error("could not serve the dashboard on {addr}: {source}")]
    Bind {
        /// the address
        addr: SocketAddr,
        /// why
        source: std::io::Error,
    },
    /// the server thread could not start
    #[error("could not start the dashboard's server: {0}")]
    Start(std::io::Error),
}

/// Which page `/` shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Page {
    /// `grainwave tof --watch`: records, arrivals, speed against amplitude
    Tof,
    /// `grainwave run`: progress, energy, walls, sensors, front
    Run,
}

impl Page {
    /// `tof` or `run`.
    pub fn name(self) -> &'static str {
        match self {
            Page::Tof => "tof",
            Page::Run => "run",
        }
    }
}

/// Makes record N's waveforms on request (`/api/record/N`): `Ok(None)` when there is no
/// record N.
pub type RecordLoader = Arc<dyn Fn(usize) -> Result<Option<serde_json::Value>, String> + Send + Sync>;

/// State the endpoints share.
pub(crate) struct Shared {
    pub(crate) hub: Arc<Hub>,
    pub(crate) page: Page,
    downloads: Mutex<BTreeMap<String, PathBuf>>,
    loader: Mutex<Option<RecordLoader>>,
}

impl Shared {
    pub(crate) fn download(&self, name: &str) -> Option<PathBuf> {
        self.downloads
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .get(name)
            .cloned()
    }

    pub(crate) fn loader(&self) -> Option<RecordLoader> {
        self.loader.lock().unwrap_or_else(|p| p.into_inner()).clone()
    }
}

/// Parses `HOST:PORT` (`127.0.0.1:8050`, `[::1]:8050`, `localhost:8050`; port 0 picks a free
/// one). An address that is not loopback is refused unless `public`.
pub fn parse_address(text: &str, public: bool) -> Result<SocketAddr, DashboardError> {
    let addrs: Vec<SocketAddr> = text
        .to_socket_addrs()
        .map_err(|e| {
            DashboardError::Address(format!(
                "--serve {text}: not an address ({e}); give HOST:PORT, e.g. 127.0.0.1:8050"
            ))
        })?
        .collect();
    let Some(addr) = addrs
        .iter()
        .find(|a| a.ip().is_loopback())
        .or(addrs.first())
        .copied()
    else {
        return Err(DashboardError::Address(format!(
            "--serve {text}: the name resolves to no address; give HOST:PORT, e.g. 127.0.0.1:8050"
        )));
    };
    if !addr.ip().is_loopback() && !public {
        return Err(DashboardError::Address(format!(
            "--serve {text}: {} is not a loopback address, so anyone who can reach this machine could \
             read the results; serve on 127.0.0.1 (and forward the port over ssh), or add --serve-public",
            addr.ip()
        )));
    }
    Ok(addr)
}

/// A running dashboard. Dropping it stops the server.
pub struct Dashboard {
    shared: Arc<Shared>,
    addr: SocketAddr,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Dashboard {
    /// Binds `addr` (checked by [`parse_address`]) and serves `page` from a thread of its
    /// own. Binding happens before this returns, so an address in use is an error here.
    pub fn start(addr: SocketAddr, page: Page) -> Result<Dashboard, DashboardError> {
        let listener =
            std::net::TcpListener::bind(addr).map_err(|source| DashboardError::Bind { addr, source })?;
        listener
            .set_nonblocking(true)
            .map_err(|source| DashboardError::Bind { addr, source })?;
        let local = listener
            .local_addr()
            .map_err(|source| DashboardError::Bind { addr, source })?;
        let shared = Arc::new(Shared {
            hub: Arc::new(Hub::default()),
            page,
            downloads: Mutex::new(BTreeMap::new()),
            loader: Mutex::new(None),
        });
        let (tx, rx) = tokio::sync::oneshot::channel::<()>();
        let app = routes::router(shared.clone());
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .map_err(DashboardError::Start)?;
        let thread = std::thread::Builder::new()
            .name("grainwave-dashboard".into())
            .spawn(move || {
                runtime.block_on(async move {
                    let Ok(listener) = tokio::net::TcpListener::from_std(listener) else {
                        return;
                    };
                    // a failing server ends here; the work that publishes goes on
                    let _ = axum::serve(listener, app)
                        .with_graceful_shutdown(async {
                            let _ = rx.await;
                        })
                        .await;
                });
            })
            .map_err(DashboardError::Start)?;
        Ok(Dashboard {
            shared,
            addr: local,
            stop: Some(tx),
            thread: Some(thread),
        })
    }

    /// The address it serves on (with the port chosen when 0 was asked for).
    pub fn address(&self) -> SocketAddr {
        self.addr
    }

    /// `http://ADDRESS/`.
    pub fn url(&self) -> String {
        format!("http://{}/", self.addr)
    }

    /// The event hub to publish to.
    pub fn hub(&self) -> Arc<Hub> {
        self.shared.hub.clone()
    }

    /// Serves the file at `path` as `/download/NAME` (read when asked for; 404 until it
    /// exists).
    pub fn allow_download(&self, name: &str, path: PathBuf) {
        self.shared
            .downloads
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .insert(name.to_string(), path);
    }

    /// Serves `/api/record/N` with `loader`.
    pub fn set_record_loader(&self, loader: RecordLoader) {
        *self.shared.loader.lock().unwrap_or_else(|p| p.into_inner()) = Some(loader);
    }

    /// Ends the event streams (each page is told `end` and keeps what it shows), stops the
    /// server and waits for its thread.
    pub fn stop(mut self) {
        self.shutdown();
    }

    fn shutdown(&mut self) {
        self.shared.hub.close();
        if let Some(tx) = self.stop.take() {
            let _ = tx.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for Dashboard {
    fn drop(&mut self) {
        self.shutdown();
    }
}
