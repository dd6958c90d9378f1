"""Result-file readers and writers (pure, no SUMO)."""
import csv
import gzip

from evaluation import report as R


def _trace(trial, n, value):
    return [("gcil", "n-close", "hard", "left", str(trial), "C", "S_in", "ego", f"{0.1 * i:.2f}", "1", "2", "0",
             "3", value, value) for i in range(n)]


def test_fold_keeps_the_last_block_of_a_rerun_trial_and_only_finished_trials(tmp_path):
    with open(tmp_path / "traces.part.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerows(_trace(0, 3, "0.5"))        # trial 0, cut short by an interruption
        fh.write("gcil,n-close,hard,le")         # a torn line
        fh.write("\n")
        w.writerows(_trace(1, 2, "0.7"))        # trial 1, never finished: no row in trials.csv
        w.writerows(_trace(0, 4, "0.9"))        # trial 0 rerun after --resume
    keep = {("gcil", "n-close", "hard", "left", 0, "C", "S_in")}
    R.fold_traces(tmp_path, keep, [("gcil", "n-close")])
    with gzip.open(tmp_path / "traces.csv.gz", "rt", newline="") as fh:
        rows = list(csv.reader(fh))
    assert tuple(rows[0]) == R.TRACE_FIELDS
    assert [r[4] for r in rows[1:]] == ["0"] * 4 and {r[-1] for r in rows[1:]} == {"0.9"}
    assert not (tmp_path / "traces.part.csv").exists()


def test_read_trials_drops_a_torn_last_line(tmp_path):
    path = tmp_path / "trials.csv"
    w = R.TrialWriter(path)
    w.write({"method": "expert", "graph": "", "density": "hard", "command": "left", "trial": 0, "seed": 5,
             "outcome": "success", "nav_time_s": 12.5, "steps": 125})
    w.close()
    with open(path, "a") as fh:
        fh.write("expert,,hard,left,1,77,succ")
    rows = R.read_trials(path)
    assert len(rows) == 1 and rows[0]["outcome"] == "success" and rows[0]["nav_time_s"] == "12.5"


def test_tables_tell_folders_of_the_same_name_apart():
    """evaluation/tables.py labels a folder by its name, or by as many trailing path parts
    as tell it from another folder of that name."""
    from evaluation.tables import folder_labels
    assert folder_labels(["results/benchmark", "results/reactive_set/benchmark", "results/skew"]) == \
        ["results/benchmark", "reactive_set/benchmark", "skew"]
    assert folder_labels(["a/x/run", "b/x/run"]) == ["a/x/run", "b/x/run"]
    assert folder_labels(["results/skew", "results/skew_attn"]) == ["skew", "skew_attn"]
