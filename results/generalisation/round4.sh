#!/usr/bin/env bash
# Fourth round: training-objective and feature variants of the shipped family recipe, each over
# five training seeds, ranked on the validation junctions (never the test junction or skew).
# Data: the shipped set's own demonstrations (python -m gcil.ship --set family makes
# $WORK/family-any.npz and the junctions in $WORK/family). Compare with round 3's
# gcil-encsum-intent rows (the shipped recipe, the same data, the same 624 trials per seed).
set -euo pipefail
PY=${PY:-python}
WORK=${WORK:-data/ship-family}
WORK4=${WORK4:-data/g4}
OUT=results/generalisation
SEEDS=${SEEDS:-"0 1 2 3 4"}
FEATURES=${FEATURES:-route}  # gcil.train --features of every recipe (stage conflict33 sets its own)
MODEL=${MODEL:-gcil}         # gcil.train --model of every recipe, with the recipe's options OPTS
OPTS=${OPTS:-"--node-encoder 64 64 --aggregation sum --alpha-m 25"}
mkdir -p "$WORK4"
fam() { for k in "$@"; do printf '%s/family/family-0-%03d/family-0-%03d.net.xml ' "$WORK" "$k" "$k"; done; }
VAL=$(fam 9 10 11 36 37 38 39 40 41)
DATA="$WORK/family-any.npz"
[ -f "$DATA" ] || $PY -m gcil.ship --set family --work "$WORK" --only gcil --out "$WORK4/ship" > /dev/null

# MODEL (G-CIL unless set) with the shipped recipe's options OPTS plus EXTRA (a quoted string of gcil.train options) on
# DATA, every seed of $SEEDS (two at a time, one torch thread each), into $WORK4/TAG-s<seed>.pt;
# then each scored on the validation members into $OUT/validation-TAG.csv.   recipe DATA TAG "EXTRA"
recipe() {
  local data=$1 tag=$2 extra=$3 cks="" ck s n=0
  for s in $SEEDS; do
    ck="$WORK4/$tag-s$s.pt"; cks+=" $ck"
    # shellcheck disable=SC2086
    [ -f "$ck" ] || $PY -m gcil.train --data "$data" --model "$MODEL" --features "$FEATURES" $OPTS \
        --threads 1 --seed "$s" --iterations 6000 --eval-every 500 $extra --out "$ck" --quiet > /dev/null &
    n=$((n + 1)); [ $((n % 2)) = 0 ] && wait
  done
  wait
  n=0
  for ck in $cks; do  # scored two at a time, each into its own CSV (kept: not scored again), then gathered
    # shellcheck disable=SC2086
    [ -f "$ck.val.csv" ] || OMP_NUM_THREADS=1 $PY -m gcil.validate "$ck" --val-net $VAL --trials 8 \
        --csv "$ck.val.csv" > /dev/null &
    n=$((n + 1)); [ $((n % 2)) = 0 ] && wait
  done
  wait
  first=1
  for ck in $cks; do
    if [ $first = 1 ]; then cat "$ck.val.csv"; first=0; else tail -n +2 "$ck.val.csv"; fi
  done > "$OUT/validation-$tag.csv"
}

# (a) absolute instead of squared errors: the validation failures are mostly an ego that
# coasts into a zone at 2-3 m/s with a throttle near 0 where the expert brakes fully (-1):
# the mean of split brake/go labels; the absolute error's minimiser is their median
l1() { recipe "$DATA" gcil-encsum-intent-l1 "--loss l1"; }

# (b) 33 training members (0-8 and 12-35) instead of 9, the same collection per junction: the
# validation failures gather on right_before_left junctions (easy-left fails 8 of 8 seeds on
# four of the five in validation), and members 0-8 hold one such junction (12 of the 33 do)
family33() {
  [ -d "$WORK/family/family-0-035" ] || $PY networks/family.py --first 12 --count 24 --seed 0 --out "$WORK/family" > /dev/null
  # shellcheck disable=SC2046
  [ -f "$WORK4/family33-any.npz" ] || $PY -m gcil.collect --out "$WORK4/family33-any.npz" \
      --net $(fam 0 1 2 3 4 5 6 7 8 $(seq 12 35)) --episodes 30 --random-scenes 60 --noise-prob 0.3 --noise-max 0.3 \
      --seed 0 --expert-intent any --workers 2 --quiet > /dev/null
  recipe "$WORK4/family33-any.npz" gcil-encsum-intent-family33 ""
}

