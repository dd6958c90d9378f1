"""Metrics: rates with Wilson 95 % intervals, navigation time, the spread over training
seeds (pure, no SUMO; the one place every tool computes and states them).

A group is one (method, graph, density, command) cell. ``n`` counts the trials that were
played; rates are percentages of them. ``error`` trials (the trial could not be played:
a SUMO failure, a scene that does not fit) are not a result of the method: they are
left out of ``n`` and of every rate, and reported apart as ``error_rate``, the
percentage of all the group's trials. A group with only errors has NaN rates (not
measured), never 0. Navigation time is the mean over successful trials only (NaN when
there is none).
"""
from __future__ import annotations

import math
import re
from collections.abc import Iterable

from sumo_bridge.vocabulary import OUTCOMES

Z95 = 1.959963984540054  # two-sided 95 % normal quantile
GROUP_KEYS = ("method", "graph", "density", "command")
SUMMARY_FIELDS = GROUP_KEYS + (
    "n", "success_rate", "success_lo", "success_hi", "collision_rate", "collision_lo", "collision_hi",
    "timeout_rate", "off_route_rate", "error_rate", "nav_time_mean_s", "nav_time_std_s")


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval for ``k`` successes in ``n`` trials, as fractions in [0, 1]."""
    if n <= 0:
        return (math.nan, math.nan)
    if not 0 <= k <= n:
        raise ValueError(f"need 0 <= k <= n, got k={k}, n={n}")
    p = k / n
    z2 = z * z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    lo, hi = centre - half, centre + half
    # at k = 0 or k = n the bound is exactly 0 or 1; floating point leaves ~1e-15
    return (0.0 if k == 0 or lo < 1e-12 else lo, 1.0 if k == n or hi > 1.0 - 1e-12 else hi)


def summarise_group(outcomes: list[str], nav_times: list[float]) -> dict:
    """Rates (%) with intervals for one group's trial outcomes and nav times (NaN if not a success)."""
    counts = {o: 0 for o in OUTCOMES}
    for o in outcomes:
        if o not in counts:
            raise ValueError(f"unknown outcome {o!r}; known: {', '.join(OUTCOMES)}")
        counts[o] += 1
    n = len(outcomes) - counts["error"]
    row = {"n": n}
    for o in OUTCOMES:
        row[f"{o}_rate"] = 100.0 * counts[o] / n if n else math.nan
    row["error_rate"] = 100.0 * counts["error"] / len(outcomes) if outcomes else math.nan
    for o in ("success", "collision"):
        lo, hi = wilson(counts[o], n)
        row[f"{o}_lo"], row[f"{o}_hi"] = 100.0 * lo, 100.0 * hi
    times = [t for o, t in zip(outcomes, nav_times) if o == "success"]
    row["nav_time_mean_s"] = sum(times) / len(times) if times else math.nan
    if len(times) > 1:
        m = row["nav_time_mean_s"]
        row["nav_time_std_s"] = math.sqrt(sum((t - m) ** 2 for t in times) / (len(times) - 1))
    else:
        row["nav_time_std_s"] = math.nan
    return row


def summarise(rows: Iterable[dict], keys: tuple[str, ...] = GROUP_KEYS) -> list[dict]:
    """One summary row per group of ``keys`` (default: :data:`SUMMARY_FIELDS`), groups in
    first-seen order."""
    groups: dict[tuple, tuple[list, list]] = {}
    for r in rows:
        key = tuple(r[k] for k in keys)
        outs, times = groups.setdefault(key, ([], []))
        outs.append(r["outcome"])
        t = r.get("nav_time_s")
        times.append(float(t) if t not in (None, "") else math.nan)
    return [{**dict(zip(keys, key)), **summarise_group(o, t)} for key, (o, t) in groups.items()]


# -- training seeds ------------------------------------------------------------------
def paired_difference(a: list[float], b: list[float], z: float = Z95) -> tuple[float, float, float]:
    """Mean of ``a[i] - b[i]`` over paired items (the same trial seeds played by two
    methods; each item a success rate in [0, 1], e.g. one trial's outcome averaged over a
    model's training seeds) and its normal-approximation 95 % interval, all in percentage
    points. One pair: the interval is the difference itself widened to [-100, 100]."""
    if len(a) != len(b) or not a:
        raise ValueError(f"need two equally long, non-empty lists, got {len(a)} and {len(b)}")
    d = [x - y for x, y in zip(a, b)]
    m = sum(d) / len(d)
    if len(d) < 2:
        return (100.0 * m, -100.0, 100.0)
    sd = math.sqrt(sum((x - m) ** 2 for x in d) / (len(d) - 1))
    half = z * sd / math.sqrt(len(d))
    return (100.0 * m, 100.0 * (m - half), 100.0 * (m + half))


def split_seed(name: str) -> tuple[str, int] | None:
    """``(recipe, seed)`` of a name ``<recipe>-s<seed>`` (a checkpoint's stem or a results
    folder, as ``gcil.ship`` and the recipe scripts name them); None for any other name."""
    m = re.fullmatch(r"(.+)-s(\d+)", name)
    return (m.group(1), int(m.group(2))) if m else None


def spread(values: list[float]) -> str:
    """``mean [min-max]`` over training seeds: how every table states a recipe's result."""
    return f"{sum(values) / len(values):.1f} [{min(values):.0f}-{max(values):.0f}]"


def seed_table(head: list[str], rows: list[tuple[list[str], int, list[list[float]], list[str]]]) -> str:
    """A Markdown table of recipes over training seeds. Each row: its label cells, its
    number of seeds, one list of per-seed values per value column (stated as
    :func:`spread`; an empty list as ``-``) and its trailing cells. ``head`` names every
    column; the label columns are left-aligned, the rest right-aligned."""
    n_label = len(rows[0][0]) if rows else 1
    lines = ["| " + " | ".join(head) + " |",
             "| " + " | ".join(["---"] * n_label + ["---:"] * (len(head) - n_label)) + " |"]
    for labels, seeds, columns, tail in rows:
        cells = [spread(v) if v else "-" for v in columns]
        lines.append("| " + " | ".join(labels + [str(seeds)] + cells + tail) + " |")
    return "\n".join(lines) + "\n"
