import { markGpuLost, showFatal } from './status.js';

// ---- a lost GPU ---------------------------------------------------------------------------
// eframe cannot rebuild its surface and GPU resources after a loss, so the page says what happened,
// keeps what the autosave holds (parameters, gains, scene) and offers a reload.
function gpuWasLost(what) {
  showFatal('physcam lost its graphics device', `${what} Your parameters, gains and scene are saved: reload to continue.`);
  markGpuLost();
  window.physcamGpuLost = what;
}

export function watchGpu(canvas) {
  canvas.addEventListener('webglcontextlost', (e) => {
    e.preventDefault(); // lets the browser restore the context, and says the page handles it
    gpuWasLost('The WebGL context was lost (a GPU reset, a driver update or too many open tabs).');
  });
  if (navigator.gpu && typeof GPUAdapter !== 'undefined') {
    const request = GPUAdapter.prototype.requestDevice;
    GPUAdapter.prototype.requestDevice = async function (...args) {
      const device = await request.apply(this, args);
      window.physcamGpuDevice = device; // for tests that simulate a loss
      device.lost.then((info) => {
        if (!unloading) gpuWasLost(`The WebGPU device was lost (${info.reason || 'unknown'}: ${info.message || 'no message'}).`);
      });
      return device;
    };
  }
}
let unloading = false;
window.addEventListener('pagehide', () => { unloading = true; });

let webgl2 = null;
export function webgl2Available() {
  webgl2 ??= !!document.createElement('canvas').getContext('webgl2');
  return webgl2;
}
