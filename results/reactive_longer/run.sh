#!/usr/bin/env bash
# The reactive recipe trained twice as long (--iterations 24000 instead of 12000; everything else the reactive set's
# commands): each checkpoint, then the reactive tier at 200 trials per scene on the test junction as
# results/reactive_seeds/ plays it, failures.txt, and the paper tier's protocol on the test junction and skew.
# Project commands only. Every model: gcil.ship --only at 24,000 iterations in one work folder (one collection; its
# candidates, all three seeds, two at a time: G-CIL and each ablation graph about 13-16 minutes per seed, NN-CIL 6-9,
# Set-CIL 8-10, attn-cil 16-18, after a data collection of about 6 minutes); about 4 minutes of benchmarks per
# checkpoint.
# The longer training was chosen on validation only (gcil.ship's scoring; results/README.md, "Trained twice as long").
# Usage: results/reactive_longer/run.sh gcil [train|bench]    G-CIL (n-close), seeds 0-2
#        results/reactive_longer/run.sh models [train|bench]  NN-CIL, Set-CIL and attn-cil, seeds 0-2
#        results/reactive_longer/run.sh graphs [train|bench]  the three ablation graphs, seeds 0-2
#        results/reactive_longer/run.sh gcil|models|graphs bench NAME SEED  one of them (played as its training ends)
#        results/reactive_longer/run.sh - versus              the tables
set -euo pipefail
PY=${PY:-python}
S=$1
W24=${LONGER_SHIP_WORK:-data/ship-reactive24}
OUT=results/reactive_longer
if [ "${2:-train}" = versus ]; then  # beside the reactive set's candidates (12,000 iterations) and the rules
  $PY evaluation/versus.py results/reactive_seeds/gcil-s? $OUT/reactive/gcil-long-s? results/reactive_seeds/set-cil-s? \
      results/reactive_seeds/rules --by-recipe --out $OUT/versus.md
  $PY evaluation/versus.py results/reactive_seeds/gcil-s? $OUT/reactive/gcil-long-s? results/reactive_seeds/rules \
      --by-recipe --by-approach --out $OUT/versus_by_approach.md
  if [ -d $OUT/reactive/set-cil-long-s2 ]; then  # the four models at 24,000 iterations, G-CIL first
    L="$OUT/reactive/gcil-long-s? $OUT/reactive/attn-cil-long-s? $OUT/reactive/nn-cil-long-s? $OUT/reactive/set-cil-long-s?"
    $PY evaluation/versus.py $L results/reactive_seeds/rules --by-recipe --reference gcil-long --csv $OUT/versus_models.csv \
        --out $OUT/versus_models.md
    $PY evaluation/versus.py $L results/reactive_seeds/rules --by-recipe --reference gcil-long --by-approach \
        --out $OUT/versus_models_by_approach.md
  fi
  if compgen -G "$OUT/reactive/gcil-unweighted-long-s?" > /dev/null; then  # the four graphs at 24,000 iterations, n-close first
    L="$OUT/reactive/gcil-long-s? $OUT/reactive/gcil-fully-connected-long-s? $OUT/reactive/gcil-star-long-s?"
    $PY evaluation/versus.py $L $OUT/reactive/gcil-unweighted-long-s? --by-recipe --reference gcil-long --csv $OUT/versus_graphs.csv \
        --out $OUT/versus_graphs.md
    if [ -d $OUT/reactive/set-cil-long-s2 ]; then  # all seven checkpoints at 24,000 iterations beside the rules
      L="$L $OUT/reactive/gcil-unweighted-long-s? $OUT/reactive/attn-cil-long-s? $OUT/reactive/nn-cil-long-s?"
      L="$L $OUT/reactive/set-cil-long-s?"
      $PY evaluation/versus.py $L results/reactive_seeds/rules --by-recipe --reference gcil-long --csv $OUT/versus_all.csv \
          --out $OUT/versus_all.md
    fi
  fi
  exit 0
fi
bench() {  # $1: the method, $2: the checkpoint, $3: the folder name under each tier's folder
  local B="$PY evaluation/benchmark.py --quiet" C="--method $1 --checkpoint $2 --no-traces" d
  for d in reactive paper skew; do rm -rf "$OUT/$d/$3"; mkdir -p "$OUT/$d"; done
  $B --tier reactive --density all --trials 50 --net networks/test/test.net.xml $C --out "$OUT/reactive/$3" > /dev/null
  $PY -m evaluation.failures "$OUT/reactive/$3" --quiet > "$OUT/reactive/$3/failures.txt"
  $B --density all $C --out "$OUT/paper/$3" > /dev/null
  $B --density all --net networks/skew/skew.net.xml $C --out "$OUT/skew/$3" > /dev/null
}
if [ "$S" = gcil ] || [ "$S" = models ] || [ "$S" = graphs ]; then
  NAMES="nn-cil set-cil attn-cil" SET=set
  if [ "$S" = graphs ]; then NAMES="gcil-fully-connected gcil-star gcil-unweighted" SET=set-graphs; fi
  if [ "$S" = gcil ]; then NAMES=gcil SET=set-gcil; fi
  if [ "${2:-train}" = train ]; then
    $PY -m gcil.ship --set reactive --work "$W24" --jobs 2 --iterations 24000 --only $NAMES --out "$W24/$SET"
  fi
  for m in ${3:-$NAMES}; do
    method=$m
    case $m in gcil-*) method=gcil;; esac  # an ablation graph's checkpoint holds its graph
    for s in ${4:-0 1 2}; do bench $method "$W24/$m-s$s.pt" "$m-long-s$s"; done
  done
  exit 0
fi
echo "usage: results/reactive_longer/run.sh gcil|models|graphs [train|bench [NAME SEED]], or - versus" >&2
exit 2
