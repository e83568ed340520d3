//! How the camera views and the overview share the window. Browser-free, so the layout is tested
//! natively.

/// A pane of the window, as fractions of its width and height from the top left.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pane {
    /// Left edge, 0..1.
    pub x: f32,
    /// Top edge, 0..1.
    pub y: f32,
    /// Width, 0..1.
    pub w: f32,
    /// Height, 0..1.
    pub h: f32,
}

/// The aspect (width / height) panes aim for: a little wider than square, like a camera's view.
const PANE_ASPECT: f32 = 4.0 / 3.0;

/// `n` panes (1..=5: up to four cameras and the overview) tiled over a window of `aspect`
/// (width / height): a grid whose panes come closest to [`PANE_ASPECT`] — two side by side in a
/// wide window, three in a row, four 2 × 2 —, with a short last row stretched to the full width.
/// In reading order; no pane overlaps another and together they cover the window.
#[must_use]
pub fn grid(n: usize, aspect: f32) -> Vec<Pane> {
    let n = n.max(1);
    let aspect = if aspect.is_finite() && aspect > 0.0 { aspect } else { 1.0 };
    let cost = |a: f32| (a / PANE_ASPECT).ln().abs();
    let mut best = (f32::INFINITY, 1);
    for cols in 1..=n {
        let rows = n.div_ceil(cols);
        if cols * rows - n >= cols {
            continue; // an empty row
        }
        let last = n - cols * (rows - 1);
        // The worst pane decides: a full row's or the stretched last row's.
        let worst = cost(aspect * rows as f32 / cols as f32).max(cost(aspect * rows as f32 / last as f32));
        if worst < best.0 - 1e-6 {
            best = (worst, cols);
        }
    }
    let cols = best.1;
    let rows = n.div_ceil(cols);
    let h = 1.0 / rows as f32;
    let mut panes = Vec::with_capacity(n);
    for r in 0..rows {
        let in_row = if r + 1 == rows { n - cols * (rows - 1) } else { cols };
        let w = 1.0 / in_row as f32;
        for c in 0..in_row {
            panes.push(Pane { x: c as f32 * w, y: r as f32 * h, w, h });
        }
    }
    panes
}
