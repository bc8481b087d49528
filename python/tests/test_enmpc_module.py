"""Tests of the Python module against the CLI (`enmpc run`), run by ctest with Debian's python3."""
import csv
import json
import os
import re
import subprocess
import sys
import tempfile
import textwrap
import tomllib

import numpy as np
import pytest

import enmpc

EXECUTABLE = os.environ["ENMPC_EXECUTABLE"]
SOURCE = os.environ["ENMPC_SOURCE_DIR"]
TIMINGS = "controller_ns"  # wall-clock figures: the only part of a summary that may differ


def cli_run(*arguments):
    out = tempfile.mkdtemp(prefix="enmpc_py_")
    result = subprocess.run([EXECUTABLE, "run", "--quiet", "--out", out, *arguments],
                            capture_output=True, text=True)
    return result, out


def without_timings(summary):
    return {k: v for k, v in summary.items() if k != TIMINGS}


def test_summary_identical_to_cli_for_a_scenario_file():
    path = os.path.join(SOURCE, "scenarios", "fig4_low_speed.toml")
    result, out = cli_run(path, "--duration", "0.3")
    assert result.returncode == 0, result.stderr
    runs = enmpc.run(path, duration=0.3)
    with open(path, "rb") as f:
        labels = [c["label"] for c in tomllib.load(f)["controller"]]
    assert len(labels) > 1
    assert [r["label"] for r in runs] == labels  # a list, in the file's order
    folders = sorted(d for d in os.listdir(out) if os.path.isdir(os.path.join(out, d)))
    assert len(folders) == len(runs)
    by_label = {r["label"]: r for r in runs}
    for folder in folders:
        with open(os.path.join(out, folder, "summary.json")) as f:
            cli = json.load(f)
        assert without_timings(by_label[cli["label"]]["summary"]) == without_timings(cli)


