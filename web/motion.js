// The phone's motion sensors as a force source: `deviceorientation` (and `devicemotion`'s rotation
// rate where there is one) handed to the app, which turns the tilt from a neutral attitude into a
// torque (crate/input/src/motion.rs). Here: availability, the secure-context rule, iOS's
// permission (asked from the tap that enables it), the listeners, and stopping when the page hides.

let wasm = null;
let listening = false;
let permission = null; // 'granted' | 'denied' once asked

/** Called once the wasm module is ready. */
export function attachMotion(module) {
  wasm = module;
}

const needsPermission = () => typeof DeviceOrientationEvent !== 'undefined' && typeof DeviceOrientationEvent.requestPermission === 'function';

/** What the browser offers: `{available, secure, permission}`. */
export function motionStatus() {
  return {
    available: typeof DeviceOrientationEvent !== 'undefined',
    secure: window.isSecureContext === true,
    permission: permission || (needsPermission() ? 'prompt' : 'unneeded'),
  };
}

const screenAngle = () => {
  const a = screen.orientation && typeof screen.orientation.angle === 'number' ? screen.orientation.angle : window.orientation;
  return typeof a === 'number' && Number.isFinite(a) ? a : 0;
};
// A null angle (a sensor that has none) arrives as NaN: the app ignores it and says so once.
const angle = (v) => (typeof v === 'number' ? v : NaN);

let saidNoSensor = false;
function onOrientation(e) {
  // All three null: the browser's way of saying there is no sensor (desktop Chromium sends one).
  if (e.alpha === null && e.beta === null && e.gamma === null) {
    if (!saidNoSensor) wasm.motion_message('This device sends no attitude: it has no motion sensor, or the browser keeps it from the page.');
    saidNoSensor = true;
    return;
  }
  // The event's time is on the clock the app's frames run on (performance.now()).
  wasm.motion_reading(angle(e.alpha), angle(e.beta), angle(e.gamma), screenAngle(), e.timeStamp || performance.now());
}

function onMotion(e) {
  const r = e.rotationRate;
  if (r) wasm.motion_rate(angle(r.alpha), angle(r.beta), angle(r.gamma));
}

function onVisibility() {
  if (document.visibilityState === 'hidden') wasm.motion_stop();
}

/** The reason motion cannot be used here, or null. */
function refusal() {
  const s = motionStatus();
  if (!s.available) return 'This browser has no motion sensors: phone motion works on a phone or tablet.';
  if (!s.secure) return 'Phone motion needs a secure page: open physcam over HTTPS (or on localhost).';
  return null;
}

/** Starts the source; resolves with `motion()`'s status part, rejects with the reason. Must be
 *  called from a tap where the browser asks for permission (iOS). */
export async function enableMotion() {
  const reason = refusal();
  if (reason) {
    wasm.motion_message(reason);
    throw new Error(reason);
  }
  if (needsPermission() && permission !== 'granted') {
    try {
      permission = await DeviceOrientationEvent.requestPermission();
    } catch (e) {
      permission = 'denied';
    }
    if (permission !== 'granted') {
      const text = 'Phone motion was not allowed: the browser denied access to the motion sensors (allow it in the browser\'s settings for this site, then tap Use motion again).';
      wasm.motion_message(text);
      throw new Error(text);
    }
    // devicemotion shares the permission on iOS; asked where it is separate, refused quietly.
    if (typeof DeviceMotionEvent !== 'undefined' && typeof DeviceMotionEvent.requestPermission === 'function') {
      DeviceMotionEvent.requestPermission().catch(() => {});
    }
  }
  if (!listening) {
    window.addEventListener('deviceorientation', onOrientation);
    window.addEventListener('devicemotion', onMotion);
    document.addEventListener('visibilitychange', onVisibility);
    listening = true;
  }
  wasm.motion_set(true);
  return motionStatus();
}

/** Stops the source: its torque is zero from the next frame. */
export function disableMotion() {
  if (listening) {
    window.removeEventListener('deviceorientation', onOrientation);
    window.removeEventListener('devicemotion', onMotion);
    document.removeEventListener('visibilitychange', onVisibility);
    listening = false;
  }
  wasm.motion_set(false);
}
