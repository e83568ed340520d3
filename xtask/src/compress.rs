//! `dist/`'s precompressed copies: `.br` and `.gz` beside each file a browser fetches, as a real
//! host serves them, at the compressors' best for the wasm.

use std::path::{Path, PathBuf};

use crate::Result;

/// Writes `.br` and `.gz` beside each of `dist/`'s files over 1 KB that a browser fetches, as a
/// real host serves them; returns the wasm's compressed sizes.
pub fn precompress(dist: &Path) -> Result<(usize, usize)> {
    let files = fetched(dist);
    // One thread a file: the two wasm builds' zopfli passes dominate, and run side by side.
    let sizes = std::thread::scope(|scope| {
        let jobs: Vec<_> = files.iter().map(|file| scope.spawn(move || compress_beside(file))).collect();
        jobs.into_iter().map(|j| j.join().unwrap_or_else(|_| Err("a compression thread panicked".into()))).collect::<Result<Vec<_>>>()
    })?;
    let wasm = files.iter().zip(sizes).find(|(f, _)| f.ends_with("pkg/physcam_viewer_bg.wasm")).map_or((0, 0), |(_, s)| s);
    Ok(wasm)
}

/// The files of `dist/` a browser fetches.
fn fetched(dist: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = ["index.html", "physcam.d.ts"].iter().map(|f| dist.join(f)).filter(|f| f.exists()).collect();
    // The page's scripts (bundled, or the modules of an unbundled copy), the builds, the decoders.
    for dir in [".", "page", "pkg", "pkg-webgl2", "decoders"] {
        let Ok(entries) = std::fs::read_dir(dist.join(dir)) else { continue };
        for entry in entries.flatten() {
            let p = entry.path();
            if p.extension().is_some_and(|e| e == "wasm" || e == "js") {
                files.push(p);
            }
        }
    }
    files
}

/// Removes the `.br` and `.gz` beside `dist/`'s files (a build's copies are wrong for the next).
pub fn remove_precompressed(dist: &Path) -> Result {
    for file in fetched(dist) {
        let name = file.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        for copy in [file.with_file_name(format!("{name}.br")), file.with_file_name(format!("{name}.gz"))] {
            match std::fs::remove_file(&copy) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(format!("could not remove the stale {}: {e}", copy.display()));
                }
                _ => {}
            }
        }
    }
    Ok(())
}

/// Writes `file.br` and `file.gz` (files under 1 KB are left as they are); returns (br, gz) sizes.
fn compress_beside(file: &Path) -> Result<(usize, usize)> {
    use std::io::Write as _;
    let bytes = std::fs::read(file).map_err(|e| format!("reading {}: {e}", file.display()))?;
    if bytes.len() < 1024 {
        return Ok((bytes.len(), bytes.len()));
    }
    let name = file.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let (gz_path, br_path) = (file.with_file_name(format!("{name}.gz")), file.with_file_name(format!("{name}.br")));
    // Unchanged since the last dist (the build is deterministic): the slow passes are skipped.
    if let (Ok(old_gz), Ok(old_br)) = (std::fs::read(&gz_path), std::fs::metadata(&br_path)) {
        let mut unpacked = Vec::new();
        if std::io::Read::read_to_end(&mut flate2::read::GzDecoder::new(old_gz.as_slice()), &mut unpacked).is_ok() && unpacked == bytes {
            return Ok((old_br.len() as usize, old_gz.len()));
        }
    }
    let gz = if bytes.len() > 1 << 20 {
        // The wasm builds: zopfli, smaller than flate2's best; one iteration (more gain little for
        // much more time).
        let options = zopfli::Options { iteration_count: std::num::NonZeroU64::MIN, ..Default::default() };
        let mut gz = Vec::new();
        zopfli::compress(options, zopfli::Format::Gzip, bytes.as_slice(), &mut gz).map_err(|e| e.to_string())?;
        gz
    } else {
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
        gz.write_all(&bytes).map_err(|e| e.to_string())?;
        gz.finish().map_err(|e| e.to_string())?
    };
    let mut br = Vec::new();
    // The WebGPU build, the first frame's download, at brotli's best (11); the WebGL2 build at 10
    // (most of 11's gain in a fraction of its time); the small files at 9 (docs/performance.md).
    let quality = if file.ends_with("pkg/physcam_viewer_bg.wasm") {
        11
    } else if bytes.len() > 1 << 20 {
        10
    } else {
        9
    };
    let params = brotli::enc::BrotliEncoderParams { quality, lgwin: 24, ..Default::default() };
    brotli::BrotliCompress(&mut bytes.as_slice(), &mut br, &params).map_err(|e| e.to_string())?;
    // The .br first: a .gz is the sign that both are written.
    std::fs::write(&br_path, &br).map_err(|e| e.to_string())?;
    std::fs::write(&gz_path, &gz).map_err(|e| e.to_string())?;
    Ok((br.len(), gz.len()))
}
