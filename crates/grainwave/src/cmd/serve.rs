//! `--serve ADDR` of `tof --watch` and `run`: starts the live page ([`grainwave_dashboard`])
//! and says where it is.
use grainwave_dashboard::{Dashboard, Page, parse_address};

/// The flags, shared by both commands.
#[derive(clap::Args, Debug, Clone)]
pub struct ServeArgs {
    /// serve a live page at HOST:PORT (`127.0.0.1:8050`; port 0 picks a free one); loopback
    /// only unless --serve-public
    #[arg(long, value_name = "HOST:PORT")]
    pub serve: Option<String>,
    /// allow --serve on an address other than loopback (anyone who reaches it reads the results)
    #[arg(long, requires = "serve")]
    pub serve_public: bool,
    /// with --serve: keep serving the page after the work ends, until Ctrl-C
    #[arg(long, requires = "serve")]
    pub serve_wait: bool,
}

/// Stops the dashboard; with `--serve-wait`, first serves the finished page until Ctrl-C.
pub fn finish(args: &ServeArgs, d: Dashboard) {
    if args.serve_wait {
        eprintln!("done; still serving {} until Ctrl-C (--serve-wait)", d.url());
        loop {
            std::thread::sleep(std::time::Duration::from_secs(3600));
        }
    }
    d.stop();
}

/// Hands a run's live events to the dashboard's hub.
pub struct HubSink(pub std::sync::Arc<grainwave_dashboard::Hub>);

impl grainwave_sim::packing::live::LiveSink for HubSink {
    fn append(&mut self, kind: &str, data: serde_json::Value) {
        self.0.append(kind, &data);
    }
    fn set(&mut self, kind: &str, data: serde_json::Value) {
        self.0.set(kind, &data);
    }
}

/// Starts the dashboard when `--serve` was given.
pub fn start(args: &ServeArgs, page: Page) -> miette::Result<Option<Dashboard>> {
    let Some(text) = &args.serve else {
        return Ok(None);
    };
    let addr = parse_address(text, args.serve_public).map_err(|e| miette::miette!("{e}"))?;
    if !addr.ip().is_loopback() {
        eprintln!(
            "warning: serving on {addr}, which is not loopback: anyone who can reach this machine can read the results (the page is read-only)"
        );
    }
    let d = Dashboard::start(addr, page)
        .map_err(|e| miette::miette!(help = "choose another port, or 0 for a free one", "{e}"))?;
    eprintln!("dashboard: {}", d.url());
    Ok(Some(d))
}
