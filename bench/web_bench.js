// The wasm build's speed against the native one on the same run: a scene
// simulated for some seconds in Node, single-threaded, whose state hash is the
// native run's (tests/web/same_results.js), so the two did the same work.
// Usage: node --no-experimental-fetch bench/web_bench.js OOZE_JS SCENE SECONDS [KEY=VALUE...]
// Compare with: ooze run SCENE --seconds SECONDS --threads 1 --set KEY=VALUE --report r.json
// (its wall_seconds). docs/PERFORMANCE.md has the figures.
'use strict';
const path = require('path');

const [oozeJs, scene, seconds, ...overrides] = process.argv.slice(2);

require(path.resolve(oozeJs))().then((ooze) => {
  const world = new ooze.World();
  const problem = world.loadBuiltin(scene, overrides.join('\n'));
  if (problem) {
    console.error(problem);
    process.exit(2);
  }
  const end = Number(seconds);
  let particleSubsteps = 0;
  const start = process.hrtime.bigint();
  while (world.time() + 0.5 * world.timeStep() < end) {
    world.step(1);
    particleSubsteps += world.particleCount() * world.lastSubsteps();
  }
  const wall = Number(process.hrtime.bigint() - start) / 1e9;
  console.log(JSON.stringify({
    scene, seconds: end, overrides, particles: world.particleCount(), wall_seconds: wall,
    particle_substeps_per_second: particleSubsteps / wall, state_hash: world.stateHash(),
  }));
});
