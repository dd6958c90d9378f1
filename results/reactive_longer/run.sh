#!/usr/bin/env bash
# The reactive recipe trained twice as long (gcil.train --iterations 24000 instead of 12000; everything else the
# reactive set's G-CIL command): each seed's checkpoint, then the reactive tier at 200 trials per scene on the test
# junction as results/reactive_seeds/ plays it, failures.txt, and the paper tier's protocol on the test junction and
# skew. Project commands only; about 12-18 minutes per seed for the training (one torch thread) and 4 for its benchmarks.
# The longer training was chosen on validation only (gcil.ship's scoring; results/README.md, "Trained longer").
# Usage: results/reactive_longer/run.sh SEED [train|bench]; then results/reactive_longer/run.sh - versus
set -euo pipefail
PY=${PY:-python}
S=$1
W=${SHIP_WORK:-data/ship-reactive}
D=${LONGER_WORK:-data/reactive-longer}
OUT=results/reactive_longer
if [ "${2:-train}" = versus ]; then  # beside the reactive set's candidates (12,000 iterations) and the rules
  $PY evaluation/versus.py results/reactive_seeds/gcil-s? $OUT/reactive/gcil-long-s? results/reactive_seeds/set-cil-s? \
      results/reactive_seeds/rules --by-recipe --out $OUT/versus.md
  $PY evaluation/versus.py results/reactive_seeds/gcil-s? $OUT/reactive/gcil-long-s? results/reactive_seeds/rules \
      --by-recipe --by-approach --out $OUT/versus_by_approach.md
  exit 0
fi
if [ "${2:-train}" = train ]; then
  mkdir -p "$D"
  $PY -m gcil.train --data $W/family33-any-rules-lead20.npz $W/cities5-4bf7384c.npz $W/family33x-reactive-c8d49fd6.npz \
    --model gcil --graph n-close --out "$D/gcil-s$S.pt" --features rules --iterations 24000 --eval-every 500 \
    --threads 1 --brake-weight 3.0 --start-weight 4.0 --node-encoder 64 64 --aggregation sum --alpha-m 25 --seed $S --quiet
fi
B="$PY evaluation/benchmark.py --quiet"
C="--method gcil --checkpoint $D/gcil-s$S.pt --no-traces"
for d in reactive paper skew; do rm -rf "$OUT/$d/gcil-long-s$S"; mkdir -p "$OUT/$d"; done
$B --tier reactive --density all --trials 50 --net networks/test/test.net.xml $C --out "$OUT/reactive/gcil-long-s$S" \
   > /dev/null
$PY -m evaluation.failures "$OUT/reactive/gcil-long-s$S" --quiet > "$OUT/reactive/gcil-long-s$S/failures.txt"
$B --density all $C --out "$OUT/paper/gcil-long-s$S" > /dev/null
$B --density all --net networks/skew/skew.net.xml $C --out "$OUT/skew/gcil-long-s$S" > /dev/null
