// Runs an lnt export's ONNX models in ONNX Runtime (onnxruntime-node) on the
// export's check rows and compares them with lnt's own answers: actions and
// critic values within 1e-5 (relative to the value's size, when it is above
// 1), the abort verdict identical. Usage: node run_onnx.js EXPORT_DIR [--both-verdicts]
// (--both-verdicts: the rows must hold vetoes and allowed actions both).
// Prints the largest differences; exits 1 when any row disagrees.
'use strict';
const fs = require('fs');
const path = require('path');
const ort = require('onnxruntime-node');

const dir = process.argv[2];
const spec = JSON.parse(fs.readFileSync(path.join(dir, 'export.json')));
const rows = JSON.parse(fs.readFileSync(path.join(dir, spec.check)));
const discrete = spec.action_space.kind === 'discrete';
const n = rows.length;
const obsSize = rows[0].observation.length;
const tolerance = 1e-5;

function observations() {
  return new ort.Tensor('float32', Float32Array.from(rows.flatMap((r) => r.observation)), [n, obsSize]);
}
function actionsTensor(key) {
  if (discrete) return new ort.Tensor('int64', BigInt64Array.from(rows.map((r) => BigInt(r[key]))), [n]);
  const width = rows[0][key].length;
  return new ort.Tensor('float32', Float32Array.from(rows.flatMap((r) => r[key])), [n, width]);
}
// Largest difference between the model's numbers and lnt's, |a - b| / max(1, |b|).
function worst(got, wanted) {
  let w = 0;
  wanted.forEach((b, i) => { w = Math.max(w, Math.abs(Number(got[i]) - b) / Math.max(1, Math.abs(b))); });
  return w;
}

async function main() {
  let failed = false;
  for (const agent of ['forward', 'reset']) {
    const model = spec.models[agent + '_policy'];
    if (!model) continue;
    const session = await ort.InferenceSession.create(path.join(dir, model));
    const out = await session.run({ observation: observations() });
    const wanted = rows.flatMap((r) => r[agent + '_action']);
    const error = worst(out.action.data, wanted);
    console.log(`${model}: ${n} rows, largest action difference ${error.toExponential(2)}`);
    if (!(error <= (discrete ? 0 : tolerance))) failed = true;
  }
  if (spec.models.abort_test) {
    const session = await ort.InferenceSession.create(path.join(dir, spec.models.abort_test));
    const out = await session.run({ observation: observations(), action: actionsTensor('proposed_action') });
    const error = worst(out.q_values.data, rows.flatMap((r) => r.q_values));
    const verdicts = rows.filter((r, i) => Boolean(out.abort.data[i]) === r.abort).length;
    const vetoes = rows.filter((r) => r.abort).length;
    console.log(`${spec.models.abort_test}: ${n} rows, largest q difference ${error.toExponential(2)}, ` +
                `${verdicts}/${n} verdicts equal (${vetoes} vetoes), q_min ${out.q_min.data[0]}`);
    if (process.argv[3] === '--both-verdicts' && (vetoes === 0 || vetoes === n)) {
      console.log('the rows hold one verdict only: the comparison would not test the other');
      failed = true;
    }
    if (!(error <= tolerance) || verdicts !== n || out.q_min.data[0] !== Math.fround(spec.abort_test.q_min)) failed = true;
  }
  process.exit(failed ? 1 : 0);
}
main().catch((e) => { console.error(e.message); process.exit(2); });