# (c) (b) with twice the optimiser steps: 3.7 times the data, so 6000 steps see each sample
# about 4.6 times (17 times on the 9 members)
family33_12k() {
  family33
  recipe "$WORK4/family33-any.npz" gcil-encsum-intent-family33-12k "--iterations 12000"
}
# (d) (b) with the training junction as a 34th member: the paper's training scenes are
# measured on it (their target is 90 % each); networks/train is not held out
family34() {
  family33
  # shellcheck disable=SC2046
  [ -f "$WORK4/family34-any.npz" ] || $PY -m gcil.collect --out "$WORK4/family34-any.npz" \
      --net $(fam 0 1 2 3 4 5 6 7 8 $(seq 12 35)) networks/train/train.net.xml --episodes 30 --random-scenes 60 \
      --noise-prob 0.3 --noise-max 0.3 --seed 0 --expert-intent any --workers 2 --quiet > /dev/null
  recipe "$WORK4/family34-any.npz" gcil-encsum-intent-family34 ""
}

# (e) DAgger on (c) (one iteration, expert share 0.8, the intent-blind labeller, 10 episodes
# of each training scene and 30 sampled scenes per member): seeds 0-2, each scoring its
# iterations on its own trial seeds (dagger.csv), two at a time.   dagger1 DATA TAG FEATURES
dagger1() {
  local data=$1 tag=$2 features=$3 s n=0
  for s in 0 1 2; do
    # shellcheck disable=SC2046
    $PY -m gcil.dagger --data "$data" --net $(fam 0 1 2 3 4 5 6 7 8 $(seq 12 35)) --val-net $VAL \
        --out "$WORK4/$tag-s$s" --model gcil --features "$features" --node-encoder 64 64 --aggregation sum \
        --alpha-m 25 --threads 1 --iterations 1 --beta 0.8 --episodes 10 --random-scenes 30 --expert-intent any \
        --train-iterations 12000 --val-trials 8 --seed $s --quiet --resume > /dev/null &
    n=$((n + 1)); [ $((n % 2)) = 0 ] && wait
  done
  wait
  for s in 0 1 2; do cp "$WORK4/$tag-s$s/dagger.csv" "$OUT/$tag-s$s.csv"; done
}
dagger33() { family33 > /dev/null; dagger1 "$WORK4/family33-any.npz" dagger33 route; }
# (e') (e) on the conflict-feature recipe (i): does DAgger pay once the base policy is better?
dagger33c() { conflict33 > /dev/null; dagger1 "$WORK4/family33c-any.npz" dagger33c conflict; }
# (f) 60 training members (0-8, 12-35, 42-68), 12,000 steps: does the trend of (b) go on?
family60() {
  [ -d "$WORK/family/family-0-068" ] || $PY networks/family.py --first 42 --count 27 --seed 0 --out "$WORK/family" > /dev/null
  # shellcheck disable=SC2046
  [ -f "$WORK4/family60-any.npz" ] || $PY -m gcil.collect --out "$WORK4/family60-any.npz" \
      --net $(fam 0 1 2 3 4 5 6 7 8 $(seq 12 35) $(seq 42 68)) --episodes 30 --random-scenes 60 --noise-prob 0.3 \
      --noise-max 0.3 --seed 0 --expert-intent any --workers 2 --quiet > /dev/null
  recipe "$WORK4/family60-any.npz" gcil-encsum-intent-family60-12k "--iterations 12000"
}

