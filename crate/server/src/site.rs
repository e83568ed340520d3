//! The site: tower-http's `ServeDir`, which serves the precompressed `.br`/`.gz` files `dist/`
//! carries beside the large ones (with `Content-Encoding`; `Vary: accept-encoding` is added), byte
//! ranges, MIME types and `Last-Modified`. Every response says `Cache-Control: no-cache`: the file
//! names carry no hash, so a browser keeps its copy but revalidates it (a 304 when unchanged).

use std::path::PathBuf;

use axum::Router;
use axum::http::{HeaderValue, header};
use tower_http::services::ServeDir;
use tower_http::set_header::SetResponseHeaderLayer;

/// The router for `roots` (URL prefix → folder; `/` last).
pub fn router(roots: &[(String, PathBuf)]) -> Router {
    let dir = |path: &PathBuf| ServeDir::new(path).precompressed_br().precompressed_gzip().append_index_html_on_directories(true);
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
