"""Benchmark metrics against hand-computed values (pure)."""
import math

import pytest

from sumo_bridge.metrics import summarise, summarise_group, wilson


@pytest.mark.parametrize("k,n,lo,hi", [
    (0, 10, 0.0, 0.2775),      # textbook values (Newcombe 1998, Agresti & Coull 1998)
    (5, 10, 0.2366, 0.7634),
    (10, 10, 0.7225, 1.0),
    (0, 70, 0.0, 3.8415 / 73.8415),   # 0 successes: upper = z^2 / (n + z^2)
    (70, 70, 70 / 73.8415, 1.0),
])
def test_wilson_matches_hand_computed_bounds(k, n, lo, hi):
    got = wilson(k, n)
    assert got == pytest.approx((lo, hi), abs=1e-4)


@pytest.mark.parametrize("k,n", [(1, 70), (17, 35), (40, 70), (69, 70)])
def test_wilson_bounds_solve_the_score_equation(k, n):
    z = 1.959963984540054
    p_hat = k / n
    for p in wilson(k, n):  # |p_hat - p| = z sqrt(p (1 - p) / n) at both ends
        assert abs(p_hat - p) == pytest.approx(z * math.sqrt(p * (1 - p) / n), rel=1e-9)


def test_wilson_rejects_bad_counts_and_empty_groups():
    with pytest.raises(ValueError):
        wilson(5, 4)
    assert all(math.isnan(x) for x in wilson(0, 0))


def test_group_rates_intervals_and_nav_time():
    outcomes = ["success"] * 5 + ["collision"] * 3 + ["timeout", "error"]
    times = [10.0, 12.0, 14.0, 16.0, 18.0] + [math.nan] * 5
    row = summarise_group(outcomes, times)
    assert row["n"] == 9  # the error trial was not played: not a failure of the method
    assert (row["success_rate"], row["collision_rate"], row["timeout_rate"], row["error_rate"],
            row["off_route_rate"]) == pytest.approx((500 / 9, 300 / 9, 100 / 9, 10.0, 0.0))
    assert (row["success_lo"], row["success_hi"]) == pytest.approx((26.67, 81.12), abs=0.01)
    assert row["nav_time_mean_s"] == 14.0
    assert row["nav_time_std_s"] == pytest.approx(math.sqrt(10.0))


def test_nav_time_counts_successes_only_and_nan_without_any():
    row = summarise_group(["collision", "success"], [3.0, 20.0])
    assert row["nav_time_mean_s"] == 20.0
    assert math.isnan(summarise_group(["collision", "timeout"], [1.0, 2.0])["nav_time_mean_s"])
    with pytest.raises(ValueError, match="unknown outcome"):
        summarise_group(["crash"], [1.0])


def test_summarise_groups_by_method_graph_density_command():
    rows = [{"method": m, "graph": g, "density": "hard", "command": "forward", "outcome": o, "nav_time_s": t}
            for m, g, o, t in [("gcil", "n-close", "success", "11.5"), ("gcil", "n-close", "collision", ""),
                               ("gcil", "star", "success", "9.5"), ("expert", "", "success", "13")]]
    out = summarise(rows)
    assert [(r["method"], r["graph"], r["n"]) for r in out] == [("gcil", "n-close", 2), ("gcil", "star", 1),
                                                                ("expert", "", 1)]
    assert out[0]["success_rate"] == 50.0 and out[0]["nav_time_mean_s"] == 11.5


def test_tables_in_the_papers_layout():
    from evaluation.report import format_table1, format_table2
    rows = []
    for cmd, outs in (("forward", ["success", "collision"]), ("left", ["success", "success"]),
                      ("right", ["collision", "collision"])):
        rows += [{"method": "gcil", "graph": "n-close", "density": "hard", "command": cmd, "outcome": o,
                  "nav_time_s": "10" if o == "success" else ""} for o in outs]
    t1 = format_table1(summarise(rows)).splitlines()
    line = next(ln for ln in t1 if ln.startswith("hard"))
    # the paper's column order F, R, L: SR = 50 0 100, avg 50; CR = 50 100 0; nav time of successes
    assert line.split("|")[1].split() == ["50.0", "0.0", "100.0", "50.0"]
    assert line.split("|")[2].split() == ["50.0", "100.0", "0.0", "50.0"]
    assert line.split("|")[3].split() == ["10.0", "-", "10.0"]
    t2 = format_table2(summarise([r for r in rows if r["command"] == "right"])).splitlines()
    assert t2[1].split() == ["n-close", "2", "0.0", "[0.0,", "65.8]", "100.0", "-"]


def test_a_group_of_errors_only_is_not_measured_rather_than_zero():
    row = summarise_group(["error", "error"], [math.nan, math.nan])
    assert row["n"] == 0 and row["error_rate"] == 100.0
    assert math.isnan(row["success_rate"]) and math.isnan(row["collision_rate"])
    assert math.isnan(row["success_lo"]) and math.isnan(row["success_hi"])
