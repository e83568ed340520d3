// Device pixels: the canvas's drawing buffer is its CSS size × the pixel ratio the page draws at,
// so that egui's point is one CSS pixel and text is sharp on a Retina laptop or a phone.
//
// eframe sizes the buffer from a ResizeObserver's `devicePixelContentBoxSize`, which some browsers
// report in CSS pixels (Chromium under device emulation does; so the UI came out twice too big at
// devicePixelRatio 2), and takes its points-per-pixel from `window.devicePixelRatio`. This file
// gives both one value: the ratio the page draws at, `min(devicePixelRatio, MAX_PIXEL_RATIO)`,
// and sets the buffer after eframe's observer has run (observers run in the order they were made).

/** Above 2 the difference is hard to see on a phone, and each frame fills 2.25× the pixels at 3. */
export const MAX_PIXEL_RATIO = 2;

const descriptor = Object.getOwnPropertyDescriptor(window, 'devicePixelRatio')
  || Object.getOwnPropertyDescriptor(Object.getPrototypeOf(window), 'devicePixelRatio');
/** The screen's own ratio (browser zoom included). */
const screenRatio = () => {
  const r = descriptor && descriptor.get ? descriptor.get.call(window) : 1;
  return r > 0 && Number.isFinite(r) ? r : 1;
};

/** The ratio the page draws at: what eframe reads as `devicePixelRatio` from now on. */
export function pixelRatio() {
  return Math.min(screenRatio(), MAX_PIXEL_RATIO);
}

/** Makes `window.devicePixelRatio` the drawing ratio. Called before the wasm starts. */
export function capPixelRatio() {
  if (!descriptor || !descriptor.configurable) return;
  Object.defineProperty(window, 'devicePixelRatio', { configurable: true, enumerable: true, get: pixelRatio });
}

/** Keeps `canvas`'s buffer at its CSS size × the drawing ratio: on a resize, and on a change of
 *  the screen's ratio (a window dragged to another monitor, browser zoom), which need not resize
 *  it in CSS pixels. Called after eframe's runner started (so its observer runs first; eframe's own
 *  handler of a ratio change scales the buffer from its start ratio, and this one runs after it). */
export function keepBufferSized(canvas) {
  let kept = null; // the size fit() left, to see a later change by someone else
  const fit = () => {
    sizeBuffer(canvas);
    kept = [canvas.width, canvas.height];
  };
  new ResizeObserver(fit).observe(canvas, { box: 'content-box' });
  // A change of ratio is looked for each frame: a `(resolution: Ndppx)` media query's change event
  // does not fire everywhere (not under Chromium's device emulation), and a property read is cheap.
  let last = screenRatio();
  // And the buffer itself: after a change of ratio eframe may size it again a frame later (on
  // WebGL2, from its start ratio: twice too big), with no resize for the observer to see.
  const watchRatio = () => {
    if (screenRatio() !== last || (kept && (canvas.width !== kept[0] || canvas.height !== kept[1]))) {
      last = screenRatio();
      fit();
    }
    requestAnimationFrame(watchRatio);
  };
  requestAnimationFrame(watchRatio);
  fit();
}

/** Sets `canvas`'s buffer to its CSS size × the drawing ratio (eframe's own size where it agrees to
 *  a pixel: setting the size clears the buffer). Called once before the renderer's context is made
 *  too, so that the context is made at the size it draws at: a context's buffer resized after it is
 *  made waits for the GPU process (docs/performance.md). */
export function sizeBuffer(canvas) {
  const rect = canvas.getBoundingClientRect();
  const r = pixelRatio();
  const w = Math.max(1, Math.round(rect.width * r));
  const h = Math.max(1, Math.round(rect.height * r));
  if (Math.abs(canvas.width - w) > 1 || Math.abs(canvas.height - h) > 1) {
    canvas.width = w;
    canvas.height = h;
  }
}

/** What `physcam.layout()` reports of the canvas: ratios and sizes now. */
export function bufferInfo(canvas) {
  const rect = canvas.getBoundingClientRect();
  return {
    ratio: pixelRatio(),
    screenRatio: screenRatio(),
    css: [rect.width, rect.height],
    buffer: [canvas.width, canvas.height],
  };
}

/** Whether the main pointer is a finger (a phone or tablet). */
export function coarsePointer() {
  return matchMedia('(pointer: coarse)').matches;
}
