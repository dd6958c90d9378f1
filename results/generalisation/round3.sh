#!/usr/bin/env bash
# Third round: rank the recipes on validation junctions (never the test junction or skew),
# and a larger junction family. Run after run.sh (it reuses its checkpoints in $WORK/$WORK2).
# Validation: family members 9-11 and 36-41 (seed 0), never trained on; 8 seeds per scene.
set -euo pipefail
PY=${PY:-python}
WORK=${WORK:-data/generalisation}
WORK2=${WORK2:-data/g2}
WORK3=${WORK3:-data/g3}
OUT=results/generalisation
SEEDS=${SEEDS:-"0 1 2"}
ITER=${ITER:-6000}
mkdir -p "$WORK3"
fam() { for k in "$@"; do printf '%s/family/family-0-%03d/family-0-%03d.net.xml ' "$WORK" "$k" "$k"; done; }
[ -d "$WORK/family/family-0-041" ] || $PY networks/family.py --first 12 --count 30 --seed 0 --out "$WORK/family" > /dev/null
VAL=$(fam 9 10 11 36 37 38 39 40 41)
TRAIN_BIG=$(fam 0 1 2 3 4 5 6 7 8 $(seq 12 35))

# G-CIL with the shipped recipe's options (route features, sum aggregation, alpha 25 m, one
# torch thread) on DATA, seeds $SEEDS, into $WORK3/TAG-s<seed>.pt; then the three scored on
# the validation members into $OUT/CSV.   encsum DATA TAG CSV ITERATIONS ENCODER_WIDTHS...
encsum() {
  local data=$1 tag=$2 csv=$3 iters=$4 cks="" ck s
  shift 4
  for s in $SEEDS; do
    ck="$WORK3/$tag-s$s.pt"; cks+=" $ck"
    [ -f "$ck" ] || $PY -m gcil.train --data "$data" --model gcil --features route --node-encoder "$@" \
        --aggregation sum --alpha-m 25 --threads 1 --seed "$s" --iterations "$iters" --eval-every 500 --out "$ck" \
        --quiet > /dev/null
  done
  # shellcheck disable=SC2086
  OMP_NUM_THREADS=1 $PY -m gcil.validate $cks --val-net $VAL --trials 8 --csv "$OUT/$csv" > /dev/null
}