# (g) the shipped recipe's three G-CIL candidates (HELDOUT_MODEL=nn-cil: NN-CIL's, in folders
# named TAG-nn-cil-...) (gcil.ship --set family; the shipped seed is
# chosen on validation only) on the held-out test junction and skew, and on the paper's
# training scenes: reported with their spread over seeds, never used to choose
# (HELDOUT_TAG names the folders: family33-12k for the route-feature recipe, family33-conflict
# once the set was reshipped with the conflict features)
HELDOUT_TAG=${HELDOUT_TAG:-family33-12k}
HELDOUT_MODEL=${HELDOUT_MODEL:-gcil}  # the shipped checkpoint name whose candidates are played
# checkpoint CK (method M) on the test junction, skew and the training scenes, into PREFIX-s<S>,
# PREFIX-skew-s<S> and PREFIX-trainscenes-s<S>.   play CK M PREFIX S
play() {
  local ck=$1 m=$2 pre=$3 s=$4
  rm -rf "$pre-s$s" "$pre-skew-s$s" "$pre-trainscenes-s$s"
  $PY evaluation/benchmark.py --quiet --density all --method "$m" --checkpoint "$ck" --no-traces \
      --out "$pre-s$s" > /dev/null
  $PY evaluation/benchmark.py --quiet --density all --net networks/skew/skew.net.xml --method "$m" \
      --checkpoint "$ck" --no-traces --out "$pre-skew-s$s" > /dev/null
  $PY evaluation/benchmark.py --quiet --density train --method "$m" --checkpoint "$ck" --no-traces \
      --out "$pre-trainscenes-s$s" > /dev/null
}
heldout() {
  local s m=$HELDOUT_MODEL tag=$HELDOUT_TAG
  [ "$m" = gcil ] || tag="$tag-$m"
  for s in 0 1 2; do play "$WORK/$m-s$s.pt" "$m" "$OUT/$tag" "$s"; done
  $PY evaluation/tables.py "$OUT"/*-s?/ --out "$OUT/README.md"
}
# (g') seeds 3 and 4 of the shipped G-CIL and NN-CIL recipes (the lead20 and nnenc trainings
# above: their seeds 0-2 are bit for bit gcil.ship's candidates), held out the same way, so the
# spread over seeds is over five
heldout_more() {
  local s
  for s in 3 4; do
    play "$WORK4/gcil-encsum-intent-family33-12k-conflict-lead20-s$s.pt" gcil "$OUT/family33-lead20" "$s"
    play "$WORK4/nn-cil-conflict-lead20-enc-near6-s$s.pt" nn-cil "$OUT/family33-lead20-nn-cil" "$s"
  done
  $PY evaluation/tables.py "$OUT"/*-s?/ --out "$OUT/README.md"
}

# (h) (c) with a wider graph (alpha 50 m instead of 25): easy-left, the weakest validation
# scene of every model, fails head-on with an oncoming car that is 30-60 m away when the ego
# starts to turn, where exp(-d^2/25^2) gives it a weight of 0.03-0.24
alpha50() {
  family33 > /dev/null
  recipe "$WORK4/family33-any.npz" gcil-encsum-intent-family33-12k-a50 "--iterations 12000 --alpha-m 50"
}

# (i) (c) with each agent's conflict features (--features conflict: where the agent's possible
# paths first meet the ego's, both distances and arrival times, from the map, never its
# intent): the validation failures are an ego that turns left after a crossing bicycle into
# an oncoming car whose path it cannot tell from x_i. Collected again (the same episodes: the
# collector now also writes the conflict_features column)
conflict33() {
  [ -d "$WORK/family/family-0-035" ] || $PY networks/family.py --first 12 --count 24 --seed 0 --out "$WORK/family" > /dev/null
  # shellcheck disable=SC2046
  [ -f "$WORK4/family33c-any.npz" ] || $PY -m gcil.collect --out "$WORK4/family33c-any.npz" \
      --net $(fam 0 1 2 3 4 5 6 7 8 $(seq 12 35)) --episodes 30 --random-scenes 60 --noise-prob 0.3 --noise-max 0.3 \
      --seed 0 --expert-intent any --workers 2 --quiet > /dev/null
  FEATURES=conflict recipe "$WORK4/family33c-any.npz" gcil-encsum-intent-family33-12k-conflict "--iterations 12000"
}

# (j) NN-CIL on the conflict recipe with its three slots filled by the agents that have a
# conflict zone first (--order conflict), seeds 0-2 against the shipped NN-CIL's candidates
# (gcil.ship: the same data and options without --order): on validation the shipped NN-CIL
# fails easy-left head-on (35 of 64), the oncoming car often not among its three nearest
nnorder() {
  local s ck cks="" n=0
  for s in 0 1 2; do
    ck="$WORK4/nn-cil-conflict-order-s$s.pt"; cks+=" $ck"
    [ -f "$ck" ] || $PY -m gcil.train --data "$WORK/family33-any-conflict.npz" --model nn-cil --features conflict \
        --order conflict --iterations 12000 --eval-every 500 --threads 1 --seed "$s" --out "$ck" --quiet > /dev/null &
    n=$((n + 1)); [ $((n % 2)) = 0 ] && wait
  done
  wait
  # shellcheck disable=SC2086
  OMP_NUM_THREADS=1 $PY -m gcil.validate $cks "$WORK"/nn-cil-s0.pt "$WORK"/nn-cil-s1.pt "$WORK"/nn-cil-s2.pt \
      --val-net $VAL --trials 8 --csv "$OUT/validation-nn-cil-conflict-order.csv" > /dev/null
}

# (k) (i) with a slower leader on the ego's lane in a share of the sampled scenes (gcil.collect
# --leader-prob: 6-24 m ahead, capped at 3-7 m/s, any command; the rest of each scene as
# before): on validation the recipe's seeds fail middle-right by driving at 8 m/s into a
# bicycle that crossed ahead into the ego's exit (seed 1: 11 of its 72 trials there), and
# the demonstrations hold almost no car following. G-CIL over five seeds, NN-CIL over three.
# lead PROB TAG: the share PROB, recipes named ...-leadTAG
lead() {
  local prob=$1 tag=$2 data="$WORK4/family33c-lead$2.npz"
  [ -d "$WORK/family/family-0-035" ] || $PY networks/family.py --first 12 --count 24 --seed 0 --out "$WORK/family" > /dev/null
  # shellcheck disable=SC2046
  [ -f "$data" ] || $PY -m gcil.collect --out "$data" \
      --net $(fam 0 1 2 3 4 5 6 7 8 $(seq 12 35)) --episodes 30 --random-scenes 60 --noise-prob 0.3 --noise-max 0.3 \
      --seed 0 --expert-intent any --workers 2 --leader-prob "$prob" --quiet > /dev/null
  FEATURES=conflict recipe "$data" "gcil-encsum-intent-family33-12k-conflict-lead$tag" "--iterations 12000"
  SEEDS="0 1 2" FEATURES=conflict MODEL=nn-cil OPTS="" recipe "$data" "nn-cil-conflict-lead$tag" "--iterations 12000"
}
lead50() { lead 0.5 50; }
# (k') a fifth as many leaders: lead50 fixed middle-right (its rear-ends 28 -> 6 over five
# seeds) but easy-left failed head-on more often (26 -> 64)
lead20() { lead 0.2 20; }

# (l) NN-CIL with six agent slots instead of the paper's three (gcil.train --nearest 6), by
# distance and with the conflicting agents first, on the shipped lead20 data, seeds 0-2
# against nn-cil-conflict-lead20 (three slots): sampled scenes hold up to nine agents, and on
# validation NN-CIL trails G-CIL and Set-CIL, which see every agent, by about ten points
# NN-CIL on the shipped lead20 data, 12,000 steps: the seeds $1, gcil.train options $2, named $3
nnlead() {
  SEEDS="$1" FEATURES=conflict MODEL=nn-cil OPTS="$2" recipe "$WORK4/family33c-lead20.npz" "$3" "--iterations 12000"
}
nnslots() {
  lead20 > /dev/null
  nnlead "0 1 2" "--nearest 6" nn-cil-conflict-lead20-near6
  nnlead "0 1 2" "--nearest 6 --order conflict" nn-cil-conflict-lead20-near6-order
}

# (m) NN-CIL with a per-slot encoder (gcil.train --node-encoder 64 64 for nn-cil: [x_ego, x_i]
# of each slot through one shared MLP before the concatenation), three and six slots, seeds
# 0-2: (l) changed nothing (83.9 and 83.1 against 83.9), and the per-node encoder is what
# took G-CIL past the other models in the second round; NN-CIL's held-out loss (0.036) is
# above G-CIL's and Set-CIL's (0.028) on the same data. Six slots with the encoder (the
# better of the two over seeds 0-2) over five seeds
nnenc() {
  lead20 > /dev/null
  nnlead "0 1 2" "--node-encoder 64 64" nn-cil-conflict-lead20-enc
  nnlead "0 1 2 3 4" "--node-encoder 64 64 --nearest 6" nn-cil-conflict-lead20-enc-near6
}

# (n) the shipped G-CIL and NN-CIL recipes with a moving average of the weights (gcil.train
# --ema 0.999: validation and the kept weights are the average), five seeds each: on
# validation G-CIL's seeds spread over 89.6-96.5 and NN-CIL's over 91.5-95.2, and single
# seeds fail single scenes on the held-out junctions; averaging the weights is the usual
# remedy for a run that ends in a sharp spot
ema() {
  lead20 > /dev/null
  FEATURES=conflict recipe "$WORK4/family33c-lead20.npz" gcil-encsum-intent-family33-12k-conflict-lead20-ema \
      "--iterations 12000 --ema 0.999"
  nnlead "0 1 2 3 4" "--node-encoder 64 64 --nearest 6 --ema 0.999" nn-cil-conflict-lead20-enc-near6-ema
}

# The shipped G-CIL recipe (lead20) on demonstrations collected with the gcil.collect options
# COLLECT (a quoted string, replacing lead20's sampled-scene count and noise rate) into
# $WORK4/family33c-lead20-TAG.npz, five seeds, scored on validation.   variant "COLLECT" TAG
variant() {
  local data="$WORK4/family33c-lead20-$2.npz"
  lead20 > /dev/null
  # shellcheck disable=SC2046,SC2086
  [ -f "$data" ] || $PY -m gcil.collect --out "$data" --net $(fam 0 1 2 3 4 5 6 7 8 $(seq 12 35)) --episodes 30 \
      $1 --noise-max 0.3 --seed 0 --expert-intent any --workers 2 --leader-prob 0.2 --quiet > /dev/null
  FEATURES=conflict recipe "$data" "gcil-encsum-intent-family33-12k-conflict-lead20-$2" "--iterations 12000"
}
# (o) three times the sampled scenes per member (--random-scenes 180 instead of 60): collection
# is the recipe's cheap stage (145 s of a G-CIL checkpoint's 12 minutes) and training costs the
# same steps whatever the data; on validation the failures left over five seeds are mostly gap
# choices (head-on on the left turns: 85 of the 191 failed trials) and side collisions,
# situations the sampler makes by chance
more() { variant "--random-scenes 180 --noise-prob 0.3" r180; }
# (p) twice the noise stretches (--noise-prob 0.6 per simulated second instead of 0.3): each
# stretch pushes steering and throttle off the expert's (up to 0.3 for 0.5-1.5 s) while the
# label stays the expert's, so an ego nudged into a conflict zone is shown braking out of it.
# (o) fell to 91.2 [86.1-96.6] against 93.9 (easy-left head-on 35 -> 89 over five seeds)
noisier() { variant "--random-scenes 60 --noise-prob 0.6" n06; }
# (q) the other way from (o) and (p), which both lost (91.2 and 87.7 against 93.9): half the
# noise stretches, and half the sampled scenes
quieter() { variant "--random-scenes 60 --noise-prob 0.15" n015; }
fewer() { variant "--random-scenes 30 --noise-prob 0.3" r30; }

# (r) DAgger on the shipped recipe with the learner driving (gcil.dagger --beta 0: the
# expert labels every state, the learner of iteration 0 executes every step), one
# iteration, starting from the lead20 checkpoints themselves (--init), retrained from
# scratch on the aggregate with the recipe's own steps and evaluation interval; each
# iteration 1 scored on the shared validation trials like every recipe. The earlier DAgger
# rounds let the expert drive 80 % of the steps. Stepping the learner's failing validation
# trials beside the expert's label (easy-left, seed 3, head-on): the learner brakes late
# and softly (throttle about 0 where the expert brakes at -0.3 to -0.5, 16 m before the
# entry), stops 5-10 m inside the junction, where the expert would drive on (+1) out of the
# oncoming lane, and stays there: states no demonstration holds. Run for seeds 0-3
# (SEEDS="0 1 2 3"; seed 4 was stopped for time): 94.2 -> 84.9, 96.0 -> 86.7, 96.2 -> 79.5,
# 88.5 -> 92.0 on each seed's own trials (dagger0-s*.csv)
dagger0() {
  local s n=0 tag=gcil-encsum-intent-family33-12k-conflict-lead20-dagger0
  lead20 > /dev/null
  for s in $SEEDS; do
    # shellcheck disable=SC2046
    [ -f "$WORK4/$tag-s$s.pt" ] || { $PY -m gcil.dagger --data "$WORK4/family33c-lead20.npz" \
        --init "$WORK4/gcil-encsum-intent-family33-12k-conflict-lead20-s$s.pt" \
        --net $(fam 0 1 2 3 4 5 6 7 8 $(seq 12 35)) --val-net $VAL --out "$WORK4/dagger0-s$s" --model gcil \
        --features conflict $OPTS --threads 1 --iterations 1 --beta 0 --episodes 10 --random-scenes 30 \
        --leader-prob 0.2 --expert-intent any --train-iterations 12000 --eval-every 500 --val-trials 8 --seed "$s" \
        --quiet --resume > /dev/null && cp "$WORK4/dagger0-s$s/iter-1.pt" "$WORK4/$tag-s$s.pt"; } &
    n=$((n + 1)); [ $((n % 2)) = 0 ] && wait
  done
  wait
  for s in $SEEDS; do cp "$WORK4/dagger0-s$s/dagger.csv" "$OUT/dagger0-s$s.csv"; done
  FEATURES=conflict recipe "$WORK4/family33c-lead20.npz" "$tag" ""  # scores the copies (trains nothing)
}

# (s) the throttle error weighted 3 times where the learner goes more than the expert
# (gcil.train --brake-weight 3: the minimiser is an expectile of like states' labels instead
# of their mean): stepped beside the expert, the learner's failing validation trials brake
# late and softly (throttle about 0 where the expert's label is -0.3 to -0.5), the mean of
# labels that split between going on at speed (throttle about 0) and braking. Shipped
brake() {
  lead20 > /dev/null
  FEATURES=conflict recipe "$WORK4/family33c-lead20.npz" gcil-encsum-intent-family33-12k-conflict-lead20-bw3 \
      "--iterations 12000 --brake-weight 3"
}

# (s') the five --brake-weight 3 seeds (the shipped recipe since; seeds 0-2 equal gcil.ship's
# candidates) held out as in (g): the test junction, skew and the training scenes
heldout_bw3() {
  local s
  for s in 0 1 2 3 4; do
    play "$WORK4/gcil-encsum-intent-family33-12k-conflict-lead20-bw3-s$s.pt" gcil "$OUT/family33-bw3" "$s"
  done
  $PY evaluation/tables.py "$OUT"/*-s?/ --out "$OUT/README.md"
}

summary() {
  $PY -m gcil.validate --summary "$OUT"/validation-*.csv --out "$OUT/validation.md"
}
stages=("$@"); [ ${#stages[@]} -gt 0 ] || stages=(l1 family33 family33_12k family34 dagger33 family60 heldout alpha50)
for stage in "${stages[@]}"; do "$stage"; done
[ "${stages[*]}" = summary ] || summary
