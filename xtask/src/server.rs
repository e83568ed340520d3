//! The server for `cargo xtask serve` and the browser tests: physcam's own (`crate/server`: the
//! site with its precompressed copies, and rooms), on a thread of its own.

use std::path::PathBuf;
use std::time::Duration;

/// Serves `roots` on 127.0.0.1:`port` (0: any free port) from a background thread until the
/// process ends; returns the port.
pub fn start(roots: Vec<(String, PathBuf)>, port: u16) -> Result<u16, String> {
    let listener = std::net::TcpListener::bind(("127.0.0.1", port)).map_err(|e| format!("cannot listen on 127.0.0.1:{port}: {e}"))?;
    let port = listener.local_addr().map_err(|e| e.to_string())?.port();
    listener.set_nonblocking(true).map_err(|e| e.to_string())?;
    let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().map_err(|e| e.to_string())?;
    std::thread::spawn(move || {
        runtime.block_on(async move {
            match tokio::net::TcpListener::from_std(listener) {
                Ok(listener) => {
                    if let Err(e) = physcam_server::serve(listener, physcam_server::Config { roots, idle: Duration::from_secs(600) }).await
                    {
                        eprintln!("xtask: the server stopped: {e}");
                    }
                }
                Err(e) => eprintln!("xtask: cannot serve: {e}"),
            }
        });
    });
    Ok(port)
}
