#!/usr/bin/env bash
# Regenerates every reference folder under results/ from the shipped checkpoints
# (gcil/checkpoints/, themselves reproduced by `python -m gcil.ship`). Run from the
# repository root with the project installed; about 5 minutes on 2 cores.
set -euo pipefail
PY=${PY:-python}
B="$PY evaluation/benchmark.py --quiet"
fresh() { rm -rf "results/$1"; }

# the protocol (docs/method.md, section 6): 9 test scenes x 70 trials x 5 methods, and the ablation
fresh benchmark;  $B --density all --method gcil nn-cil set-cil expert blind --out results/benchmark
fresh ablation;   $B --ablation --out results/ablation
# closed loop on the training scenes (unseen seeds), every shipped checkpoint
fresh train_scenes
$B --density train --method gcil nn-cil set-cil expert blind --out results/train_scenes \
   --checkpoint gcil/checkpoints/gcil.pt gcil/checkpoints/gcil-fully-connected.pt gcil/checkpoints/gcil-star.pt \
                gcil/checkpoints/gcil-unweighted.pt gcil/checkpoints/nn-cil.pt gcil/checkpoints/set-cil.pt
# an authored junction (networks/skew, made by networks/author.py; see its params.json)
fresh skew_hard;  $B --density hard --net networks/skew/skew.net.xml --method gcil nn-cil set-cil expert blind --out results/skew_hard
# diagnosis: swap scenes and junctions
fresh diagnosis_test_scenes_on_train_junction
$B --density easy middle hard --net networks/train/train.net.xml --out results/diagnosis_test_scenes_on_train_junction
fresh diagnosis_train_scenes_on_test_junction
$B --density train --net networks/test/test.net.xml --out results/diagnosis_train_scenes_on_test_junction

for d in benchmark ablation train_scenes skew_hard diagnosis_test_scenes_on_train_junction diagnosis_train_scenes_on_test_junction; do
  $PY evaluation/plots.py "results/$d" > /dev/null
done
$PY evaluation/compare.py results/benchmark --ablation results/ablation --out results/paper_comparison.md
