#!/usr/bin/env bash
# Generalisation experiment: G-CIL with the paper's or the route feature set, trained on the
# training junction only or on a family of authored junctions, three training seeds each;
# evaluated on the held-out test junction (never trained on, never used to choose).
# Run from the repository root with the project installed. Scratch files (family nets,
# datasets, checkpoints) go to $WORK (default: data/generalisation, not in git); the
# benchmark folders and the table to results/generalisation/.
set -euo pipefail
PY=${PY:-python}
WORK=${WORK:-data/generalisation}
OUT=results/generalisation
ITER=${ITER:-6000}
SEEDS=${SEEDS:-"0 1 2"}
mkdir -p "$WORK" "$OUT"

# the family: members 0-8 train, 9-11 are kept for validation (not used by this script)
[ -d "$WORK/family" ] || $PY networks/family.py --count 12 --seed 0 --out "$WORK/family" > /dev/null
TRAIN_NETS=$(for k in 0 1 2 3 4 5 6 7 8; do echo "$WORK/family/family-0-00$k/family-0-00$k.net.xml"; done)

# demonstrations (default agent mode: followers see the ego), CIL-style noise
[ -f "$WORK/train-junction.npz" ] || $PY -m gcil.collect --out "$WORK/train-junction.npz" --episodes 300 \
    --noise-prob 0.3 --noise-max 0.3 --quiet > /dev/null
[ -f "$WORK/family.npz" ] || $PY -m gcil.collect --out "$WORK/family.npz" --episodes 30 --net $TRAIN_NETS \
    --random-scenes 60 --noise-prob 0.3 --noise-max 0.3 --quiet > /dev/null

for data in train-junction family; do
  for feat in paper route; do
    for s in $SEEDS; do
      ck="$WORK/gcil-$data-$feat-s$s.pt"
      [ -f "$ck" ] || $PY -m gcil.train --data "$WORK/$data.npz" --model gcil --features $feat --seed $s \
          --iterations $ITER --eval-every 500 --out "$ck" --quiet > /dev/null
      rm -rf "$OUT/$data-$feat-s$s"
      $PY evaluation/benchmark.py --quiet --density all --method gcil --checkpoint "$ck" --no-traces \
          --out "$OUT/$data-$feat-s$s" > /dev/null
    done
  done
done
# DAgger on the family with the route features: iteration 0 is the family/route model above
# (same data, seed and steps), iteration 1 adds on-policy states labelled by the expert; the
# checkpoint is chosen on the validation members 9-11 (best.pt), never on the test junction
VAL_NETS=$(for k in 09 10 11; do echo "$WORK/family/family-0-0$k/family-0-0$k.net.xml"; done)
for s in $SEEDS; do
  $PY -m gcil.dagger --data "$WORK/family.npz" --net $TRAIN_NETS --val-net $VAL_NETS --out "$WORK/dagger-route-s$s" \
      --model gcil --features route --iterations 1 --beta 0.5 --episodes 10 --random-scenes 30 \
      --train-iterations $ITER --val-trials 10 --seed $s --quiet --resume > /dev/null
  rm -rf "$OUT/family-route-dagger-s$s"
  $PY evaluation/benchmark.py --quiet --density all --method gcil --checkpoint "$WORK/dagger-route-s$s/best.pt" \
      --no-traces --out "$OUT/family-route-dagger-s$s" > /dev/null
  cp "$WORK/dagger-route-s$s/dagger.csv" "$OUT/dagger-route-s$s.csv"
  # the iteration-1 checkpoint itself, measured to show DAgger's effect (not used to choose)
  rm -rf "$OUT/family-route-dagger-iter1-s$s"
  $PY evaluation/benchmark.py --quiet --density all --method gcil --checkpoint "$WORK/dagger-route-s$s/iter-1.pt" \
      --no-traces --out "$OUT/family-route-dagger-iter1-s$s" > /dev/null
done
# the same family/route recipe with twice the optimiser steps (the shipped paper recipe's 12,000)
for s in $SEEDS; do
  ck="$WORK/gcil-family-route-12k-s$s.pt"
  [ -f "$ck" ] || $PY -m gcil.train --data "$WORK/family.npz" --model gcil --features route --seed $s \
      --iterations 12000 --eval-every 500 --out "$ck" --quiet > /dev/null
  rm -rf "$OUT/family-route-12k-s$s"
  $PY evaluation/benchmark.py --quiet --density all --method gcil --checkpoint "$ck" --no-traces \
      --out "$OUT/family-route-12k-s$s" > /dev/null
