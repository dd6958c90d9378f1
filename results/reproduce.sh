#!/usr/bin/env bash
# Regenerates every reference folder under results/ from the shipped checkpoints
# (gcil/checkpoints/family, the default, gcil/checkpoints/paper, the paper's recipe, and
# gcil/checkpoints/reactive, trained for reactive traffic; each reproduced by
# `python -m gcil.ship --set family|paper|reactive`). Run from the repository
# root with the project installed; about 60 minutes on 2 cores (and the seed studies, when gcil.ship's candidates are there, about 25 minutes each).
# Agent mode: every folder runs the default (`follow`: agents ignore the ego at the
# junction but follow it on a lane) unless its name ends in _paper (`--agent-mode paper`:
# agents ignore the ego everywhere, as in the paper). Checkpoints: the default set
# (`family`) unless the name holds "paper" (`--checkpoint-set paper`). Each run.json
# records its mode and checkpoint files.
set -euo pipefail
PY=${PY:-python}
B="$PY evaluation/benchmark.py --quiet"
fresh() { rm -rf "results/$1"; }
ALL="--method gcil nn-cil set-cil expert blind"
P="--checkpoint-set paper"

# the protocol (docs/method.md, section 6): 9 test scenes x 70 trials x 5 methods, and the ablation
fresh benchmark;           $B --density all $ALL --out results/benchmark
fresh benchmark_paperset;  $B --density all $ALL $P --out results/benchmark_paperset
# the faithful reproduction: the paper's checkpoints and agent mode
fresh benchmark_paper;     $B --density all $ALL $P --agent-mode paper --out results/benchmark_paper
fresh ablation;            $B --ablation --out results/ablation
fresh ablation_paper;      $B --ablation $P --agent-mode paper --out results/ablation_paper
# the ablation at 200 trials per graph, so that the four strategies' 95 % intervals separate
fresh ablation_200;        $B --ablation --trials 200 --out results/ablation_200
fresh ablation_200_paperset; $B --ablation --trials 200 $P --out results/ablation_200_paperset
# closed loop on the training scenes (unseen seeds), every shipped checkpoint of both sets
for set in family paper; do
  dir=train_scenes$([ $set = paper ] && echo _paperset || true); fresh "$dir"
  C=gcil/checkpoints/$set
  $B --density train $ALL --out "results/$dir" \
     --checkpoint $C/gcil.pt $C/gcil-fully-connected.pt $C/gcil-star.pt $C/gcil-unweighted.pt $C/nn-cil.pt $C/set-cil.pt
done
# the ego-attention baseline (attn-cil, family set only) on the test junction, skew and the training scenes
fresh benchmark_attn;      $B --density all --method attn-cil --out results/benchmark_attn
fresh skew_attn;           $B --density all --net networks/skew/skew.net.xml --method attn-cil --out results/skew_attn
fresh train_scenes_attn;   $B --density train --method attn-cil --out results/train_scenes_attn
# an authored, held-out junction (networks/skew, made by networks/author.py; see its params.json)
fresh skew;  $B --density all --net networks/skew/skew.net.xml $ALL --out results/skew
fresh skew_paperset;  $B --density all --net networks/skew/skew.net.xml $ALL $P --out results/skew_paperset
# diagnosis of the paper recipe's failure to generalise: swap scenes and junctions
fresh diagnosis_test_scenes_on_train_junction
$B --density easy middle hard --net networks/train/train.net.xml $P --out results/diagnosis_test_scenes_on_train_junction
fresh diagnosis_train_scenes_on_test_junction
$B --density train --net networks/test/test.net.xml $P --out results/diagnosis_train_scenes_on_test_junction
# the rule-based rows on every scene of the shipped junctions
fresh rule_based; mkdir -p results/rule_based
$PY -m evaluation.survey --policy expert blind --seeds 70 --csv results/rule_based/trials.csv \
    --summary-csv results/rule_based/summary.csv > /dev/null
# the expert (the upper bound and the labeller) and the blind driver on six junctions, both agent modes
fresh expert_junctions
for net in test skew rbl80 twolane tee five asym; do
  for mode in follow paper; do
    $B --density all --method expert blind --net "networks/$net/$net.net.xml" --agent-mode $mode --no-traces \
       --out "results/expert_junctions/$net-$mode" > /dev/null
  done
