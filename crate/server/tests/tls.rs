//! HTTPS: the site and `GET /rooms` over TLS with a certificate and key from PEM files (phones
//! give motion sensors only to a secure page), and files that are not a certificate and key
//! refused with a message naming the file.
#![allow(missing_docs, clippy::unwrap_used)]

use std::sync::Arc;
use std::time::Duration;

use tokio::io::{AsyncReadExt, AsyncWriteExt};

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("physcam-tls-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[tokio::test]
async fn the_site_and_rooms_are_served_over_https() {
    let dir = temp("ok");
    std::fs::write(dir.join("index.html"), b"<html>physcam").unwrap();
    let key = rcgen::KeyPair::generate().unwrap();
    let cert = rcgen::CertificateParams::new(vec!["localhost".to_owned()]).unwrap().self_signed(&key).unwrap();
    std::fs::write(dir.join("cert.pem"), cert.pem()).unwrap();
    std::fs::write(dir.join("key.pem"), key.serialize_pem()).unwrap();
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    let config = physcam_server::Config { roots: vec![("/".into(), dir.clone())], idle: Duration::from_secs(60) };
    let (c, k) = (dir.join("cert.pem"), dir.join("key.pem"));
    let tls = physcam_server::tls_config(&c, &k).await.unwrap();
    tokio::spawn(physcam_server::serve_tls(listener, config, tls));

    // A client that trusts exactly this certificate.
    let mut roots = rustls::RootCertStore::empty();
    roots.add(cert.der().clone()).unwrap();
    #[allow(deprecated)] // ring: see the server's tls_config
    let provider = Arc::new(rustls::crypto::ring::default_provider());
    let client = rustls::ClientConfig::builder_with_provider(provider)
        .with_safe_default_protocol_versions()
        .unwrap()
        .with_root_certificates(roots)
        .with_no_client_auth();
    let connector = tokio_rustls::TlsConnector::from(Arc::new(client));
    for (path, want) in [("/", "physcam"), ("/rooms", "\"version\"")] {
        let tcp = tokio::net::TcpStream::connect(addr).await.unwrap();
        let mut tls = connector.connect("localhost".try_into().unwrap(), tcp).await.unwrap();
        tls.write_all(format!("GET {path} HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n").as_bytes()).await.unwrap();
        let mut all = Vec::new();
        // A TLS peer may close without close_notify; what came before counts.
        let _ = tls.read_to_end(&mut all).await;
        let text = String::from_utf8_lossy(&all);
        assert!(text.starts_with("HTTP/1.1 200"), "{path}: {text}");
        assert!(text.contains(want), "{path}: {text}");
    }
}

#[tokio::test]
async fn files_that_are_not_a_certificate_and_key_are_named_in_the_message() {
    let dir = temp("bad");
    std::fs::write(dir.join("index.html"), b"<html>").unwrap();
    std::fs::write(dir.join("junk.pem"), b"not a certificate").unwrap();
    let key = rcgen::KeyPair::generate().unwrap();
    std::fs::write(dir.join("key.pem"), key.serialize_pem()).unwrap();
    let other = rcgen::KeyPair::generate().unwrap();
    let cert = rcgen::CertificateParams::new(vec!["localhost".to_owned()]).unwrap().self_signed(&other).unwrap();
    std::fs::write(dir.join("cert.pem"), cert.pem()).unwrap();
    let cases = [
        ("missing.pem", "key.pem", "The TLS certificate", "cannot be read"),
        ("junk.pem", "key.pem", "The TLS certificate", "is not a PEM certificate"),
        ("cert.pem", "junk.pem", "The TLS key", "is not a PEM private key"),
        // A certificate for another key.
        ("cert.pem", "key.pem", "The TLS certificate", "do not make a TLS setup"),
    ];
    for (cert, key, starts, says) in cases {
        let e = physcam_server::tls_config(&dir.join(cert), &dir.join(key)).await.unwrap_err().to_string();
        assert!(e.starts_with(starts) && e.contains(says), "{cert} + {key}: {e}");
        assert!(e.contains(cert) || e.contains(key), "names the file: {e}");
    }
}
