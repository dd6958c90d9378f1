#!/usr/bin/env bash
# DAgger in reactive traffic from G-CIL at 24,000 iterations (gcil.ship --set reactive --iterations 24000 --only gcil's
# seed 0-2 candidates, in LONGER_SHIP_WORK: the collection the other 24,000-iteration checkpoints of
# results/reactive_longer/ were trained on). One iteration, the learner driving three steps in four (--beta 0.25),
# retrained from scratch for 24,000 steps with the recipe's options; rollouts on the training members' crossing twins
# from every approach in the reactive tier's traffic; DAgger keeps the better of the candidate and its iteration on
# the validation twins (reactive tier, every approach). Then iteration 1 on the middle-left validation probe
# (results/middle_left_probe/'s trials; the candidates' rows are its reactive_longer-gcil.csv); and when DAgger
# chose iteration 1, that checkpoint held out:
# the reactive tier at 200 trials per scene on the test junction with failures.txt, the paper tier's protocol on the
# test junction and skew (when it kept the candidate, choice-sSEED.txt says so: its benchmarks are
# results/reactive_longer's). Project commands only; about 20 minutes per seed for DAgger (one torch thread, two
# runs at a time: 10 GB of memory each), 2 for the probe, 4 for the benchmarks.
# Usage: results/dagger_longer/run.sh SEED [dagger|bench]; then results/dagger_longer/run.sh - versus
set -euo pipefail
PY=${PY:-python}
S=$1
W=${LONGER_SHIP_WORK:-data/ship-reactive24}
D=${DAGGER_WORK:-data/dagger-longer}
OUT=results/dagger_longer
L=results/reactive_longer/reactive
N=gcil-dagger-long-s$S
VAL_X=$(ls $W/family-crossings/family-0-0{09,10,11,36,37,38,39,40,41}/*.net.xml)  # the nine validation twins
if [ "${2:-dagger}" = versus ]; then  # the probe's seeds pooled; the held-out tables when DAgger chose an iteration
  $PY -m gcil.validate --summary results/middle_left_probe/expert.csv results/middle_left_probe/reactive_longer-gcil.csv \
      $OUT/probe-gcil-dagger1-s?.csv --out $OUT/probe.md
  compgen -G "$OUT/reactive/gcil-dagger-long-s?" > /dev/null || exit 0
  $PY evaluation/versus.py $L/gcil-long-s? $OUT/reactive/gcil-dagger-long-s? $L/gcil-star-long-s? $L/nn-cil-long-s? \
      $L/set-cil-long-s? $L/attn-cil-long-s? results/reactive_seeds/rules --by-recipe --reference gcil-long \
      --csv $OUT/versus.csv --out $OUT/versus.md
  exit 0
fi
if [ "${2:-dagger}" = dagger ]; then
  TRAIN_X=$(ls $W/family-crossings/family-0-0{00,01,02,03,04,05,06,07,08,12,13,14,15,16,17,18,19,20,21,22,23,24,25,26,27,28,29,30,31,32,33,34,35}/*.net.xml)
  $PY -m gcil.dagger --data $W/family33-any-rules-lead20.npz $W/cities5-4bf7384c.npz $W/family33x-reactive-c8d49fd6.npz \
    --init $W/gcil-s$S.pt --model gcil --graph n-close --features rules --node-encoder 64 64 --aggregation sum \
    --alpha-m 25 --brake-weight 3.0 --start-weight 4.0 --threads 1 --train-iterations 24000 --eval-every 500 \
    --seed $S --net $TRAIN_X --val-net $VAL_X \
    --agent-mode right-of-way --violators 0.3 --flow 150 --pedestrians 60 --ego-approach all --expert-intent any \
    --leader-prob 0.2 --episodes 1 --random-scenes 3 --iterations 1 --beta 0.25 \
    --val-tier reactive --val-ego-approach all --val-trials 2 --out $D/gcil-s$S --quiet
fi
mkdir -p $OUT
cp "$D/gcil-s$S/dagger.csv" "$OUT/dagger-s$S.csv"
cp "$D/gcil-s$S/iter-1.pt" "$D/gcil-dagger1-s$S.pt"  # named by seed, so the probe's summary pools the seeds
# shellcheck disable=SC2086
$PY -m gcil.validate "$D/gcil-dagger1-s$S.pt" --val-net $VAL_X --tier reactive --ego-approach all --scene middle-left \
    --trials 10 --seed 0 --csv "$OUT/probe-gcil-dagger1-s$S.csv" > "$OUT/probe-gcil-dagger1-s$S.txt"

for d in reactive paper skew; do rm -rf "$OUT/$d/$N"; done
if cmp -s "$D/gcil-s$S/best.pt" "$W/gcil-s$S.pt"; then  # DAgger kept the candidate: its benchmarks are reactive_longer's
  echo "seed $S: DAgger kept the candidate on validation (best.pt is $W/gcil-s$S.pt); its held-out benchmarks are" \
       "results/reactive_longer's gcil-long-s$S" > "$OUT/choice-s$S.txt"
  exit 0
fi
echo "seed $S: DAgger chose iteration 1 on validation" > "$OUT/choice-s$S.txt"
B="$PY evaluation/benchmark.py --quiet"
C="--method gcil --checkpoint $D/gcil-s$S/best.pt --no-traces"
for d in reactive paper skew; do mkdir -p "$OUT/$d"; done
$B --tier reactive --density all --trials 50 --net networks/test/test.net.xml $C --out "$OUT/reactive/$N" > /dev/null
$PY -m evaluation.failures "$OUT/reactive/$N" --quiet > "$OUT/reactive/$N/failures.txt"
$B --density all $C --out "$OUT/paper/$N" > /dev/null
$B --density all --net networks/skew/skew.net.xml $C --out "$OUT/skew/$N" > /dev/null