def test_version_is_the_projects_and_the_clis():
    with open(os.path.join(SOURCE, "CMakeLists.txt")) as f:
        project = re.search(r"project\(enmpc VERSION ([0-9.]+)", f.read()).group(1)
    assert enmpc.__version__ == project
    result = subprocess.run([EXECUTABLE, "--version"], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert re.fullmatch(r"enmpc ([0-9.]+) \(build [0-9a-f]+\)\n", result.stdout), result.stdout
    assert result.stdout.split()[1] == enmpc.__version__


def test_run_returns_a_list_also_for_one_controller():
    for scenario in (None, 'duration = 0.01\n[[controller]]\ntype = "dtc"\n'):
        runs = enmpc.run(scenario, duration=0.01)
        assert isinstance(runs, list) and len(runs) == 1, scenario
        assert set(runs[0]) == {"label", "summary", "trace"}
    assert runs[0]["label"] == runs[0]["summary"]["label"] == "DTC"


def test_trace_equals_cli_trace_csv_and_inputs_agree():
    result, out = cli_run("--duration", "0.05", "--speed", "0.5")
    assert result.returncode == 0, result.stderr
    r, = enmpc.run(None, duration=0.05, speed=0.5)
    with open(os.path.join(out, "trace.csv")) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(r["trace"]["t"]) == 500
    for column in ("t", "w", "v", "i_alpha", "lambda_beta_est", "u1", "u3", "F_e"):
        cli = np.array([float(row[column]) for row in rows])
        # trace.csv keeps 9 significant digits
        np.testing.assert_allclose(r["trace"][column], cli, rtol=1e-8, atol=1e-12)
    assert isinstance(r["trace"]["v"], np.ndarray)
    # The same scenario as TOML text and as a dict.
    text = 'duration = 0.05\n[reference]\nspeed = 0.5\n[[controller]]\ntype = "enmpc"\n'
    np.testing.assert_array_equal(enmpc.run(text)[0]["trace"]["v"], r["trace"]["v"])
    as_dict = enmpc.run({"duration": 0.05, "reference": {"speed": 0.5},
                         "controller": [{"type": "enmpc"}]})[0]
    np.testing.assert_array_equal(as_dict["trace"]["v"], r["trace"]["v"])


@pytest.mark.parametrize("arguments, overrides", [
    (["--speed", "99"], {"speed": 99}),
    (["--nu", "9"], {"nu": 9}),
    (["--precision", "half"], {"precision": "half"}),
])
def test_bad_override_raises_value_error_with_the_cli_message(arguments, overrides):
    result, _ = cli_run(*arguments)
    assert result.returncode == 2
    message = result.stderr.strip().removeprefix("enmpc: error: ")
    with pytest.raises(ValueError) as error:
        enmpc.run(None, **overrides)
    assert str(error.value) == message


def test_bad_scenario_file_raises_value_error_with_the_cli_message(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("duration = -1\n")
    result, _ = cli_run(str(bad))
    assert result.returncode == 2
    with pytest.raises(ValueError) as error:
        enmpc.run(bad)
    assert str(error.value) == result.stderr.strip().removeprefix("enmpc: error: ")
    with pytest.raises(ValueError, match="unknown override"):
        enmpc.run(None, no_such_flag=1)


def test_controller_rejects_bad_params_with_the_c_interface_message():
    with pytest.raises(ValueError, match=r"params.control_horizon: control horizon Nu must be in 1\.\.6"):
        enmpc.Controller({"control_horizon": 9})
    with pytest.raises(ValueError, match="params.bogus"):
        enmpc.Controller({"bogus": 1})
    c = enmpc.Controller({})
    d = c.step(0.0, 0.0, float("nan"), 1.0)
    assert d["fault"] and d["switch_state"] in (6, 7)


def python_closed_loop(plant, controller):
    """The plant driven by the C-interface controller from Python: speeds and leg positions."""
    Ts = plant.Ts
    speeds, legs = [], []
    for k in range(plant.steps):
        t = k * Ts
        x = plant.state
        speeds.append(x["v"])
        w = [plant.reference(t + i * Ts) for i in controller.reference_times]
        d = controller.step(x["i_alpha"], x["i_beta"], x["v"], w)
        assert not d["fault"]
        legs.append(tuple(d["legs"]))
        assert plant.advance(d["switch_state"])  # under the scenario's load
    return speeds, legs


@pytest.mark.parametrize("nu", [1, 2])
def test_python_closed_loop_matches_enmpc_run_step_for_step(nu):
    duration = 0.1
    # The C interface runs objective (13): compare with the CLI on the same objective.
    result, out = cli_run("--duration", str(duration), "--nu", str(nu), "--formulation", "paper")
    assert result.returncode == 0, result.stderr
    with open(os.path.join(out, "trace.csv")) as f:
        rows = list(csv.DictReader(f))
    plant = enmpc.Plant(None, duration=duration)
    controller = enmpc.Controller({"control_horizon": nu})
    speeds, legs = python_closed_loop(plant, controller)
    assert len(rows) == len(legs) == 1000
    cli_legs = [(int(float(r["u1"])), int(float(r["u2"])), int(float(r["u3"]))) for r in rows]
    first_difference = next((k for k, (a, b) in enumerate(zip(legs, cli_legs)) if a != b), None)
    assert first_difference is None, f"step {first_difference}: {legs[first_difference]} vs CLI"
    np.testing.assert_allclose(speeds, [float(r["v"]) for r in rows], rtol=1e-8, atol=1e-12)
    # and bit for bit against the same run in full precision
    same, = enmpc.run(None, duration=duration, nu=nu, formulation="paper")
    np.testing.assert_array_equal(np.array(speeds), same["trace"]["v"])


# studies/tradeoff/README.md 9.6's "fewest transitions" setting, with the copper-loss term on, as
# run() takes it (flags, and scenario keys that have none) and as the C interface's params name it.
TRADEOFF_KEYS = {"controller.flux_weight": 1e7, "controller.flux_reference": 0.04,
                 "controller.load_observer_time": 1e-3, "controller.offset_time": 0.01}
TRADEOFF_RUN = {"formulation": "tradeoff", "ts": 25e-6, "nu": 2, "pj": 3000.0,
                "settings": {**TRADEOFF_KEYS, "controller.current_weight": 30.0}}
TRADEOFF_PARAMS = {"formulation": "tradeoff", "Ts": 25e-6, "control_horizon": 2, "P": 3000.0,
                   "flux_weight": 1e7, "flux_reference": 0.04, "load_observer_time": 1e-3,
                   "offset_time": 0.01, "current_weight": 30.0}


def test_python_closed_loop_matches_enmpc_run_for_the_tradeoff_formulation():
    duration = 0.05
    same, = enmpc.run(None, duration=duration, **TRADEOFF_RUN)
    plant = enmpc.Plant(None, duration=duration, ts=25e-6)
    controller = enmpc.Controller(TRADEOFF_PARAMS)
    assert controller.reference_times == [0, 1, 2, 18, 34, 66]  # 1, 1, 16, 16, 32 periods
    speeds, legs = python_closed_loop(plant, controller)
    run_legs = list(zip(*(same["trace"][u].astype(int) for u in ("u1", "u2", "u3"))))
    assert len(legs) == len(run_legs) == 2000
    first_difference = next((k for k, (a, b) in enumerate(zip(legs, run_legs)) if a != b), None)
    assert first_difference is None, f"step {first_difference}: {legs[first_difference]} vs run()"
    np.testing.assert_array_equal(np.array(speeds), same["trace"]["v"])
    # and it is not objective (13) under another name (whose run takes none of the trade-off
    # objective's keys)
    paper, = enmpc.run(None, duration=duration, formulation="paper", ts=25e-6, nu=2, pj=3000.0,
                       settings={"controller.current_weight": 30.0})
    assert not np.array_equal(paper["trace"]["v"], same["trace"]["v"])


def test_controller_refuses_bad_tradeoff_params_naming_the_field():
    with pytest.raises(ValueError, match="params.formulation"):
        enmpc.Controller({"formulation": "fast"})
    with pytest.raises(ValueError, match="params.Pi: a setting of the paper formulation"):
        enmpc.Controller({"formulation": "tradeoff", "Pi": 3.0})
    with pytest.raises(ValueError, match="params.flux_weight: a setting of the tradeoff"):
        enmpc.Controller({"flux_weight": 3.0})
    with pytest.raises(ValueError, match="unknown parameter"):
        enmpc.Controller({"terminal_weight": 0.5})
    with pytest.raises(ValueError, match='controller.Pi is read with formulation = "paper" only'):
        enmpc.run(None, duration=0.01, pi=3.0, formulation="tradeoff")
    with pytest.raises(ValueError, match="load_observer_time"):
        enmpc.Controller({"formulation": "tradeoff", "load_observer_time": 0.0})
    with pytest.raises(ValueError, match="params.current_weight"):
        enmpc.Controller({"current_weight": float("nan")})
    with pytest.raises(ValueError, match="params.prediction_steps"):
        enmpc.Controller({"prediction_steps": 3})


def test_settings_set_any_key_and_are_checked_as_the_cli_checks_set():
    default = enmpc.run(None, duration=0.02)[0]["summary"]["controller"]
    budget, = enmpc.run(None, duration=0.02, settings={"controller.node_budget": 4000})
    assert default["node_budget"] == 0
    assert budget["summary"]["controller"]["node_budget"] == 4000
    result, _ = cli_run("--set", "controller.speed_kp=300")
    assert result.returncode == 2
    with pytest.raises(ValueError) as error:
        enmpc.run(None, settings={"controller.speed_kp": 300})
    # The same line, naming the key as given: settings.KEY here, --set KEY there.
    cli = result.stderr.strip().removeprefix("enmpc: error: ")
    assert str(error.value) == cli.replace("--set controller.", "settings.controller.", 1)
    # A flag this run's controller does not have is refused, as by the CLI.
    result, _ = cli_run("--speed-kp", "300")
    assert result.returncode == 2
    with pytest.raises(ValueError) as error:
        enmpc.run(None, speed_kp=300)
    assert str(error.value) == result.stderr.strip().removeprefix("enmpc: error: ")


# The switch states of the two-level inverter in the order of U (eq 10): index -> legs.
TWO_LEVEL_STATES = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (0, 1, 1), (1, 0, 1), (0, 0, 0),
                    (1, 1, 1)]


def test_plant_steps_the_runs_own_machine_pmsm():
    """Plant on the PMSM is the PMSM (not the LIM under its reference): driven with the switch
    states the run applied, its speed is the run's trace step for step, bit for bit."""
    duration = 0.02
    run, = enmpc.run(None, machine="pmsm", duration=duration)
    assert run["summary"]["machine"]["type"] == "pmsm"
    plant = enmpc.Plant(None, machine="pmsm", duration=duration)
    assert set(plant.state) == {"i_d", "i_q", "omega_m", "theta_e"}
    assert plant.Ts == run["summary"]["controller"]["Ts"]
    assert plant.steps == len(run["trace"]["t"]) == 200
    legs = zip(*(run["trace"][u].astype(int) for u in ("u1", "u2", "u3")))
    speeds = []
    for k, leg in enumerate(legs):
        assert plant.time == pytest.approx(k * plant.Ts, abs=1e-15)
        speeds.append(plant.state["omega_m"])
        assert plant.advance(TWO_LEVEL_STATES.index(tuple(leg)))
    np.testing.assert_array_equal(np.array(speeds), run["trace"]["v"])
    assert plant.load(0.0) == 100.0  # the PMSM's own experiment: 100 N m, then 200 N m
    assert max(abs(v) for v in speeds) > 1.0  # it moved: rad/s


def test_flux_at_rest_is_the_machines():
    """At rest with no current the PMSM's stator flux is its magnet's, psi_pm along the d axis at
    theta_e = 0 (Modelica's surface machine: 0.51 Wb); the LIM's secondary flux is 0."""
    pmsm, = enmpc.run(None, machine="pmsm", duration=0.001)
    psi_pm = pmsm["summary"]["machine"]["parameters"]["psi_pm"]
    assert psi_pm == pytest.approx(0.5055, abs=1e-4)
    trace = pmsm["trace"]
    assert (trace["i_alpha"][0], trace["i_beta"][0], trace["v"][0]) == (0.0, 0.0, 0.0)
    assert trace["lambda_alpha"][0] == pytest.approx(psi_pm, rel=1e-12)
    assert trace["lambda_beta"][0] == pytest.approx(0.0, abs=1e-12)
    assert pmsm["summary"]["max_flux"] >= psi_pm
    lim, = enmpc.run(None, duration=0.001)
    assert (lim["trace"]["lambda_alpha"][0], lim["trace"]["lambda_beta"][0]) == (0.0, 0.0)


def test_plant_names_the_state_of_every_machine_and_converter():
    lim = {"i_alpha", "i_beta", "lambda_alpha", "lambda_beta", "v"}
    cases = [({}, lim, 8), ({"machine": "pmsm"}, {"i_d", "i_q", "omega_m", "theta_e"}, 8),
             ({"machine": "induction"}, lim - {"v"} | {"omega_m"}, 8),
             ({"converter": "npc3"}, lim | {"v_np"}, 27)]
    for flags, names, states in cases:
        plant = enmpc.Plant(None, duration=0.01, **flags)
        assert set(plant.state) == names, flags
        assert all(value == 0.0 for value in plant.state.values()), flags
        assert plant.advance(states - 1), flags
        assert plant.time == pytest.approx(plant.Ts)
        with pytest.raises(ValueError, match=f"an index 0..{states - 1}"):
            plant.advance(states)
    with pytest.raises(ValueError, match="one controller"):
        enmpc.Plant(os.path.join(SOURCE, "scenarios", "machines", "pmsm.toml"))


def run_isolated(code, timeout):
    """`code` in a fresh interpreter: a deadlock or a crash fails the test instead of hanging or
    killing the test run."""
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                          text=True, timeout=timeout)


