//! The site as the server serves it: the precompressed copies with their encoding, MIME types,
//! `Cache-Control: no-cache` and `Vary`, folders under their prefixes, and 404s; and `GET /rooms`,
//! which tells the page this server has rooms.
#![allow(missing_docs, clippy::unwrap_used)]

use std::time::Duration;

use tokio::io::{AsyncReadExt, AsyncWriteExt};

/// One HTTP/1.1 request; the response head (lower case) and body.
async fn request(addr: std::net::SocketAddr, method: &str, path: &str, accept: &str) -> (String, Vec<u8>) {
    let mut s = tokio::net::TcpStream::connect(addr).await.unwrap();
    let head =
        format!("{method} {path} HTTP/1.1\r\nHost: x\r\nAccept-Encoding: {accept}\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
    s.write_all(head.as_bytes()).await.unwrap();
    let mut all = Vec::new();
    s.read_to_end(&mut all).await.unwrap();
    let split = all.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
    (String::from_utf8_lossy(&all[..split]).to_lowercase(), all[split + 4..].to_vec())
}

#[tokio::test]
async fn precompressed_files_are_served_with_their_encoding_and_rooms_are_announced() {
    let dir = std::env::temp_dir().join(format!("physcam-site-{}", std::process::id()));
    let sub = dir.join("fixtures");
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::write(dir.join("app.wasm"), b"raw").unwrap();
    std::fs::write(dir.join("app.wasm.br"), b"brotli").unwrap();
    std::fs::write(dir.join("app.wasm.gz"), b"gzip").unwrap();
    std::fs::write(dir.join("index.html"), b"<html>").unwrap();
    std::fs::write(sub.join("a.glb"), b"glb").unwrap();
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let config =
        physcam_server::Config { roots: vec![("/fixtures/".into(), sub), ("/".into(), dir.clone())], idle: Duration::from_secs(60) };
    tokio::spawn(physcam_server::serve(listener, config));
    let (head, body) = request(addr, "GET", "/app.wasm", "gzip, deflate, br").await;
    assert!(head.contains("content-encoding: br") && head.contains("content-type: application/wasm"), "{head}");
    assert!(head.contains("cache-control: no-cache") && head.contains("vary: accept-encoding"), "{head}");
    assert_eq!(body, b"brotli");
    let (head, body) = request(addr, "GET", "/app.wasm", "gzip").await;
    assert!(head.contains("content-encoding: gzip"), "{head}");
    assert_eq!(body, b"gzip");
    let (head, body) = request(addr, "GET", "/app.wasm", "identity").await;
    assert!(!head.contains("content-encoding"), "{head}");
    assert_eq!(body, b"raw");
    assert_eq!(request(addr, "GET", "/", "").await.1, b"<html>");
    assert_eq!(request(addr, "GET", "/fixtures/a.glb", "").await.1, b"glb");
    assert!(request(addr, "GET", "/nothing", "").await.0.starts_with("http/1.1 404"));
    let (head, body) = request(addr, "GET", "/rooms", "").await;
    assert!(head.starts_with("http/1.1 200") && head.contains("application/json"), "{head}");
    assert_eq!(serde_json::from_slice::<serde_json::Value>(&body).unwrap()["version"], physcam_protocol::VERSION);
    let _ = std::fs::remove_dir_all(dir);
}
