#!/usr/bin/env bash
# The CLI demo (the README's run command before the server existed): it installs and builds
# fayin, creates (or reuses) the store fayin.db with the embedded default speaker, synthesizes the paper's
# Table 1 texts into demo/ (CSV trajectories and an SVG plot each), speaks them into WAV files, exports the
# default head as glTF and deforms it for "zhī chī" (one OBJ per frame).
# Idempotent: a second run reuses the build and the store and rewrites demo/.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/deploy/build.sh" release
cd "$root"
fayin=build/release/fayin
mkdir -p demo
texts=(gē nē lē rī dē qī zī zhī hē xī cī chī sī shī)
echo "demo: the paper's Table 1 texts on the default speaker (targets are ENGINEERING ESTIMATES, not measurements)"
for i in "${!texts[@]}"; do
  t=${texts[$i]}
  name=$(printf '%02d' "$((i + 1))")
  "$fayin" synth "$t" --db fayin.db --format csv --out "demo/$name.csv"
  "$fayin" synth "$t" --db fayin.db --format svg --out "demo/$name.svg"
  "$fayin" say "$t" --out "demo/$name.wav" >/dev/null
  echo "  $t: demo/$name.csv demo/$name.svg demo/$name.wav"
done
"$fayin" synth "zhī chī" --db fayin.db --format svg --out demo/zhi-chi.svg
"$fayin" head export --out demo/head.glb
"$fayin" deform "zhī chī" --db fayin.db --out demo/zhi-chi-frames --format obj --fps 25
"$fayin" synth "zhī chī" --db fayin.db --format csv --out demo/zhi-chi.csv
echo "demo: fayin synth \"zhī chī\" --format csv (first frames of demo/zhi-chi.csv; plot demo/zhi-chi.svg):"
head -n 12 demo/zhi-chi.csv