def test_run_from_two_threads_at_first_use_does_not_deadlock():
    # The first calls of a fresh module, at once from two threads (the settings tables and the
    # plug-in registry are built on first use). One short run takes ~0.1 s.
    code = """
        import os, sys, threading, time
        import enmpc
        results, errors = [], []
        def one():
            try:
                results.append(enmpc.run(None, duration=0.01)[0]["summary"]["status"])
            except Exception as e:
                errors.append(repr(e))
        threads = [threading.Thread(target=one, daemon=True) for _ in range(2)]
        for t in threads: t.start()
        deadline = time.monotonic() + 60
        for t in threads: t.join(max(0.0, deadline - time.monotonic()))
        if any(t.is_alive() for t in threads):
            print("deadlock: a thread is still running after 60 s", file=sys.stderr, flush=True)
            os._exit(3)
        assert results == ["ok", "ok"], (results, errors)
        """
    try:
        result = run_isolated(code, timeout=120)
    except subprocess.TimeoutExpired:
        pytest.fail("enmpc.run from two threads at first use: the interpreter hung")
    assert result.returncode == 0, result.stderr[-2000:]


@pytest.mark.parametrize("build", [
    "d = {}; d['reference'] = d",
    "d = {'controller': []}; d['controller'].append(d['controller'])",
    "import functools; d = functools.reduce(lambda inner, _: {'x': inner}, range(30000), {})",
])
def test_a_cyclic_or_absurdly_deep_dict_raises_value_error(build):
    code = f"""
        import enmpc
        {build}
        try:
            enmpc.run(d)
        except ValueError as e:
            assert "nested more than 16 levels deep" in str(e), str(e)
            assert "\\n" not in str(e)
        else:
            raise SystemExit("no ValueError")
        """
    result = run_isolated(code, timeout=120)
    assert result.returncode == 0, (result.returncode, result.stderr[-2000:])


