//! physcam's server: serves the site (`dist/`, with its precompressed copies) and rooms, where a
//! class follows the lecturer's page over WebSockets (`/room/CODE`, [`physcam_protocol`]). The same
//! code runs `cargo xtask serve`, the browser tests and the standalone server (`src/main.rs`).
//!
//! Rooms are independent of each other and live in this process's memory: a restarted server has
//! none until each lecturer's page opens its room again (with its code and token), and its
//! students and phones reconnect to it. Several machines shard rooms by code (docs/rooms.md).

mod connection;
mod rooms;
mod site;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use axum::Router;
use axum::extract::{Path, State, WebSocketUpgrade};
use axum::response::{IntoResponse, Response};
use axum::routing::get;

pub use rooms::Rooms;

/// What the server serves.
#[derive(Clone, Debug)]
pub struct Config {
    /// URL prefix → folder, `/` last (the site).
    pub roots: Vec<(String, PathBuf)>,
    /// A room with no one in it this long is closed.
    pub idle: Duration,
}

impl Config {
    /// The site in `dist`, rooms closing after 10 minutes empty.
    #[must_use]
    pub fn site(dist: PathBuf) -> Self {
        Self { roots: vec![("/".into(), dist)], idle: Duration::from_secs(600) }
    }
}

/// The whole service: rooms (`POST /rooms` opens one, `GET /rooms` says the server has them,
/// `/room/CODE` is its WebSocket) and the site. Spawns the task that closes idle rooms.
pub fn router(config: &Config) -> (Router, Arc<Rooms>) {
    let rooms = Arc::new(Rooms::new(config.idle));
    tokio::spawn(Rooms::sweep(Arc::downgrade(&rooms)));
    let api = Router::new().route("/rooms", get(available).post(open)).route("/room/{code}", get(join)).with_state(rooms.clone());
    (site::router(&config.roots).merge(api), rooms)
}

/// Serves `config` on `listener` until the process ends (or the future is dropped).
///
/// # Errors
/// The listener fails.
pub async fn serve(listener: tokio::net::TcpListener, config: Config) -> std::io::Result<()> {
    use axum::serve::ListenerExt;
    let (app, _rooms) = router(&config);
    // Poses and drives are small messages sent often: without TCP_NODELAY each waits on the
    // previous one's delayed acknowledgement (tens of milliseconds).
    let listener = listener.tap_io(|tcp| {
        let _ = tcp.set_nodelay(true);
    });
    axum::serve(listener, app).await
}

/// Serves `config` over HTTPS on `listener` with `tls` ([`tls_config`]), until the process ends.
///
/// # Errors
/// The listener fails.
pub async fn serve_tls(listener: std::net::TcpListener, config: Config, tls: TlsConfig) -> std::io::Result<()> {
    let (app, _rooms) = router(&config);
    listener.set_nonblocking(true)?;
    // TCP_NODELAY as in `serve`.
    let acceptor = axum_server::tls_rustls::RustlsAcceptor::new(tls).acceptor(axum_server::accept::NoDelayAcceptor);
    axum_server::from_tcp(listener)?.acceptor(acceptor).serve(app.into_make_service()).await
}

/// A certificate and its key, ready to serve HTTPS.
pub type TlsConfig = axum_server::tls_rustls::RustlsConfig;

/// The TLS setup from the PEM certificate chain in `cert` and the private key in `key`.
///
/// # Errors
/// A file cannot be read or is not a certificate and key that fit each other: the message's first
/// sentence says which file and what is wrong.
pub async fn tls_config(cert: &std::path::Path, key: &std::path::Path) -> std::io::Result<TlsConfig> {
    use std::io::{Error, ErrorKind};
    // One process-wide provider; a second install (tests, a restart in-process) is harmless. ring
    // has no post-quantum key exchange (hence the deprecation): what a class's LAN page needs is a
    // secure context, and ring builds without cmake.
    #[allow(deprecated)]
    let _ = rustls::crypto::ring::default_provider().install_default();
    let read = |path: &std::path::Path, what: &str| {
        std::fs::read(path).map_err(|e| Error::new(e.kind(), format!("The TLS {what} {} cannot be read: {e}.", path.display())))
    };
    let (cert_pem, key_pem) = (read(cert, "certificate")?, read(key, "key")?);
    if !String::from_utf8_lossy(&cert_pem).contains("-----BEGIN CERTIFICATE-----") {
        return Err(Error::new(
            ErrorKind::InvalidData,
            format!("The TLS certificate {} is not a PEM certificate (no BEGIN CERTIFICATE).", cert.display()),
        ));
    }
    if !String::from_utf8_lossy(&key_pem).contains("PRIVATE KEY-----") {
        return Err(Error::new(
            ErrorKind::InvalidData,
            format!("The TLS key {} is not a PEM private key (no BEGIN … PRIVATE KEY).", key.display()),
        ));
    }
    axum_server::tls_rustls::RustlsConfig::from_pem(cert_pem, key_pem).await.map_err(|e| {
        Error::new(
            ErrorKind::InvalidData,
            format!("The TLS certificate {} and key {} do not make a TLS setup: {e}.", cert.display(), key.display()),
        )
    })
}

/// `GET /rooms`: this server has rooms (a static host answers 404, and the page says rooms are off).
async fn available() -> impl IntoResponse {
    axum::Json(serde_json::json!({ "version": physcam_protocol::VERSION }))
}

/// `POST /rooms`: a new room's code and the lecturer's token.
async fn open(State(rooms): State<Arc<Rooms>>) -> Response {
    match rooms.open() {
        Ok((code, token)) => axum::Json(serde_json::json!({ "code": code, "token": token })).into_response(),
        Err(why) => (axum::http::StatusCode::SERVICE_UNAVAILABLE, why).into_response(),
    }
}

/// `GET /room/CODE`: the room's WebSocket.
async fn join(ws: WebSocketUpgrade, Path(code): Path<String>, State(rooms): State<Arc<Rooms>>) -> Response {
    // The frame limit above the protocol's, so that an oversize message is read, refused with its
    // reason and closed here rather than dropped by the transport without one.
    // A read buffer of 1 KiB instead of 128 KiB (a student's messages are a few hundred bytes; a
    // bigger one grows it), and each message written at once rather than gathered: a room holds up
    // to 200 members, and each keeps its buffers.
    ws.max_message_size(4 * physcam_protocol::MAX_MESSAGE_BYTES)
        .max_frame_size(4 * physcam_protocol::MAX_MESSAGE_BYTES)
        .read_buffer_size(1 << 10)
        .write_buffer_size(0)
        .on_upgrade(move |socket| connection::run(socket, code, rooms))
}
