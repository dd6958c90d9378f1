#!/usr/bin/env bash
# DAgger in reactive traffic from the reactive set's G-CIL candidates (gcil.ship --set reactive's seed 0-2
# candidates, in SHIP_WORK), then each run's best iteration (chosen by DAgger on the validation members'
# crossing twins, reactive tier, every approach) on the test junction in both tiers, on skew and the training scenes. Project commands only;
# about 30-55 minutes per seed for DAgger (two iterations on one torch thread) and 2-4 for its benchmarks.
# Usage: results/dagger_reactive/run.sh SEED [dagger|bench]; then results/dagger_reactive/run.sh - versus
set -euo pipefail
PY=${PY:-python}
S=$1
W=${SHIP_WORK:-data/ship-family}
D=${DAGGER_WORK:-data/dagger-reactive}
OUT=results/dagger_reactive
if [ "${2:-dagger}" = versus ]; then  # every seed played, beside the candidates' three seeds, Set-CIL's and the rules
  $PY evaluation/versus.py results/reactive_seeds/gcil-s? $OUT/reactive/gcil-dagger-s? results/reactive_seeds/set-cil-s? \
      results/reactive_seeds/rules --by-recipe --out $OUT/versus.md
  $PY evaluation/versus.py results/reactive_seeds/gcil-s? $OUT/reactive/gcil-dagger-s? results/reactive_seeds/rules \
      --by-recipe --by-approach --out $OUT/versus_by_approach.md
  exit 0
fi
if [ "${2:-dagger}" = dagger ]; then
  TRAIN_X=$(ls $W/family-crossings/family-0-0{00,01,02,03,04,05,06,07,08,12,13,14,15,16,17,18,19,20,21,22,23,24,25,26,27,28,29,30,31,32,33,34,35}/*.net.xml)
  VAL_X=$(ls $W/family-crossings/family-0-0{09,10,11,36,37,38,39,40,41}/*.net.xml)
  $PY -m gcil.dagger --data $W/family33-any-rules-lead20.npz $W/cities5-fed86e7c.npz $W/family33x-reactive-5521489b.npz \
    --init $W/gcil-s$S.pt --model gcil --graph n-close --features rules --node-encoder 64 64 --aggregation sum \
    --alpha-m 25 --brake-weight 3.0 --threads 1 --train-iterations 12000 --eval-every 500 --seed $S \
    --net $TRAIN_X --val-net $VAL_X \
    --agent-mode right-of-way --violators 0.3 --flow 150 --pedestrians 60 --ego-approach all --expert-intent any \
    --leader-prob 0.2 --episodes 1 --random-scenes 3 --iterations 2 --beta 0.5 \
    --val-tier reactive --val-ego-approach all --val-trials 2 --out $D/gcil-s$S --quiet
fi
B="$PY evaluation/benchmark.py --quiet"
C="--method gcil --checkpoint $D/gcil-s$S/best.pt --no-traces"
for d in reactive paper skew train_scenes; do rm -rf "$OUT/$d/gcil-dagger-s$S"; mkdir -p "$OUT/$d"; done
$B --tier reactive --density all --trials 50 --net networks/test/test.net.xml $C --out "$OUT/reactive/gcil-dagger-s$S" \
   > /dev/null
$B --density all $C --out "$OUT/paper/gcil-dagger-s$S" > /dev/null
$B --density all --net networks/skew/skew.net.xml $C --out "$OUT/skew/gcil-dagger-s$S" > /dev/null
$B --density train $C --out "$OUT/train_scenes/gcil-dagger-s$S" > /dev/null
cp "$D/gcil-s$S/dagger.csv" "$OUT/dagger-s$S.csv"