done
$PY evaluation/tables.py "$OUT"/*-s?/ --out "$OUT/README.md"

# --- second round ------------------------------------------------------------------------
# NN-CIL and Set-CIL under the family/route recipe, and three G-CIL variants (a wider graph,
# sum aggregation, a per-node encoder), three seeds each; trainings on one torch thread
# (they ran two at a time on the 2 cores; two threads each thrashed). Checkpoints in $WORK2.
WORK2=${WORK2:-data/g2}
mkdir -p "$WORK2"
for s in $SEEDS; do
  for spec in "set-cil::set-cil" "nn-cil::nn-cil" "gcil:--alpha-m 25:gcil-a25" "gcil:--aggregation sum:gcil-sum" \
              "gcil:--node-encoder 32 32:gcil-enc" "gcil:--node-encoder 64 64 --aggregation sum --alpha-m 25:gcil-encsum"; do
    kind=${spec%%:*}; rest=${spec#*:}; extra=${rest%%:*}; tag=${rest#*:}
    ck="$WORK2/$tag-family-route-s$s.pt"
    # shellcheck disable=SC2086
    [ -f "$ck" ] || OMP_NUM_THREADS=1 $PY -m gcil.train --data "$WORK/family.npz" --model $kind --features route \
        $extra --seed $s --iterations $ITER --eval-every 500 --out "$ck" --quiet > /dev/null
    rm -rf "$OUT/family-route-$tag-s$s"
    $PY evaluation/benchmark.py --quiet --density all --method $kind --checkpoint "$ck" --no-traces \
        --out "$OUT/family-route-$tag-s$s" > /dev/null
  done
done
# the encoder + sum + alpha-25 G-CIL also on the held-out skew junction and on the paper's
# training scenes (the training junction, which this recipe never saw)
for s in $SEEDS; do
  ck="$WORK2/gcil-encsum-family-route-s$s.pt"
  rm -rf "$OUT/family-route-gcil-encsum-skew-s$s" "$OUT/family-route-gcil-encsum-trainscenes-s$s"
  $PY evaluation/benchmark.py --quiet --density all --net networks/skew/skew.net.xml --method gcil --checkpoint "$ck" \
      --no-traces --out "$OUT/family-route-gcil-encsum-skew-s$s" > /dev/null
  $PY evaluation/benchmark.py --quiet --density train --method gcil --checkpoint "$ck" --no-traces \
      --out "$OUT/family-route-gcil-encsum-trainscenes-s$s" > /dev/null
done
# the same recipe on the family plus the training junction (its three scenes and sampled ones)
[ -f "$WORK2/family-plus-train.npz" ] || $PY -m gcil.collect --out "$WORK2/family-plus-train.npz" --episodes 30 \
    --net networks/train/train.net.xml $TRAIN_NETS --random-scenes 60 --noise-prob 0.3 --noise-max 0.3 --quiet > /dev/null
for s in $SEEDS; do
  ck="$WORK2/gcil-encsum-plus-s$s.pt"
  [ -f "$ck" ] || $PY -m gcil.train --data "$WORK2/family-plus-train.npz" --model gcil --features route \
      --node-encoder 64 64 --aggregation sum --alpha-m 25 --threads 1 --seed $s --iterations $ITER --eval-every 500 \
      --out "$ck" --quiet > /dev/null
  for v in test skew trainscenes; do
    case $v in
      test) where="--density all"; tag="" ;;
      skew) where="--density all --net networks/skew/skew.net.xml"; tag="-skew" ;;
      trainscenes) where="--density train"; tag="-trainscenes" ;;
    esac
    rm -rf "$OUT/familytrain-route-gcil-encsum$tag-s$s"
    # shellcheck disable=SC2086
    $PY evaluation/benchmark.py --quiet $where --method gcil --checkpoint "$ck" --no-traces \
        --out "$OUT/familytrain-route-gcil-encsum$tag-s$s" > /dev/null
  done
done
# DAgger (one iteration, expert share 0.5) on the encoder/sum/alpha-25 recipe; best.pt is
# chosen on the validation members; the iteration-1 checkpoint is measured as well
for s in $SEEDS; do
  $PY -m gcil.dagger --data "$WORK/family.npz" --net $TRAIN_NETS --val-net $VAL_NETS --out "$WORK2/dagger-encsum-s$s" \
      --model gcil --features route --node-encoder 64 64 --aggregation sum --alpha-m 25 --threads 1 \
      --iterations 1 --beta 0.5 --episodes 10 --random-scenes 30 --train-iterations $ITER --val-trials 10 \
      --seed $s --quiet --resume > /dev/null
  cp "$WORK2/dagger-encsum-s$s/dagger.csv" "$OUT/dagger-encsum-s$s.csv"
  for ck in best iter-1; do
    tag=$([ $ck = best ] && echo dagger || echo dagger-iter1)
    rm -rf "$OUT/family-route-gcil-encsum-$tag-s$s"
    $PY evaluation/benchmark.py --quiet --density all --method gcil --checkpoint "$WORK2/dagger-encsum-s$s/$ck.pt" \
        --no-traces --out "$OUT/family-route-gcil-encsum-$tag-s$s" > /dev/null
  done
done
# DAgger continued to four iterations (expert share 0.5^i) from the seed-0 run above;
# best.pt is chosen on the validation members, as before
[ -d "$WORK/dagger4-s0" ] || cp -r "$WORK/dagger-route-s0" "$WORK/dagger4-s0"
$PY -m gcil.dagger --data "$WORK/family.npz" --net $TRAIN_NETS --val-net $VAL_NETS --out "$WORK/dagger4-s0" \
    --model gcil --features route --iterations 4 --beta 0.5 --episodes 10 --random-scenes 30 \
    --train-iterations $ITER --val-trials 10 --seed 0 --quiet --resume > /dev/null
cp "$WORK/dagger4-s0/dagger.csv" "$OUT/dagger4-route-s0.csv"
rm -rf "$OUT/family-route-dagger4-s0"
$PY evaluation/benchmark.py --quiet --density all --method gcil --checkpoint "$WORK/dagger4-s0/best.pt" \
    --no-traces --out "$OUT/family-route-dagger4-s0" > /dev/null
$PY evaluation/tables.py "$OUT"/*-s?/ --out "$OUT/README.md"
