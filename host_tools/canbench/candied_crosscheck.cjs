// Cross-checks diffbot-candecode against a third-party DBC reader, the npm package `candied`.
//
//   npm install candied              # in a scratch directory outside the repository
//   NODE_PATH=<scratch>/node_modules node candied_crosscheck.cjs <dbc> <candump -L log> <diffbot-candecode --json output>
//
// The DBC must load without a single parse error; then every frame of the log that candied decodes must carry
// the same message name and the same value for every signal as diffbot-candecode's JSON line of that log line,
// and every frame candied does not decode must be one diffbot-candecode did not decode either. Signals outside
// their DBC range are skipped (candied clamps them to [min, max], diffbot-candecode reports them as they are).
// Extended frames (8 hex digits) are looked up under the DBC's identifier, which has bit 31 set.
//
// Big-endian (@0) signals: the DBC convention (Vector) gives a Motorola signal's start bit as its most
// significant bit; candied 2.2.0 reads it as the least significant one (bit-dream/candied issue #59), so it
// would decode every such signal from the wrong bits. candied is therefore given a copy of the DBC with each
// Motorola start bit moved to its LSB, and the number of signals moved is printed. CANDIED_AS_IS=1 loads the
// DBC unchanged instead (to see candied's own reading).
// Multiplexed signals (diffbot.dbc's motor frames: `range M`, `u1 m0`, `u1_x10 m1`, ...): candied 2.2.0 parses
// the multiplexer indicators (signal.multiplex is 'M' or 'm<n>') but its decode() returns every signal of the
// message whatever the multiplexer's value. A signal 'm<n>' is taken as present only when the multiplexer's raw
// value, as candied decodes it, is n (the DBC meaning); the absent ones are dropped before comparing, and their
// number is printed.
// Exit status 0 when everything agrees, 1 on a disagreement, 2 on bad usage.
'use strict';
const fs = require('fs');
const { Dbc, Can } = require('candied');

if (process.argv.length !== 5) {
  console.error('usage: candied_crosscheck.cjs <dbc> <candump -L log> <diffbot-candecode --json output>');
  process.exit(2);
}
const [dbcPath, logPath, jsonPath] = process.argv.slice(2);

// A Motorola signal's MSB start bit -> its LSB, walking down the sawtooth numbering (7..0, 15..8, ...).
let moved = 0;
const toLsb = (text) => text.replace(
    /^(\s*SG_\s+\w+\s*(?:\w+\s*)?:\s*)(\d+)\|(\d+)@0/gm, (all, head, start, length) => {
      let p = Number(start);
      for (let k = 1; k < Number(length); k++) p = (p % 8 === 0) ? p + 15 : p - 1;
      moved++;
      return `${head}${p}|${length}@0`;
    });
const text = fs.readFileSync(dbcPath, 'ascii');
const dbc = new Dbc();
const data = dbc.load(process.env.CANDIED_AS_IS === '1' ? text : toLsb(text));
if (dbc.errors.size !== 0) {
  for (const [line, errs] of dbc.errors) console.error(`candied: ${dbcPath}:${line}: ${errs}`);
  process.exit(1);
}
const can = new Can();
can.database = data;

const ours = new Map();
for (const line of fs.readFileSync(jsonPath, 'utf8').split('\n')) {
  if (line.trim() === '') continue;
  const j = JSON.parse(line);
  ours.set(j.line, j);
}

let frames = 0, signals = 0, undecoded = 0, failures = 0, multiplexed_absent = 0;
// The signals of a decoded frame that are present: plain ones, the multiplexer, and 'm<n>' ones whose n is the
// multiplexer's raw value.
const presentSignals = (decoded) => {
  const defs = decoded.boundData.message.signals;
  let selector = null;
  for (const [name, def] of defs) {
    if (def.multiplexer) selector = decoded.boundSignals.get(name).rawValue;
  }
  const present = new Map();
  for (const [name, bound] of decoded.boundSignals) {
    const m = /^m(\d+)$/.exec(defs.get(name).multiplex || '');
    if (m && (selector === null || Number(m[1]) !== selector)) {
      multiplexed_absent++;
      continue;
    }
    present.set(name, bound);
  }
  return present;
};
const fail = (n, what) => { console.error(`${logPath}:${n}: ${what}`); failures++; };
const lines = fs.readFileSync(logPath, 'utf8').split('\n');
lines.forEach((text, index) => {
  const n = index + 1;
  const m = /^\s*\(\d+\.\d+\)\s+\S+\s+([0-9A-Fa-f]{3}|[0-9A-Fa-f]{8})#([0-9A-Fa-f]{0,16})\s*$/.exec(text);
  if (!m) return;  // not a classic data frame: nothing for candied to decode
  const extended = m[1].length === 8;
  const id = extended ? ((parseInt(m[1], 16) | 0x80000000) >>> 0) : parseInt(m[1], 16);
  const payload = (m[2].match(/../g) || []).map((b) => parseInt(b, 16));
  const decoded = can.decode(can.createFrame(id, payload, extended));
  const mine = ours.get(n);
  if (!mine) return fail(n, 'no diffbot-candecode output for this line');
  if (decoded === undefined) {
    undecoded++;
    if (mine.message !== null && mine.dlc_ok !== false) fail(n, `candied did not decode ${mine.message}`);
    return;
  }
  frames++;
  if (decoded.name !== mine.message) return fail(n, `message ${decoded.name} vs ${mine.message}`);
  const names = new Set(Object.keys(mine.signals));
  for (const [name, bound] of presentSignals(decoded)) {
    if (!names.delete(name)) { fail(n, `signal ${name} missing in diffbot-candecode output`); continue; }
    if (mine.out_of_range.includes(name)) continue;
    const a = bound.value, b = mine.signals[name];
    // Written so that NaN (candied's value for bits it cannot place) is a disagreement, not a pass.
    if (!(Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(a)))) {
      fail(n, `${decoded.name}.${name}: candied ${a} vs ${b}`);
      continue;
    }
    signals++;
  }
  for (const name of names) fail(n, `signal ${name} missing in candied output`);
});
console.log(`candied ${require('candied/package.json').version}: ${dbcPath.split('/').pop()} loaded with 0 errors` +
            (moved ? ` (${moved} Motorola start bits moved to the LSB for candied)` : '') + `, ${data.messages.size} ` +
            `messages; ${frames} frames and ${signals} signal values agree, ${undecoded} frames undecoded by both, ` +
            `${failures} disagreements` +
            (multiplexed_absent ? ` (${multiplexed_absent} multiplexed signals absent by their multiplexer)` : ''));
process.exit(failures === 0 ? 0 : 1);
