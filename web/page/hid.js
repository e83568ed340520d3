import { wasm } from './status.js';

// ---- WebHID: 3D mice ----------------------------------------------------------------------
const HID_FILTERS = [0x046d, 0x256f].map((vendorId) => ({ vendorId, usagePage: 0x01, usage: 0x08 }));
const hidDevices = new Map(); // id -> HIDDevice
let nextHidId = 1;

export function hidStatus() {
  if (!('hid' in navigator)) return 'WebHID is not available in this browser: use a desktop Chrome, Edge or Opera. A 3D mouse that shows up as a gamepad still works.';
  if (!window.isSecureContext) return 'WebHID needs a secure page (https or localhost).';
  return 'ok';
}

// Field size and range of the axes, from the report descriptor when it says.
function descriptorFormat(device) {
  for (const c of device.collections || []) {
    for (const report of c.inputReports || []) {
      for (const item of report.items || []) {
        if ((item.usages || []).some((u) => (u & 0xffff) >= 0x30 && (u & 0xffff) <= 0x35) && item.reportSize) {
          return { bits: item.reportSize, max: Math.max(item.logicalMaximum || 0, -(item.logicalMinimum || 0)) };
        }
      }
    }
  }
  return { bits: 0, max: 0 };
}

// Each top-level collection's usage and the input report ids declared in it (children included):
// the app feeds the camera only from the multi-axis collection's reports.
function collectionsOf(device) {
  const ids = (c) => [...(c.inputReports || []).map((r) => r.reportId), ...(c.children || []).flatMap(ids)];
  return (device.collections || []).map((c) => ({ usagePage: c.usagePage, usage: c.usage, reportIds: ids(c) }));
}

async function openDevice(device) {
  for (const d of hidDevices.values()) if (d === device) return;
  try {
    if (!device.opened) await device.open();
  } catch (e) {
    wasm.hid_message(`Could not open ${device.productName || 'the 3D mouse'}: ${e.message}`);
    return;
  }
  const id = nextHidId++;
  hidDevices.set(id, device);
  device.addEventListener('inputreport', (ev) => {
    const d = ev.data;
    wasm.hid_report(id, ev.reportId, new Uint8Array(d.buffer, d.byteOffset, d.byteLength), ev.timeStamp);
  });
  const f = descriptorFormat(device);
  wasm.hid_connected(id, device.vendorId, device.productId, device.productName || '', f.bits, f.max, JSON.stringify(collectionsOf(device)));
}

export async function hidRequest() {
  if (hidStatus() !== 'ok') { wasm.hid_message(hidStatus()); return; }
  try {
    const devices = await navigator.hid.requestDevice({ filters: HID_FILTERS });
    for (const d of devices) await openDevice(d);
  } catch (e) {
    wasm.hid_message(`Connecting the 3D mouse failed: ${e.message}`);
  }
}

export function hidSetup() {
  if (hidStatus() !== 'ok') return;
  navigator.hid.addEventListener('connect', (e) => openDevice(e.device));
  navigator.hid.addEventListener('disconnect', (e) => {
    for (const [id, d] of hidDevices) {
      if (d === e.device) { hidDevices.delete(id); wasm.hid_disconnected(id); }
    }
  });
  navigator.hid.getDevices().then((devices) => devices.forEach(openDevice)).catch(() => {});
}
