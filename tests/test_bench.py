import json
import subprocess
import sys


def test_bench_json_reports_bare_and_loop_rates_from_one_run():
    res = subprocess.run([sys.executable, "-m", "sumo_bridge.bench", "--trials", "2", "--json"],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    r = json.loads(res.stdout)
    assert r["bare_steps_per_s"] > 0 and r["loop_steps_per_s"]["blind"] > 0
    # the ratio is of the two rates printed beside it (rounding aside)
    assert abs(r["ratio_loop_to_bare"]["blind"] - r["loop_steps_per_s"]["blind"] / r["bare_steps_per_s"]) < 2e-3


def test_bench_bad_input_exit_2():
    res = subprocess.run([sys.executable, "-m", "sumo_bridge.bench", "--scene", "nowhere"],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 2 and "unknown scene" in res.stderr and "Traceback" not in res.stderr
