//! The static server for `cargo xtask serve` and the browser tests: axum with tower-http's
//! `ServeDir`, which serves the precompressed `.br`/`.gz` files `dist/` carries beside the large
//! ones (with `Content-Encoding`; `Vary: accept-encoding` is added), byte ranges, MIME types and `Last-Modified`. Every
//! response says `Cache-Control: no-cache`: the file names carry no hash, so a browser keeps its
//! copy but revalidates it (a 304 when unchanged).

use std::path::PathBuf;

use axum::Router;
use axum::http::{HeaderValue, header};
use tower_http::services::ServeDir;
use tower_http::set_header::SetResponseHeaderLayer;

/// The router for `roots` (URL prefix → folder; `/` last).
fn router(roots: Vec<(String, PathBuf)>) -> Router {
    let dir = |path: PathBuf| ServeDir::new(path).precompressed_br().precompressed_gzip().append_index_html_on_directories(true);
    let mut app = Router::new();
    for (prefix, path) in roots {
        let prefix = prefix.trim_end_matches('/');
        if prefix.is_empty() {
            app = app.fallback_service(dir(path));
        } else {
            app = app.nest_service(prefix, dir(path));
        }
    }
    app.layer(SetResponseHeaderLayer::overriding(header::CACHE_CONTROL, HeaderValue::from_static("no-cache")))
        // The body depends on Accept-Encoding (a precompressed copy or not): caches must know.
        .layer(SetResponseHeaderLayer::if_not_present(header::VARY, HeaderValue::from_static("accept-encoding")))
}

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
                    if let Err(e) = axum::serve(listener, router(roots)).await {
                        eprintln!("xtask: the server stopped: {e}");
                    }
                }
                Err(e) => eprintln!("xtask: cannot serve: {e}"),
            }
        });
    });
    Ok(port)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use std::io::{Read, Write};

    /// One HTTP/1.1 GET with `accept` as `Accept-Encoding`; the response head and body.
    fn get(port: u16, path: &str, accept: &str) -> (String, Vec<u8>) {
        let mut s = std::net::TcpStream::connect(("127.0.0.1", port)).unwrap();
        write!(s, "GET {path} HTTP/1.1\r\nHost: x\r\nAccept-Encoding: {accept}\r\nConnection: close\r\n\r\n").unwrap();
        let mut all = Vec::new();
        s.read_to_end(&mut all).unwrap();
        let split = all.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
        (String::from_utf8_lossy(&all[..split]).to_lowercase(), all[split + 4..].to_vec())
    }

    #[test]
    fn precompressed_files_are_served_with_their_encoding() {
        let dir = std::env::temp_dir().join(format!("xtask-serve-{}", std::process::id()));
        let sub = dir.join("fixtures");
        std::fs::create_dir_all(&sub).unwrap();
        std::fs::write(dir.join("app.wasm"), b"raw").unwrap();
        std::fs::write(dir.join("app.wasm.br"), b"brotli").unwrap();
        std::fs::write(dir.join("app.wasm.gz"), b"gzip").unwrap();
        std::fs::write(dir.join("index.html"), b"<html>").unwrap();
        std::fs::write(sub.join("a.glb"), b"glb").unwrap();
        let port = super::start(vec![("/fixtures/".into(), sub), ("/".into(), dir.clone())], 0).unwrap();
        let (head, body) = get(port, "/app.wasm", "gzip, deflate, br");
        assert!(head.contains("content-encoding: br") && head.contains("content-type: application/wasm"), "{head}");
        assert!(head.contains("cache-control: no-cache") && head.contains("vary: accept-encoding"), "{head}");
        assert_eq!(body, b"brotli");
        let (head, body) = get(port, "/app.wasm", "gzip");
        assert!(head.contains("content-encoding: gzip"), "{head}");
        assert_eq!(body, b"gzip");
        let (head, body) = get(port, "/app.wasm", "identity");
        assert!(!head.contains("content-encoding"), "{head}");
        assert_eq!(body, b"raw");
        assert_eq!(get(port, "/", "").1, b"<html>");
        assert_eq!(get(port, "/fixtures/a.glb", "").1, b"glb");
        assert!(get(port, "/nothing", "").0.starts_with("http/1.1 404"));
        let _ = std::fs::remove_dir_all(dir);
    }
}
