//! `physcam-server`: the site and its rooms, standalone.
//!
//! `physcam-server --dist DIR [--port N] [--bind ADDR] [--tls-cert F --tls-key F]` (defaults:
//! `dist`, 8080, 0.0.0.0, so that phones on the same network can join). Phones give motion
//! sensors only to a secure page: for a class's phones serve HTTPS, with a certificate and key in
//! PEM files (or behind a TLS proxy); localhost counts as secure.

use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;

fn usage() -> ! {
    eprintln!("usage: physcam-server [--dist DIR] [--port N] [--bind ADDR] [--tls-cert CERT.pem --tls-key KEY.pem]");
    std::process::exit(2)
}

/// The address this machine reaches the network from (no packet is sent: a UDP socket's
/// connect only picks the route).
fn network_address() -> Option<IpAddr> {
    let s = std::net::UdpSocket::bind(("0.0.0.0", 0)).ok()?;
    s.connect(("192.0.2.1", 9)).ok()?;
    s.local_addr().ok().map(|a| a.ip()).filter(|ip| !ip.is_loopback() && !ip.is_unspecified())
}

fn main() {
    let mut dist = PathBuf::from("dist");
    let mut port: u16 = 8080;
    let mut bind: IpAddr = IpAddr::from([0, 0, 0, 0]);
    let (mut cert, mut key): (Option<PathBuf>, Option<PathBuf>) = (None, None);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().unwrap_or_else(|| usage());
        match a.as_str() {
            "--dist" => dist = PathBuf::from(value()),
            "--port" => port = value().parse().unwrap_or_else(|_| usage()),
            "--bind" => bind = value().parse().unwrap_or_else(|_| usage()),
            "--tls-cert" => cert = Some(PathBuf::from(value())),
            "--tls-key" => key = Some(PathBuf::from(value())),
            _ => usage(),
        }
    }
    let tls = match (cert, key) {
        (Some(c), Some(k)) => Some((c, k)),
        (None, None) => None,
        _ => {
            eprintln!("physcam-server: --tls-cert and --tls-key go together (a certificate needs its key)");
            std::process::exit(2)
        }
    };
    if !dist.join("index.html").exists() {
        eprintln!("physcam-server: {} has no index.html: build the site first (cargo xtask serve builds and serves it)", dist.display());
        std::process::exit(1);
    }
    let runtime = match tokio::runtime::Builder::new_multi_thread().enable_all().build() {
        Ok(r) => r,
        Err(e) => {
            eprintln!("physcam-server: cannot start: {e}");
            std::process::exit(1);
        }
    };
    runtime.block_on(async {
        // The certificate first: a bad one is said before anything is served.
        let tls = match tls {
            Some((cert, key)) => match physcam_server::tls_config(&cert, &key).await {
                Ok(t) => Some(t),
                Err(e) => {
                    eprintln!("physcam-server: {e}");
                    std::process::exit(1);
                }
            },
            None => None,
        };
        let listener = match std::net::TcpListener::bind(SocketAddr::new(bind, port)) {
            Ok(l) => l,
            Err(e) => {
                eprintln!("physcam-server: cannot listen on {bind}:{port}: {e}");
                std::process::exit(1);
            }
        };
        let port = listener.local_addr().map_or(port, |a| a.port());
        let scheme = if tls.is_some() { "https" } else { "http" };
        println!("physcam: serving {} at {scheme}://127.0.0.1:{port}/", dist.display());
        if bind.is_unspecified()
            && let Some(ip) = network_address()
        {
            let note = if tls.is_some() { "" } else { "  (phones need HTTPS for motion sensors: --tls-cert and --tls-key)" };
            println!("  on this network: {scheme}://{ip}:{port}/{note}");
        }
        let config = physcam_server::Config::site(dist);
        let served = match tls {
            Some(tls) => physcam_server::serve_tls(listener, config, tls).await,
            None => match listener.set_nonblocking(true).and_then(|()| tokio::net::TcpListener::from_std(listener)) {
                Ok(l) => physcam_server::serve(l, config).await,
                Err(e) => Err(e),
            },
        };
        if let Err(e) = served {
            eprintln!("physcam-server: stopped: {e}");
            std::process::exit(1);
        }
    });
}
