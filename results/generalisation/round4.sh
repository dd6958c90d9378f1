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
mkdir -p "$WORK4"
fam() { for k in "$@"; do printf '%s/family/family-0-%03d/family-0-%03d.net.xml ' "$WORK" "$k" "$k"; done; }
VAL=$(fam 9 10 11 36 37 38 39 40 41)
DATA="$WORK/family-any.npz"
[ -f "$DATA" ] || $PY -m gcil.ship --set family --work "$WORK" --only gcil --out "$WORK4/ship" > /dev/null

# G-CIL with the shipped recipe's options plus EXTRA (a quoted string of gcil.train options) on
# DATA, every seed of $SEEDS (two at a time, one torch thread each), into $WORK4/TAG-s<seed>.pt;
# then each scored on the validation members into $OUT/validation-TAG.csv.   recipe DATA TAG "EXTRA"
recipe() {
  local data=$1 tag=$2 extra=$3 cks="" ck s n=0
  for s in $SEEDS; do
    ck="$WORK4/$tag-s$s.pt"; cks+=" $ck"
    # shellcheck disable=SC2086
    [ -f "$ck" ] || $PY -m gcil.train --data "$data" --model gcil --features route --node-encoder 64 64 \
        --aggregation sum --alpha-m 25 --threads 1 --seed "$s" --iterations 6000 --eval-every 500 $extra \
        --out "$ck" --quiet > /dev/null &
    n=$((n + 1)); [ $((n % 2)) = 0 ] && wait
  done
  wait
  # shellcheck disable=SC2086
  OMP_NUM_THREADS=1 $PY -m gcil.validate $cks --val-net $VAL --trials 8 --csv "$OUT/validation-$tag.csv" > /dev/null
}

# (a) absolute instead of squared errors: the validation failures are mostly an ego that
# coasts into a zone at 2-3 m/s with a throttle near 0 where the expert brakes fully (-1):
# the mean of split brake/go labels; the absolute error's minimiser is their median
l1() { recipe "$DATA" gcil-encsum-intent-l1 "--loss l1"; }

summary() {
  $PY -m gcil.validate --summary "$OUT"/validation-*.csv --out "$OUT/validation.md"
}
stages=("$@"); [ ${#stages[@]} -gt 0 ] || stages=(l1)
for stage in "${stages[@]}"; do "$stage"; done
[ "${stages[*]}" = summary ] || summary
