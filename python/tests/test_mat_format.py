"""`enmpc run --format mat`: results.mat read back with scipy.io.loadmat equals the CSV run."""
import csv
import json
import os
import subprocess
import tempfile

import numpy as np
import scipy.io

EXECUTABLE = os.environ["ENMPC_EXECUTABLE"]
COLUMNS = ["t", "w", "v", "i_alpha", "i_beta", "lambda_alpha", "lambda_beta",
           "lambda_alpha_est", "lambda_beta_est", "u1", "u2", "u3", "F_e", "F_L"]


def run(*arguments):
    out = tempfile.mkdtemp(prefix="enmpc_mat_")
    result = subprocess.run([EXECUTABLE, "run", "--quiet", "--out", out, *arguments],
                            capture_output=True, text=True)
    return result, out


def test_mat_file_holds_the_trace_and_the_summary():
    flags = ["--duration", "0.05", "--speed", "0.5", "--trace-every", "2", "--formulation", "paper"]
    mat_result, mat_out = run(*flags, "--format", "mat")
    assert mat_result.returncode == 0, mat_result.stderr
    csv_result, csv_out = run(*flags)
    assert csv_result.returncode == 0, csv_result.stderr
    assert not os.path.exists(os.path.join(mat_out, "trace.csv"))

    mat = scipy.io.loadmat(os.path.join(mat_out, "results.mat"), squeeze_me=True,
                           struct_as_record=False)
    trace, summary = mat["trace"], mat["summary"]
    with open(os.path.join(csv_out, "trace.csv")) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 250 and trace.t.shape == (250,)
    for column in COLUMNS:  # trace.csv keeps 9 significant digits, the .mat file all of them
        np.testing.assert_allclose(getattr(trace, column), [float(r[column]) for r in rows],
                                   rtol=1e-8, atol=1e-12)
    assert set(np.unique(trace.transitions)) <= {0, 1, 2, 3}

    with open(os.path.join(mat_out, "summary.json")) as f:
        expected = json.load(f)
    assert summary.status == expected["status"] == "ok"
    assert summary.label == expected["label"]
    assert summary.max_current == expected["max_current"]
    # 0.05 s ends before the ramp: the error figures are null, an empty matrix in the .mat file.
    assert expected["rms_speed_error"] is None and np.size(summary.rms_speed_error) == 0
    assert summary.transitions_per_s == expected["transitions_per_s"]
    assert summary.controller.model.Rs == expected["controller"]["model"]["Rs"]
    assert summary.controller.reference_preview == 1
    np.testing.assert_array_equal(summary.reference_breakpoints,
                                  np.array(expected["reference_breakpoints"]))
    np.testing.assert_array_equal(summary.controller.prediction_step_periods, [1, 1, 4, 4])


def test_unknown_format_is_refused_and_writes_nothing():
    result, out = run("--format", "xls")
    assert result.returncode == 2
    assert result.stderr.strip() == "enmpc: error: --format must be csv or mat (got xls)"
    assert os.listdir(out) == []


def test_mat_and_csv_runs_hold_the_same_schedule_for_the_tradeoff_formulation():
    # Both writers report the run's own schedule (summary_json), not the paper's, whichever flag
    # order sets formulation and Nu.
    for order in (["--formulation", "tradeoff", "--nu", "2"], ["--nu", "2", "--formulation", "tradeoff"]):
        flags = ["--duration", "0.02", *order]
        mat_result, mat_out = run(*flags, "--format", "mat")
        assert mat_result.returncode == 0, mat_result.stderr
        csv_result, csv_out = run(*flags)
        assert csv_result.returncode == 0, csv_result.stderr
        mat = scipy.io.loadmat(os.path.join(mat_out, "results.mat"), squeeze_me=True,
                               struct_as_record=False)
        with open(os.path.join(csv_out, "summary.json")) as f:
            csv_summary = json.load(f)
        assert csv_summary["controller"]["prediction_step_periods"] == [1, 1, 4, 4, 8]
        np.testing.assert_array_equal(mat["summary"].controller.prediction_step_periods,
                                      [1, 1, 4, 4, 8])