done
$PY evaluation/tables.py results/expert_junctions/*-follow results/expert_junctions/*-paper \
    --out results/expert_junctions/README.md
# a generated city (networks/city: author.py city --kind rand --size 30 --seed 1): its coverage, then every
# junction from every approach, 10 trials per scene, every method
fresh city; mkdir -p results/city
$PY networks/author.py check networks/city/city-rand-s1.net.xml --all --csv results/city/coverage.csv \
    > results/city/coverage.txt
$B --net networks/city/city-rand-s1.net.xml --junction all --ego-approach all --density all --trials 10 \
   --method gcil nn-cil set-cil attn-cil expert blind --no-traces --out results/city > results/city/report.txt \
   || [ $? -eq 3 ]  # exit 3: some trials are error rows (counted in the report; results/README.md says which)

# the reactive tier (right of way, violators, flows, pedestrians at zebra crossings; every approach, 25 trials per
# approach and scene: 100 per scene), before any retraining
for spec in "test reactive" "skew reactive_skew" "zebra reactive_zebra"; do
  set -- $spec
  fresh "$2"; mkdir -p "results/$2"
  $B --tier reactive --density all --trials 25 --net "networks/$1/$1.net.xml" \
     --method gcil nn-cil set-cil attn-cil expert blind --no-traces --out "results/$2" > "results/$2/report.txt"
done
$PY -m evaluation.tierbench --net networks/zebra/zebra.net.xml --trials 20 --policy expert gcil blind \
    > results/reactive_zebra/tierbench.txt
# the reactive set (gcil/checkpoints/reactive: the family recipe with reactive-traffic demonstrations, `python -m
# gcil.ship --set reactive`) in both tiers, beside the family set's folders above
R="--checkpoint-set reactive"; RM="--method gcil nn-cil set-cil attn-cil expert blind"
mkdir -p results/reactive_set
fresh reactive_set/benchmark;    $B --density all $RM $R --no-traces --out results/reactive_set/benchmark
fresh reactive_set/skew;         $B --density all --net networks/skew/skew.net.xml $RM $R --no-traces \
                                    --out results/reactive_set/skew
fresh reactive_set/train_scenes; $B --density train $RM $R --no-traces --out results/reactive_set/train_scenes
for spec in "test reactive" "skew reactive_skew" "zebra reactive_zebra"; do
  set -- $spec
  fresh "reactive_set/$2"; mkdir -p "results/reactive_set/$2"
  $B --tier reactive --density all --trials 25 --net "networks/$1/$1.net.xml" $RM $R --no-traces \
     --out "results/reactive_set/$2" > "results/reactive_set/$2/report.txt"
done
# why each of the reactive set's failures in the reactive tier on the test junction: replayed with the expert asked along
$PY -m evaluation.failures results/reactive_set/reactive --quiet > results/reactive_set/reactive/failures.txt
$PY evaluation/tables.py results/benchmark results/benchmark_attn results/reactive_set/benchmark results/skew \
    results/skew_attn results/reactive_set/skew results/train_scenes results/train_scenes_attn \
    results/reactive_set/train_scenes results/reactive results/reactive_set/reactive results/reactive_skew \
    results/reactive_set/reactive_skew results/reactive_zebra results/reactive_set/reactive_zebra \
    --method gcil nn-cil set-cil attn-cil expert blind --out results/reactive_set/sets.md
# the contested tier (the reactive tier and one car in every trial timed to meet the ego; docs/benchmark.md,
# Traffic tiers): 100 trials per scene (25 per approach), the default set (before any retraining for it) and the
# reactive set side by side; the per-step cost of the three tiers on zebra
mkdir -p results/contested_tier
for spec in "test contested" "skew contested_skew" "zebra contested_zebra"; do
  set -- $spec
  fresh "contested_tier/$2"; mkdir -p "results/contested_tier/$2"
  $B --tier contested --density all --trials 25 --net "networks/$1/$1.net.xml" $RM --no-traces \
     --out "results/contested_tier/$2" > "results/contested_tier/$2/report.txt"
  fresh "contested_tier/reactive_set/$2"; mkdir -p "results/contested_tier/reactive_set/$2"
  $B --tier contested --density all --trials 25 --net "networks/$1/$1.net.xml" $RM $R --no-traces \
     --out "results/contested_tier/reactive_set/$2" > "results/contested_tier/reactive_set/$2/report.txt"
done
$PY -m evaluation.tierbench --net networks/zebra/zebra.net.xml --trials 20 --policy expert gcil blind \
    --tier paper reactive contested > results/contested_tier/tierbench.txt
$PY evaluation/tables.py results/reactive results/contested_tier/contested results/contested_tier/reactive_set/contested \
    results/reactive_skew results/contested_tier/contested_skew results/contested_tier/reactive_set/contested_skew \
    results/reactive_zebra results/contested_tier/contested_zebra results/contested_tier/reactive_set/contested_zebra \
    --method gcil nn-cil set-cil attn-cil expert blind --out results/contested_tier/tiers.md
# every model, each of its three training seeds, in the reactive tier at 200 trials per scene (50 per approach) on
# the test junction, side by side with intervals. The seeds' checkpoints are gcil.ship's candidates, kept in its
# --work folder (SHIP_WORK, default data/ship-reactive, gcil.ship's own; `python -m gcil.ship --set reactive --jobs 2` makes them)
W=${SHIP_WORK:-data/ship-reactive}
seed_study() {  # $1: the tier, $2: the folder under results/
  fresh "$2"; mkdir -p "results/$2"
  for m in gcil nn-cil set-cil attn-cil gcil-fully-connected gcil-star gcil-unweighted; do
    case $m in gcil-*) kind=gcil ;; *) kind=$m ;; esac
    for s in 0 1 2; do
      $B --tier "$1" --density all --trials 50 --net networks/test/test.net.xml --method $kind \
         --checkpoint "$W/$m-s$s.pt" --no-traces --out "results/$2/$m-s$s" > /dev/null
    done
  done
  $B --tier "$1" --density all --trials 50 --net networks/test/test.net.xml --method expert blind --no-traces \
     --out "results/$2/rules" > /dev/null
  $PY evaluation/versus.py results/$2/*-s? "results/$2/rules" --csv "results/$2/versus.csv" --out "results/$2/versus.md"
  $PY evaluation/versus.py results/$2/*-s? "results/$2/rules" --by-approach --out "results/$2/versus_by_approach.md"
  for d in results/$2/*-s?; do  # why each failure, every candidate: replayed with the expert asked along
    $PY -m evaluation.failures "$d" --quiet > "$d/failures.txt"
  done
}
if [ -f "$W/gcil-unweighted-s2.pt" ]; then
  seed_study reactive reactive_seeds
  # the same seed study in the contested tier (the reactive tier and one car per trial timed to meet the ego)
  seed_study contested contested_tier/seeds
else
  echo "results/reactive_seeds and results/contested_tier/seeds kept: no gcil.ship candidates in $W" >&2
fi
# the paper tier on the validation members from every approach, G-CIL's seeds of each recipe (gcil.ship's and
# reactive_longer's candidates; about 8 minutes)
if [ -f "${FAMILY_WORK:-data/ship-full}/gcil-s2.pt" ] && [ -f "$W/gcil-s2.pt" ] && \
   [ -f "${LONGER_WORK:-data/reactive-longer}/gcil-s2.pt" ]; then
  PY=$PY results/paper_validation/run.sh
  PY=$PY results/middle_left_probe/run.sh  # the reactive tier's middle-left on validation (about 16 minutes)
else
  echo "results/paper_validation kept: gcil.ship's or reactive_longer's candidates missing" >&2
fi
for d in benchmark benchmark_paperset benchmark_paper ablation ablation_paper ablation_200 ablation_200_paperset \
         train_scenes train_scenes_paperset skew skew_paperset benchmark_attn skew_attn train_scenes_attn \
         diagnosis_test_scenes_on_train_junction diagnosis_train_scenes_on_test_junction; do
  $PY evaluation/plots.py "results/$d" > /dev/null
done
$PY evaluation/compare.py results/benchmark --ablation results/ablation --out results/paper_comparison.md
$PY evaluation/compare.py results/benchmark_paper --ablation results/ablation_paper --out results/paper_comparison_paper.md
# both checkpoint sets side by side (test junction, skew, training scenes)
$PY evaluation/tables.py results/benchmark results/benchmark_paperset results/skew results/skew_paperset \
    results/train_scenes results/train_scenes_paperset --method gcil nn-cil set-cil expert blind \
    --out results/checkpoint_sets.md
# animations of one hard trial (replayed from its seed; checked against trials.csv)
mkdir -p results/animations
for m in gcil expert; do
  $PY -m evaluation.watch results/benchmark --scene hard-left --trial 0 --method $m \
      --gif "results/animations/${m}_hard-left_0.gif" > /dev/null
done
