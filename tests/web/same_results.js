// The wasm build gives the native build's results bit for bit: each scene run
// for 1 s in ooze.js has the state_hash that `ooze run SCENE --seconds 1`
// reports. Usage: node --no-experimental-fetch same_results.js OOZE_JS OOZE_BINARY
'use strict';
const {execFileSync} = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');

const [oozeJs, nativeBinary] = process.argv.slice(2);
const scenes = ['dam_break', 'two_fluids', 'jelly_drop', 'floating_boxes'];
const seconds = 1;

function nativeHash(scene) {
  const report = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'ooze-web-')), 'report.json');
  execFileSync(nativeBinary, ['run', scene, '--seconds', String(seconds), '--quiet', '--report', report]);
  return JSON.parse(fs.readFileSync(report, 'utf8')).state_hash;
}

// The same stopping rule as `ooze run`: step until within half a step of the end.
function wasmHash(ooze, scene) {
  const world = new ooze.World();
  const problem = world.loadBuiltin(scene, '');
  if (problem) throw new Error(`${scene}: ${problem}`);
  while (world.time() + 0.5 * world.timeStep() < seconds) world.step(1);
  if (world.failed()) throw new Error(`${scene}: ${world.failure()}`);
  const hash = world.stateHash();
  world.delete();
  return hash;
}

require(path.resolve(oozeJs))().then((ooze) => {
  let failures = 0;
  for (const scene of scenes) {
    const native = nativeHash(scene), wasm = wasmHash(ooze, scene);
    const same = native === wasm;
    if (!same) ++failures;
    console.log(`${same ? 'same' : 'DIFFERENT'}  ${scene}: native ${native}, wasm ${wasm}`);
  }
  process.exit(failures ? 1 : 0);
}, (error) => {
  console.error(error);
  process.exit(1);
});
