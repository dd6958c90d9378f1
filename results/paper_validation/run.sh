#!/usr/bin/env bash
# The paper tier on the validation members from every approach: G-CIL's three training seeds of the family recipe,
# of the reactive recipe (12,000 iterations) and of the reactive recipe trained twice as long, each seed's
# `gcil.validate` row in CSVs and the recipes side by side (mean [min-max] over seeds). gcil.ship's own validation
# plays the members from the arm nearest south only; here every arm, four seeds per scene and approach.
# Validation only: nothing here touches the test junction or networks/skew. Project commands only.
# The checkpoints are gcil.ship's candidates in its --work folders (FAMILY_WORK, default data/ship-full:
# `python -m gcil.ship --set family --work data/ship-full --jobs 2`; SHIP_WORK, default data/ship-reactive:
# `python -m gcil.ship --set reactive --jobs 2`) and results/reactive_longer's (LONGER_SHIP_WORK, default
# data/ship-reactive24: results/reactive_longer/run.sh gcil train). About a minute per checkpoint here (the nine in 8 min).
# Usage: results/paper_validation/run.sh [all|longer]   (longer: the 24,000-iteration row and the summary only)
set -euo pipefail
PY=${PY:-python}
FW=${FAMILY_WORK:-data/ship-full}
W=${SHIP_WORK:-data/ship-reactive}
L=${LONGER_SHIP_WORK:-data/ship-reactive24}
OUT=results/paper_validation
T=$FW RECIPES="family:$FW reactive:$W reactive_longer:$L"  # the members: built alike in every work folder
if [ "${1:-all}" = longer ]; then T=$L RECIPES="reactive_longer:$L"; fi
NETS=""
for m in 009 010 011 036 037 038 039 040 041; do NETS="$NETS $T/family/family-0-$m/family-0-$m.net.xml"; done
for spec in $RECIPES; do
  set -- "${spec%%:*}" "${spec#*:}"
  rm -f "$OUT/$1.csv"
  # shellcheck disable=SC2086
  $PY -m gcil.validate "$2"/gcil-s0.pt "$2"/gcil-s1.pt "$2"/gcil-s2.pt --val-net $NETS --ego-approach all \
      --trials 4 --seed 0 --csv "$OUT/$1.csv" > "$OUT/$1.txt"
done
$PY -m gcil.validate --summary "$OUT/family.csv" "$OUT/reactive.csv" "$OUT/reactive_longer.csv" --out "$OUT/summary.md"