# (a) every round-1/2 recipe trained on the family, three seeds, scored on the validation members
ranked() {
  cks=""
  for s in $SEEDS; do
    cks+=" $WORK/gcil-family-paper-s$s.pt $WORK/gcil-family-route-s$s.pt"
    for tag in gcil-a25 gcil-sum gcil-enc gcil-encsum nn-cil set-cil; do cks+=" $WORK2/$tag-family-route-s$s.pt"; done
    cks+=" $WORK2/gcil-encsum-plus-s$s.pt"
  done
  # shellcheck disable=SC2086
  OMP_NUM_THREADS=1 $PY -m gcil.validate $cks --val-net $VAL --trials 8 --csv "$OUT/validation-round12.csv" > /dev/null
}
# (b) the encoder/sum/alpha-25 recipe on 33 family members (9 before), three seeds
bigger() {
  # shellcheck disable=SC2086
  [ -f "$WORK3/family33.npz" ] || $PY -m gcil.collect --out "$WORK3/family33.npz" --episodes 15 --net $TRAIN_BIG \
      --random-scenes 40 --noise-prob 0.3 --noise-max 0.3 --quiet > /dev/null
  encsum "$WORK3/family33.npz" gcil-encsum-family33 validation-family33.csv "$ITER" 64 64
}
# (c) (b) with twice the optimiser steps (more data may carry a longer training)
long() {
  encsum "$WORK3/family33.npz" gcil-encsum-family33-12k validation-family33-12k.csv 12000 64 64
}
# (d) a wider per-node encoder (128 128) on the 9 members
wide() {
  encsum "$WORK/family.npz" gcil-encsum128-family validation-encsum128.csv "$ITER" 128 128
}
# (e) the 9 members with more sampled traffic per junction (200 scenes, 20 episodes of each
# training scene; 60 and 30 before): the failures on validation are collisions with agents
# the training scenes never hold (bicycles from the right, oncoming cars on a left turn)
traffic() {
  TRAIN_NETS=$(fam 0 1 2 3 4 5 6 7 8)
  # shellcheck disable=SC2086
  [ -f "$WORK3/family-traffic.npz" ] || $PY -m gcil.collect --out "$WORK3/family-traffic.npz" --episodes 20 \
      --net $TRAIN_NETS --random-scenes 200 --noise-prob 0.3 --noise-max 0.3 --quiet > /dev/null
  encsum "$WORK3/family-traffic.npz" gcil-encsum-traffic validation-traffic.csv "$ITER" 64 64
}
# (f) DAgger on the shipped recipe with a larger expert share (0.8 instead of 0.5): the
# mixture stays nearer the expert's states, whose labels the learner fits best
dagger08() {
  TRAIN_NETS=$(fam 0 1 2 3 4 5 6 7 8)
  for s in $SEEDS; do
    # shellcheck disable=SC2086
    $PY -m gcil.dagger --data "$WORK/family.npz" --net $TRAIN_NETS --val-net $VAL --out "$WORK3/dagger08-s$s" \
        --model gcil --features route --node-encoder 64 64 --aggregation sum --alpha-m 25 --threads 1 \
        --iterations 1 --beta 0.8 --episodes 10 --random-scenes 30 --train-iterations $ITER --val-trials 8 \
        --seed $s --quiet --resume > /dev/null &
    [ "$s" = 1 ] && wait
  done
  wait
  for s in $SEEDS; do cp "$WORK3/dagger08-s$s/dagger.csv" "$OUT/dagger08-s$s.csv"; done
}
# (g) the shipped recipe with an intent-blind labeller (gcil.collect --expert-intent any): the
# expert allows for any movement of an agent, as the learner, which cannot see intentions, must
intent() {
  TRAIN_NETS=$(fam 0 1 2 3 4 5 6 7 8)
  # shellcheck disable=SC2086
  [ -f "$WORK3/family-intent.npz" ] || $PY -m gcil.collect --out "$WORK3/family-intent.npz" --episodes 30 \
      --net $TRAIN_NETS --random-scenes 60 --noise-prob 0.3 --noise-max 0.3 --expert-intent any --workers 2 \
      --quiet > /dev/null
  encsum "$WORK3/family-intent.npz" gcil-encsum-intent validation-intent.csv "$ITER" 64 64
}
# (h) (g) and (f) together: the intent-blind labeller for the demonstrations and for DAgger
intent_dagger() {
  TRAIN_NETS=$(fam 0 1 2 3 4 5 6 7 8)
  for s in $SEEDS; do
    # shellcheck disable=SC2086
    $PY -m gcil.dagger --data "$WORK3/family-intent.npz" --net $TRAIN_NETS --val-net $VAL \
        --out "$WORK3/dagger08-intent-s$s" --model gcil --features route --node-encoder 64 64 --aggregation sum \
        --alpha-m 25 --threads 1 --iterations 1 --beta 0.8 --episodes 10 --random-scenes 30 --expert-intent any \
        --train-iterations $ITER --val-trials 8 --seed $s --quiet --resume > /dev/null &
    [ "$s" = 1 ] && wait
  done
  wait
  for s in $SEEDS; do cp "$WORK3/dagger08-intent-s$s/dagger.csv" "$OUT/dagger08-intent-s$s.csv"; done
}
# (i) two more seeds (3, 4) of the shipped recipe and of (g), for a five-seed comparison
more_seeds() {
  local cks="" ck s
  for s in 3 4; do
    ck="$WORK3/gcil-encsum-family-route-s$s.pt"; cks+=" $ck"
    [ -f "$ck" ] || $PY -m gcil.train --data "$WORK/family.npz" --model gcil --features route --node-encoder 64 64 \
        --aggregation sum --alpha-m 25 --threads 1 --seed $s --iterations $ITER --eval-every 500 --out "$ck" \
        --quiet > /dev/null &
    ck="$WORK3/gcil-encsum-intent-s$s.pt"; cks+=" $ck"
    [ -f "$ck" ] || $PY -m gcil.train --data "$WORK3/family-intent.npz" --model gcil --features route \
        --node-encoder 64 64 --aggregation sum --alpha-m 25 --threads 1 --seed $s --iterations $ITER --eval-every 500 \
        --out "$ck" --quiet > /dev/null &
    wait
  done
  # shellcheck disable=SC2086
  OMP_NUM_THREADS=1 $PY -m gcil.validate $cks --val-net $VAL --trials 8 --csv "$OUT/validation-more-seeds.csv" > /dev/null
}
# every recipe's validation scores in one table (mean [min-max] over seeds)
summary() {
  $PY -m gcil.validate --summary "$OUT"/validation-*.csv --out "$OUT/validation.md"
}
# stages given as arguments run side by side (default: all, then the summary)
stages=("$@"); [ ${#stages[@]} -gt 0 ] || stages=(ranked bigger long wide traffic dagger08 intent intent_dagger more_seeds)
pids=()
for stage in "${stages[@]}"; do "$stage" & pids+=($!); done
for p in "${pids[@]}"; do wait "$p"; done
[ "${stages[*]}" = summary ] || summary
