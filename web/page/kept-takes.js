import { download } from './files.js';
import { wasm } from './status.js';

// ---- takes kept in the browser (IndexedDB) ----------------------------------------------
// One object store, `takes`: {id, name, duration, layers, created, doc} with the document as text
// (parsing it again would lose nothing, but text is what download and the app read).
let takeDb = null;
function openTakeDb() {
  if (takeDb) return takeDb;
  takeDb = new Promise((resolve, reject) => {
    const request = indexedDB.open('physcam', 1);
    request.onupgradeneeded = () => request.result.createObjectStore('takes', { keyPath: 'id' });
    request.onsuccess = () => resolve(request.result);
    request.onerror = () => reject(request.error);
  });
  return takeDb;
}

async function takeTx(mode, work) {
  const db = await openTakeDb();
  return new Promise((resolve, reject) => {
    const tx = db.transaction('takes', mode);
    const result = work(tx.objectStore('takes'));
    tx.oncomplete = () => resolve(result && 'result' in result ? result.result : undefined);
    tx.onerror = () => reject(tx.error);
  });
}

export async function listTakes() {
  const all = (await takeTx('readonly', (store) => store.getAll())) || [];
  all.sort((a, b) => b.created - a.created);
  return all.map(({ id, name, duration, layers, created }) => ({ id, name, duration, layers, created }));
}

export async function publishTakes() {
  try { wasm.api_take_list(JSON.stringify(await listTakes())); } catch (e) { console.warn(`takes list: ${e.message}`); }
}

async function getTake(id) {
  const entry = await takeTx('readonly', (store) => store.get(id));
  if (!entry) throw new Error(`there is no kept take with id ${id}`);
  return entry;
}

export async function putTake(doc) {
  const summary = wasm.api_take_summary(doc); // throws for a bad take
  const id = `${Date.now().toString(36)}-${Math.random().toString(36).slice(2, 8)}`;
  await takeTx('readwrite', (store) => store.put({ id, ...summary, created: Date.now(), doc }));
  await publishTakes();
  return id;
}

export async function takeStore(op, id, arg) {
  try {
    if (op === 'put') {
      await putTake(arg);
    } else if (op === 'delete') {
      await takeTx('readwrite', (store) => store.delete(id));
    } else if (op === 'rename') {
      const entry = await getTake(id);
      const doc = JSON.parse(entry.doc);
      doc.name = arg;
      entry.name = arg;
      entry.doc = JSON.stringify(doc);
      await takeTx('readwrite', (store) => store.put(entry));
    } else if (op === 'open') {
      wasm.api_open_take((await getTake(id)).doc, false, 1, false);
    } else if (op === 'download') {
      const entry = await getTake(id);
      download(`physcam-${entry.name.replace(/[^\w-]/g, '_') || 'take'}.json`, 'application/json', entry.doc);
    }
  } catch (e) {
    wasm.api_take_error(`The kept takes could not be changed: ${e.message}`);
  }
  if (op !== 'put') await publishTakes();
}