def test_controller_rejects_a_bad_current_sample_for_one_step_and_uses_later_ones():
    # The paper's experiment through the C interface's own estimator: one NaN, infinite or
    # 1000 A current sample is a fault for its step only; the estimate is not poisoned.
    duration, glitch_step = 0.3, 1500
    for glitch in (float("nan"), float("inf"), 1000.0):
        plant = enmpc.Plant(None, duration=duration)
        controller = enmpc.Controller({})
        faults, limits_hit_after = 0, 0
        for k in range(plant.steps):
            x = plant.state
            t = k * plant.Ts
            w = [plant.reference(t + n * plant.Ts) for n in controller.reference_times]
            i_alpha = glitch if k == glitch_step else x["i_alpha"]
            d = controller.step(i_alpha, x["i_beta"], x["v"], w)
            faults += d["fault"]
            if k > glitch_step:
                limits_hit_after += d["limits_hit"]
            plant.advance(d["switch_state"])
        assert faults == 1, glitch
        assert limits_hit_after == 0, glitch
        assert abs(plant.state["v"] - 2.0) < 0.02, glitch


def test_controller_reset_refuses_non_finite_values():
    controller = enmpc.Controller({})
    for bad in (float("nan"), float("inf")):
        with pytest.raises(ValueError, match="integral_error"):
            controller.reset(6, bad)
    controller.reset(6, 12.5)


