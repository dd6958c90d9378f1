#!/usr/bin/env bash
# The reactive tier's middle-left on validation: the scene where the learned drivers are furthest below the expert
# (results/README.md, "Trained twice as long"), played on the validation members' crossing twins from every approach,
# ten seeds per approach (`gcil.validate --tier reactive --ego-approach all --scene middle-left`). Each model's three
# training seeds of the reactive recipe (gcil.ship's candidates, SHIP_WORK, default data/ship-reactive) and of all
# seven at 24,000 iterations (results/reactive_longer's gcil.ship candidates, LONGER_SHIP_WORK, default
# data/ship-reactive24); per recipe a CSV of seeds, then the recipes side by side (mean [min-max] over seeds).
# Validation only. About a minute per checkpoint.
# Usage: results/middle_left_probe/run.sh [all|longer [MODEL...]]   (longer: the 24,000-iteration rows, all seven or
#        the MODELs named, and the summary only)
set -euo pipefail
PY=${PY:-python}
W=${SHIP_WORK:-data/ship-reactive}
L=${LONGER_SHIP_WORK:-data/ship-reactive24}
OUT=results/middle_left_probe
T=$W  # the twins: built alike in every work folder (networks/family.py's seed); the longer rows alone need only L's
if [ "${1:-all}" = longer ]; then T=$L; fi
NETS=""
for m in 009 010 011 036 037 038 039 040 041; do NETS="$NETS $T/family-crossings/family-0-$m/family-0-$m.net.xml"; done
probe() {  # $1: the CSV's name, then the checkpoints
  local name=$1; shift
  # shellcheck disable=SC2086
  $PY -m gcil.validate "$@" --val-net $NETS --tier reactive --ego-approach all --scene middle-left --trials 10 \
      --seed 0 --csv "$OUT/$name.csv" > "$OUT/$name.txt"
}
if [ "${1:-all}" = all ]; then
  probe expert --expert  # the benchmark's expert on the same trials
  for m in gcil attn-cil set-cil nn-cil; do
    probe "reactive-$m" "$W/$m-s0.pt" "$W/$m-s1.pt" "$W/$m-s2.pt"
  done
fi
MODELS="gcil attn-cil set-cil nn-cil gcil-fully-connected gcil-star gcil-unweighted"
if [ "${1:-all}" = longer ] && [ $# -gt 1 ]; then shift; MODELS="$*"; fi
for m in $MODELS; do
  probe "reactive_longer-$m" "$L/$m-s0.pt" "$L/$m-s1.pt" "$L/$m-s2.pt"
done
$PY -m gcil.validate --summary "$OUT/expert.csv" "$OUT"/reactive-*.csv "$OUT"/reactive_longer-*.csv --out "$OUT/summary.md"
