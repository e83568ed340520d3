//! `physcam-server`: the site and its rooms, standalone.
//!
//! `physcam-server --dist DIR [--port N] [--bind ADDR]` (defaults: `dist`, 8080, 0.0.0.0, so that
//! phones on the same network can join). Phones give motion sensors only to a secure page: serve
//! it over HTTPS (behind a TLS proxy) for a class's phones; localhost counts as secure.

use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;

fn usage() -> ! {
    eprintln!("usage: physcam-server [--dist DIR] [--port N] [--bind ADDR]");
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
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().unwrap_or_else(|| usage());
        match a.as_str() {
            "--dist" => dist = PathBuf::from(value()),
            "--port" => port = value().parse().unwrap_or_else(|_| usage()),
            "--bind" => bind = value().parse().unwrap_or_else(|_| usage()),
            _ => usage(),
        }
    }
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
        let listener = match tokio::net::TcpListener::bind(SocketAddr::new(bind, port)).await {
            Ok(l) => l,
            Err(e) => {
                eprintln!("physcam-server: cannot listen on {bind}:{port}: {e}");
                std::process::exit(1);
            }
        };
        let port = listener.local_addr().map_or(port, |a| a.port());
        println!("physcam: serving {} at http://127.0.0.1:{port}/", dist.display());
        if bind.is_unspecified()
            && let Some(ip) = network_address()
        {
            println!("  on this network: http://{ip}:{port}/  (phones need HTTPS for motion sensors: put a TLS proxy in front)");
        }
        if let Err(e) = physcam_server::serve(listener, physcam_server::Config::site(dist)).await {
            eprintln!("physcam-server: stopped: {e}");
            std::process::exit(1);
        }
    });
}