def test_fcs_mpc_from_python_matches_run_step_for_step():
    # The long-horizon current FCS-MPC through its C interface (its own eq 15 estimator) in a
    # Python closed loop, against run()'s FCS-MPC on the same scenario (the simulator's
    # estimator): the same leg positions every step, the same speed bit for bit.
    scenario = {"duration": 0.05, "controller": [{"type": "fcs-mpc", "switching_weight": 10.0}]}
    same, = enmpc.run(scenario)
    plant = enmpc.Plant(scenario)
    controller = enmpc.FcsMpc({"switching_weight": 10.0})
    assert plant.Ts == controller.Ts == 25e-6 and controller.horizon == 5
    speeds, legs = [], []
    for k in range(plant.steps):
        x = plant.state
        speeds.append(x["v"])
        d = controller.step(x["i_alpha"], x["i_beta"], x["v"], plant.reference(k * plant.Ts))
        assert not d["fault"]
        legs.append(tuple(d["legs"]))
        assert plant.advance(d["switch_state"])
    run_legs = list(zip(*(same["trace"][u].astype(int) for u in ("u1", "u2", "u3"))))
    assert len(legs) == len(run_legs) == 2000
    first_difference = next((k for k, (a, b) in enumerate(zip(legs, run_legs)) if a != b), None)
    assert first_difference is None, f"step {first_difference}: {legs[first_difference]} vs run()"
    np.testing.assert_array_equal(np.array(speeds), same["trace"]["v"])
    with pytest.raises(ValueError, match="params.horizon"):
        enmpc.FcsMpc({"horizon": 0})
    with pytest.raises(ValueError, match="unknown parameter"):
        enmpc.FcsMpc({"lambda": 3.0})
