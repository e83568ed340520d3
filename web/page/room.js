// Rooms: the page's WebSocket to the room server (`/room/CODE` beside the page). The session in
// the wasm speaks the protocol (crate/core/src/room.rs); this module only opens the socket, hands
// in what arrives, sends what the session has to say, and reconnects with backoff when the
// connection drops (a restarted server: the lecturer's page opens its room again with its code and
// token, students and phones rejoin and resync).
import { frames, wasm } from './status.js';

let socket = null;
let wanted = null; // the room code to stay connected to (null: none)
let backoff = 500;
let retry = null;
let pump = null;

// A refusal that another try would only repeat.
const final = (reason) => /token|full|protocol|not a room code|not allowed|first message/.test(reason || '');

function roomUrl(code) {
  const url = new URL(`room/${code}`, new URL('./', location.href));
  url.protocol = url.protocol === 'https:' ? 'wss:' : 'ws:';
  return url;
}

function open() {
  clearTimeout(retry);
  if (!wanted) return;
  const ws = new WebSocket(roomUrl(wanted));
  socket = ws;
  ws.onopen = () => { backoff = 500; wasm.api_room_opened(); send(); };
  ws.onmessage = (e) => { if (typeof e.data === 'string') wasm.api_room_message(e.data); };
  ws.onclose = (e) => {
    if (socket !== ws) return;
    socket = null;
    wasm.api_room_closed(e.reason || undefined);
    if (wanted && !final(e.reason)) {
      retry = setTimeout(open, backoff);
      backoff = Math.min(backoff * 2, 8000);
    }
  };
}

function send() {
  const out = wasm.api_room_outbox();
  if (socket?.readyState === WebSocket.OPEN) for (const text of out) socket.send(text);
}

function stay(code) {
  wanted = code;
  backoff = 500;
  if (socket) { const old = socket; socket = null; old.close(1000, 'another room'); }
  open();
  // What the session says goes out as soon as it is said (the session queues it in its frame).
  pump ??= setInterval(send, 10);
}

async function connected(timeoutMs = 10000) {
  const until = performance.now() + timeoutMs;
  while (performance.now() < until) {
    const r = wasm.api_room();
    if (r?.connected) return r;
    if (r?.closedBecause && final(r.closedBecause)) throw new Error(`The room refused this page: ${r.closedBecause}.`);
    await frames(1);
  }
  throw new Error('The room server did not answer within 10 s.');
}

/** Whether this page's server has rooms, and if not, why (one sentence). */
export async function roomsAvailable() {
  try {
    const r = await fetch(new URL('rooms', new URL('./', location.href)));
    if (r.ok) return null;
    return 'Rooms are off: this page is served without a room server (a static host); serve it with `cargo xtask serve` or physcam-server.';
  } catch (e) {
    return `Rooms are off: the server cannot be reached (${e.message}).`;
  }
}

/** Opens a room as its lecturer. */
export async function openRoom({ name = 'lecturer' } = {}) {
  let r;
  try {
    r = await fetch(new URL('rooms', new URL('./', location.href)), { method: 'POST' });
  } catch (e) {
    throw new Error(`Rooms are off: the server cannot be reached (${e.message}).`);
  }
  if (!r.ok) throw new Error((await roomsAvailable()) || `The room could not be opened: the server answered ${r.status} ${r.statusText}.`);
  const { code, token } = await r.json();
  wasm.api_room_open(code, token, name);
  await frames(1);
  stay(code);
  return connected();
}

/** Joins room `code` as a student or a phone. */
export async function joinRoom(code, { as = 'student', name = '' } = {}) {
  wasm.api_room_join(String(code), as, name); // throws for a bad code
  await frames(1);
  stay(String(code).trim().toUpperCase());
  return connected();
}

/** Leaves the room. */
export async function leaveRoom() {
  wanted = null;
  clearTimeout(retry);
  clearInterval(pump);
  pump = null;
  if (socket) { const old = socket; socket = null; old.close(1000, 'left'); }
  wasm.api_room_leave();
  await frames(2);
}

/** The panel's requests (`physcamPage.room(op, arg)`): errors are said over the view. */
export function roomFromPanel(op, arg) {
  const said = (e) => wasm.api_room_error(e.message);
  if (op === 'open') openRoom({ name: arg || 'lecturer' }).catch(said);
  else if (op === 'join') joinRoom(arg).catch(said);
  else if (op === 'leave') leaveRoom().catch(said);
}
