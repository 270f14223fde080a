"""eval.run and eval.runner: presets, protocols, overrides, config hashes, sweeps that resume and stop cleanly."""

import csv
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
import torch

import eval.run as eval_run
from eval import leaderboard, runner
from eval.presets import Budget, budget, goal_tasks, scaled_config
from eval.runner import config_json, method_config
from eval.store import ResultsStore, RunKey

ROOT = Path(__file__).resolve().parents[2]
TINY = Budget(reward_free_steps=3000, n_seeds=1, n_tasks=2, n_episodes=3, episode_steps=40, training_scale=0.01)


def test_protocols_fix_the_tasks_for_every_method_and_seed():
    paper = goal_tasks("fourrooms_grid", "paper", 30)
    assert len(paper) == 30 and all(start == (2, 2) and goal != (2, 2) for start, goal in paper)
    fair = goal_tasks("fourrooms_grid", "fair", 10)
    assert fair == goal_tasks("fourrooms_grid", "fair", 10) and len({s for s, _ in fair}) > 1
    assert all(start != goal for start, goal in fair)


def test_every_task_runs_random_the_floor_by_default():
    """The README's Methods list: random beside the paper's comparisons on both kinds of task."""
    from eval.presets import default_methods

    assert default_methods("fourrooms_grid") == ("random", "eigenoptions", "successor_options", "contrastive", "dsaa")
    for task in ("arm2d_easy", "arm2d_hard", "arm10_easy", "arm10_hard"):
        assert default_methods(task) == ("random", "soft_q", "dsaa")


def test_quick_preset_scales_every_training_budget():
    full, quick = scaled_config("dsaa", "fourrooms_grid", 1.0), scaled_config("dsaa", "fourrooms_grid", 0.3)
    assert quick.abstraction.n_updates == int(full.abstraction.n_updates * 0.3)
    assert quick.options.n_updates == int(full.options.n_updates * 0.3)
    eigen = scaled_config("eigenoptions", "fourrooms", 0.5)
    assert eigen.laplacian.n_updates == 1500 and eigen.agent.feature_options.n_updates == 1000
    # online update rates are not training budgets: `training_scale` leaves soft Q's and DSAA's options' alone
    soft_q, dsaa = scaled_config("soft_q", "arm2d_hard", 0.1), scaled_config("dsaa", "arm2d_hard", 0.1)
    assert soft_q.updates_per_step == scaled_config("soft_q", "arm2d_hard", 1.0).updates_per_step == 0.1
    assert dsaa.walk.option_updates_per_step == scaled_config("dsaa", "arm2d_hard", 1.0).walk.option_updates_per_step


def test_the_quick_arms_halve_the_online_update_rates_and_nothing_else():
    """Issue 44: the online updates are most of a quick arm run's time; the quick preset halves their rates
    (Budget.online_update_scale), on every arm, and leaves FourRooms' quick runs and the paper preset alone."""
    def run_config(method, task, preset):
        return method_config(method, task, budget(task, preset, "fair"), [])

    for task in ("arm2d_hard_code", "arm10_easy"):
        quick, paper = run_config("soft_q", task, "quick"), run_config("soft_q", task, "paper")
        assert quick.updates_per_step == paper.updates_per_step / 2 == 0.05
        assert quick.learner == paper.learner  # the learner itself (batch, gamma, lr) is the paper preset's
        quick, paper = run_config("dsaa", task, "quick"), run_config("dsaa", task, "paper")
        assert quick.walk.option_updates_per_step == paper.walk.option_updates_per_step / 2
        assert quick.abstraction.n_updates == paper.abstraction.n_updates // 10  # training_scale as before
    assert budget("fourrooms_grid", "quick", "fair").online_update_scale == 1.0
    # a budget at the default scale hashes as before the field existed (the stored paper runs resume)
    assert "online_update_scale" not in config_json(budget("arm2d_hard", "paper", "fair"))
    assert config_json(budget("arm2d_hard", "quick", "fair"))["online_update_scale"] == 0.5


def test_the_quick_preset_runs_arm2d_on_the_authors_lines_and_says_so(tmp_path, tiny_budget, capsys):
    """Issue 44: at the paper's text lines 20 quick episodes rarely reach the reward, so the quick preset runs
    arm2d_easy and arm2d_hard on the authors' lines; the paper preset and every other task run as named."""
    def tasks(*argv):
        return {spec["task"] for spec in eval_run.parse_args(["--no-video", *argv]).specs}

    assert tasks("--task", "arm2d_hard") == {"arm2d_hard_code"}
    assert tasks("--task", "arm2d_easy") == {"arm2d_easy_code"}
    assert tasks("--task", "arm2d_hard", "--preset", "paper") == {"arm2d_hard"}
    for task in ("arm2d_hard_code", "arm10_hard", "fourrooms_grid"):
        assert tasks("--task", task) == {task}
    argv = ["--task", "arm2d_hard", "--methods", "random", "--seeds", "1", "--workers", "1", "--no-video",
            "--out", str(tmp_path)]
    assert eval_run.main(argv) == 0
    printed = capsys.readouterr().out
    assert "arm2d_hard runs as arm2d_hard_code" in printed and "y < 11" in printed and "y < 9" in printed
    assert "| arm2d_hard_code | fair | quick | random |" in printed


@pytest.mark.parametrize("argv, message", [
    (["--task", "nope"], "valid tasks: fourrooms_grid"),
    (["--task", "fourrooms_grid", "--methods", "random,bogus"], "valid methods: random"),
    (["--task", "fourrooms_grid", "--preset", "huge"], "valid presets: quick, paper"),
    (["--task", "fourrooms_grid", "--protocol", "x"], "valid protocols: fair, paper"),
    (["--task", "fourrooms_grid", "--seeds", "0"], "positive integer"),
    (["--task", "fourrooms_grid", "--workers", "-1"], "positive integer"),
    (["--task", "fourrooms_grid", "--first-seed", "-1"], "non-negative integer"),
])
def test_bad_arguments_are_clear_errors(argv, message, capsys):
    with pytest.raises(SystemExit):
        eval_run.parse_args(argv)
    assert message in capsys.readouterr().err


def test_out_that_is_a_file_is_a_clear_error(tmp_path, capsys):
    path = tmp_path / "file"
    path.write_text("x")
    with pytest.raises(SystemExit):
        eval_run.parse_args(["--task", "fourrooms_grid", "--out", str(path)])
    assert "is a file" in capsys.readouterr().err


def test_an_override_sets_one_nested_field_and_keeps_the_rest():
    from agents.registry import default_config
    from eval import overrides

    config = default_config("dsaa", "arm2d_hard")
    beta = overrides.parse("dsaa.abstraction.beta=2", ("soft_q", "dsaa"))
    assert (beta.method, beta.path, beta.value) == ("dsaa", ("abstraction", "beta"), "2")
    changed = overrides.apply(config, beta)
    assert changed.abstraction.beta == 2.0 and isinstance(changed.abstraction.beta, float)
    assert changed.abstraction.n_states == config.abstraction.n_states and changed.options == config.options
    assert config.abstraction.beta == 25.0  # the default is left as it was
    hidden = overrides.apply(config, overrides.parse("dsaa.abstraction.phi_hidden=32,16", ("dsaa",)))
    assert hidden.abstraction.phi_hidden == (32, 16)
    assert overrides.apply_all(config, [beta], "soft_q") == config  # another method's override is not applied


@pytest.mark.parametrize("text, message", [
    ("beta=2", "expected METHOD.FIELD=VALUE"),
    ("dsaa.abstraction.beta", "expected METHOD.FIELD=VALUE"),
    ("eigenoptions.x=1", "the methods run are: random, soft_q, dsaa"),
    ("random.x=1", "random has no config to set"),
    ("dsaa.abstraction.bta=2", "AbstractionConfig has no field 'bta'; its fields: n_states, tau"),
    ("dsaa.abstraction=2", "is a group of settings; name one of its fields: n_states"),
    ("dsaa.abstraction.beta.x=2", "dsaa.abstraction.beta is a single setting"),
    ("dsaa.abstraction.beta=two", "'two' is not a float"),
    ("dsaa.abstraction.n_states=2.5", "'2.5' is not an int"),
    ("dsaa.abstraction.relaxation=hard", "AbstractionConfig.relaxation must be one of gumbel, softmax, got 'hard'"),
    ("dsaa.walk.epsilon=1.5", "WalkConfig.epsilon must be a probability in [0, 1], got 1.5"),
    ("dsaa.options.soft_q.gamma=1", "SoftQConfig.gamma must be a discount in [0, 1), got 1.0"),
    ("soft_q.learner.batch_size=0", "SoftQConfig.batch_size must be an integer >= 1, got 0"),
])
def test_a_bad_override_is_a_clear_error_before_any_run(text, message, capsys):
    with pytest.raises(SystemExit):
        eval_run.parse_args(["--task", "arm2d_hard", "--set", text])
    err = capsys.readouterr().err
    assert message in err and f"--set {text!r}: " in err  # every error quotes the override as it was typed


QUICK_ARM_HASH = "bec889f3b40d"


def test_a_field_added_at_its_default_keeps_the_config_hashes_of_stored_runs(tmp_path):
    """DSAA's config hashes as computed before `centre_pixels` existed (commit e54e3b9): stores filled then
    still resume. A default changed on purpose changes a hash too: then update these, and say so.

    Changed on purpose on 2026-12-17: iterative DSAA (the arms' paper preset) hashes its seeding
    (agents.dsaa.agent.iteration_seeds); its hash was 8771d3a17895. Non-iterative runs' hashes did not move.
    Changed on purpose on 2026-12-19: the arms' protocol (online from the first step, the authors' loop;
    eval.presets) and DSAA's arm defaults; the arm hashes were e3cf0b7740d3 (paper) and 806c677d71af (quick).
    FourRooms' did not move: the new fields are left out of a default config's hash.
    Changed on purpose on 2026-12-24: the quick arms halve the online update rates (Budget.online_update_scale,
    0.2.5); the quick arm hash was 457ce93bdc0e. The paper presets' did not move."""
    from eval import overrides, runner

    before = {("fourrooms_grid", "paper"): "c9e6b0fdab3a", ("arm2d_hard", "paper"): "1f702e9314f2",
              ("arm2d_hard", "quick"): QUICK_ARM_HASH}
    for (task, preset), digest in before.items():
        spec, = runner.make_specs(task, ["dsaa"], [0], "fair", preset, budget(task, preset, "fair"), str(tmp_path),
                                  False)
        assert spec["config_hash"] == digest and "centre_pixels" not in spec["config"]["abstraction"], task
    centred, = runner.make_specs("fourrooms_grid", ["dsaa"], [0], "fair", "paper",
                                 budget("fourrooms_grid", "paper", "fair"), str(tmp_path), False,
                                 [overrides.parse("dsaa.abstraction.centre_pixels=true", ("dsaa",))])
    assert centred["config"]["abstraction"]["centre_pixels"] is True
    assert centred["config_hash"] != before[("fourrooms_grid", "paper")]


def test_only_dsaa_with_several_exploration_iterations_is_iterative_and_hashes_its_seeding(tmp_path):
    """One predicate decides both what `_execute` runs and whether the hash names the seeding."""
    from eval import runner

    from eval.presets import PRETRAINED_ARMS

    arm_paper, arm_quick = PRETRAINED_ARMS, budget("arm2d_hard", "quick", "fair")  # today's arms iterate online
    assert arm_paper.exploration_iterations == 10 and arm_quick.exploration_iterations == 1
    assert budget("arm2d_hard", "paper", "fair").exploration_iterations == 1
    assert runner.is_iterative("dsaa", arm_paper)
    assert not runner.is_iterative("soft_q", arm_paper) and not runner.is_iterative("dsaa", arm_quick)
    soft_q, = runner.make_specs("arm2d_hard", ["soft_q"], [0], "fair", "paper", arm_paper, str(tmp_path), False)
    payload = {"budget": runner.config_json(arm_paper), "config": soft_q["config"], "tasks": soft_q["tasks"]}
    assert soft_q["config_hash"] == runner.config_hash(payload)  # no seeding in a non-iterative run's hash


def test_an_override_changes_the_config_hash_and_reaches_the_run(tmp_path, monkeypatch):
    from eval import overrides, runner

    override = overrides.parse("eigenoptions.n_eigenvectors=2", ("eigenoptions",))
    default, = runner.make_specs("fourrooms_grid", ["eigenoptions"], [0], "fair", "quick", TINY, str(tmp_path), False)
    changed, = runner.make_specs("fourrooms_grid", ["eigenoptions"], [0], "fair", "quick", TINY, str(tmp_path), False,
                                 [override])
    assert default["overrides"] == [] and changed["overrides"] == ["eigenoptions.n_eigenvectors=2"]
    assert changed["config"]["n_eigenvectors"] == 2 and default["config"]["n_eigenvectors"] == 4
    assert changed["config_hash"] != default["config_hash"]
    made = []
    real_make = runner.make_method
    monkeypatch.setattr(runner, "make_method", lambda *args: made.append(args[-1]) or real_make(*args))
    record = runner.execute(changed)
    assert made[0].n_eigenvectors == 2  # the run itself used the changed config
    assert record["provenance"]["overrides"] == ["eigenoptions.n_eigenvectors=2"]
    assert leaderboard.overrides_in([record]) == ["eigenoptions.n_eigenvectors=2"]
    leaderboard.write_markdown([], [], tmp_path / "leaderboard.md", leaderboard.overrides_in([record]))
    assert "made with `--set eigenoptions.n_eigenvectors=2`" in (tmp_path / "leaderboard.md").read_text()


def test_a_run_records_the_commit_it_was_scheduled_at(tmp_path, monkeypatch):
    """Runs recorded the commit at their end: one started before a commit and finished after named the later."""
    monkeypatch.setattr(runner, "git_commit", lambda: "scheduled")
    spec, = runner.make_specs("fourrooms_grid", ["random"], [0], "fair", "quick", TINY, str(tmp_path), False)
    monkeypatch.setattr(runner, "git_commit", lambda: "later")
    assert runner.execute(spec)["provenance"]["git_commit"] == "scheduled"


def test_eval_run_refuses_to_mix_two_configs_of_a_method_in_one_store(tmp_path, capsys):
    out = tmp_path / "runs"
    store = ResultsStore(out)
    store.put(RunKey("arm10_hard", "fair", "quick", "dsaa", 0, "0123456789ab"),
              {"metrics": {}, "episodes": [], "config": {}, "provenance": {}, "wall_seconds": 1.0})
    store.close()
    argv = ["--task", "arm10_hard", "--methods", "dsaa", "--out", str(out), "--set", "dsaa.abstraction.beta=2"]
    assert eval_run.main(argv) == 2
    err = capsys.readouterr().err
    assert "already holds dsaa runs of arm10_hard" in err and "0123456789ab" in err
    assert "set: dsaa.abstraction.beta=2" in err and "use another --out" in err
    assert len(ResultsStore(out).runs()) == 1  # nothing ran, nothing was written


@pytest.fixture
def tiny_budget(monkeypatch):
    monkeypatch.setattr(eval_run, "budget", lambda task, preset, protocol: TINY)


def test_first_seed_runs_the_seeds_from_k_and_the_pool_of_both_stores_equals_one_store(tmp_path, tiny_budget,
                                                                                       capsys):
    def run(out, *extra):
        argv = ["--task", "fourrooms_grid", "--methods", "random", "--out", str(tmp_path / out), "--workers", "1",
                "--no-video", *extra]
        assert eval_run.main(argv) == 0

    run("first", "--seeds", "1")
    run("later", "--seeds", "2", "--first-seed", "1")
    run("whole", "--seeds", "3")
    out = capsys.readouterr().out
    assert "seeds 1-2" in out
    assert "  done 2 of 2: random seed 2 (" in out and "  done 3 of 3: random seed 2 (" in out  # no terminal: lines
    assert [r["seed"] for r in ResultsStore(tmp_path / "later").runs()] == [1, 2]
    assert leaderboard.main(["--runs", str(tmp_path / "first"), str(tmp_path / "later"),
                             "--out", str(tmp_path / "pool")]) == 0
    for name in ("leaderboard.md", "leaderboard.csv", "per_goal.csv"):
        assert (tmp_path / "pool" / name).read_text() == (tmp_path / "whole" / name).read_text()


def test_a_failed_video_never_loses_the_finished_run(tmp_path, tiny_budget, monkeypatch, capsys):
    """Rendering that fails (no GL, say) while the last episode is filmed: the run is stored all the same,
    its record says what failed, and eval.run warns."""
    from suite.arm import _ArmEnv

    def broken(self):
        raise RuntimeError("no GL context here")

    monkeypatch.setattr(_ArmEnv, "render", broken)
    out = tmp_path / "runs"
    assert eval_run.main(["--task", "arm2d_hard", "--methods", "random", "--seeds", "1", "--workers", "1",
                          "--out", str(out)]) == 0
    [run] = ResultsStore(out).runs()
    assert run["provenance"]["artifacts"]["error"] == ("RuntimeError: rendering episode 2 failed: RuntimeError: "
                                                       "no GL context here")
    assert len(run["metrics"]["return"]) == TINY.n_episodes  # every episode ran, the filmed one included
    assert "random seed 0 is stored, but its video or picture failed: RuntimeError" in capsys.readouterr().err


@pytest.mark.slow
def test_quick_run_writes_every_file_and_a_rerun_skips_finished_runs(tmp_path, tiny_budget, capsys):
    out = tmp_path / "runs"
    argv = ["--task", "fourrooms_grid", "--out", str(out), "--workers", "1"]
    assert eval_run.main(argv) == 0
    printed = capsys.readouterr().out
    assert "quick preset" in printed and "| fourrooms_grid | fair | quick | dsaa | diffusion_time |" in printed
    for name in ("results.sqlite", "leaderboard.md", "leaderboard.csv", "leaderboard.html", "diffusion_time.png",
                 "per_goal.csv", "diffusion_per_goal.png"):
        assert (out / name).is_file(), name
    with (out / "per_goal.csv").open() as handle:
        per_goal = list(csv.DictReader(handle))
    tasks = goal_tasks("fourrooms_grid", "fair", TINY.n_tasks)
    assert len(per_goal) == 5 * TINY.n_tasks and per_goal[1]["goal"] == "%d %d" % tasks[1][1]
    methods = ("random", "eigenoptions", "successor_options", "contrastive", "dsaa")
    for method in methods:
        assert (out / "videos" / f"fourrooms_grid_fair_quick_{method}.mp4").stat().st_size > 0
    assert (out / "abstractions" / "fourrooms_grid_fair_quick_dsaa" / "abstraction.png").is_file()
    with (out / "leaderboard.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert [r["method"] for r in rows if r["metric"] == "diffusion_time"] == list(methods)
    assert [r["method"] for r in rows if r["metric"] == "exact_diffusion_time"] == list(methods[:3])  # tables
    assert list(rows[0]) == list(leaderboard.COLUMNS)
    runs = ResultsStore(out).runs()
    assert len(runs) == 5
    assert {"mujoco", "torch", "dm-control", "gymnasium"} <= set(runs[0]["provenance"]["versions"])
    assert runs[0]["provenance"]["env_id"] == "dsaa/FourRoomsGrid-v0"
    cpu = runs[0]["provenance"]["cpu"]  # which CPU kind can repeat the run bit for bit
    assert cpu == runner.cpu_kind() and cpu["torch_capability"] == torch.backends.cpu.get_cpu_capability()
    assert eval_run.main(argv) == 0  # again: everything is already there
    assert "5 already in" in capsys.readouterr().out and len(ResultsStore(out).runs()) == 5


_KILLABLE = """
import sys
import eval.run as r
from eval.presets import Budget
r.budget = lambda *a: Budget(**{budget!r})
sys.exit(r.main({argv!r}))
"""


def _run_tiny(out, methods, wait_for_runs=None):
    from dataclasses import asdict

    argv = ["--task", "fourrooms_grid", "--methods", methods, "--seeds", "2", "--out", str(out), "--workers", "1",
            "--no-video"]
    code = textwrap.dedent(_KILLABLE.format(budget=asdict(TINY), argv=argv))
    process = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    if wait_for_runs is None:
        assert process.wait(timeout=600) == 0, process.stderr.read().decode()
        return
    deadline = time.time() + 600
    while time.time() < deadline:  # kill -9 as soon as some but not all runs are stored
        if (out / "results.sqlite").exists():
            try:
                with sqlite3.connect(out / "results.sqlite") as db:
                    if db.execute("SELECT COUNT(*) FROM runs").fetchone()[0] >= wait_for_runs:
                        break
            except sqlite3.OperationalError:
                pass
        time.sleep(0.05)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()


@pytest.mark.slow
def test_a_sweep_killed_midway_resumes_to_the_same_table(tmp_path):
    methods = "random,eigenoptions,successor_options"
    _run_tiny(tmp_path / "whole", methods)
    _run_tiny(tmp_path / "killed", methods, wait_for_runs=2)
    stored = len(ResultsStore(tmp_path / "killed").runs())
    assert 2 <= stored < 6
    _run_tiny(tmp_path / "killed", methods)
    assert len(ResultsStore(tmp_path / "killed").runs()) == 6  # no duplicates
    assert (tmp_path / "killed" / "leaderboard.csv").read_text() == (tmp_path / "whole" / "leaderboard.csv").read_text()


def _proc(pid: int, name: str) -> str | None:
    """/proc/PID/NAME, or None once the process is gone."""
    try:
        return Path(f"/proc/{pid}/{name}").read_text()
    except OSError:
        return None


def _state_and_parent(pid: int) -> tuple[str, int] | None:
    """A process's state letter ('Z': a zombie) and parent pid, from /proc/PID/stat."""
    stat = _proc(pid, "stat")
    if stat is None:
        return None
    state, parent = stat.rsplit(")", 1)[1].split()[:2]  # after the command name, which may hold spaces
    return state, int(parent)


def _alive(pid: int) -> bool:
    status = _state_and_parent(pid)
    return status is not None and status[0] != "Z"


def _pool_workers(driver: int) -> set[int]:
    """The live multiprocessing spawn workers whose parent is `driver`."""
    workers = set()
    for pid in (int(path.name) for path in Path("/proc").iterdir() if path.name.isdigit()):
        status = _state_and_parent(pid)
        if status and status[0] != "Z" and status[1] == driver and "spawn" in (_proc(pid, "cmdline") or ""):
            workers.add(pid)
    return workers


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads the process table from /proc")
def test_a_killed_sweep_driver_leaves_no_worker_running():
    """kill -9 of `eval.run --workers 2` (or of an abstraction sweep) used to leave its pool's workers
    running their runs to the end; they now exit within seconds (eval.sweep._exit_with_driver)."""
    code = ("import time\nfrom eval.sweep import run_local\n"
            "run_local([600, 600], 2, lambda spec, record: None, job=time.sleep)\n")
    driver = subprocess.Popen([sys.executable, "-c", code], cwd=ROOT)
    try:
        deadline = time.time() + 120
        workers: set[int] = set()
        while time.time() < deadline and len(workers) < 2:  # both workers spawned and sleeping in their job
            workers = _pool_workers(driver.pid)
            time.sleep(0.2)
        assert len(workers) == 2, workers
        time.sleep(1.0)
    finally:
        driver.kill()
        driver.wait()
    deadline = time.time() + 30
    while time.time() < deadline and any(_alive(pid) for pid in workers):
        time.sleep(0.2)
    left = [pid for pid in workers if _alive(pid)]
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    assert left == []


@pytest.mark.slow
def test_ray_backend_gives_the_same_records_as_the_local_pool(tmp_path):
    pytest.importorskip("ray")
    from eval import sweep
    from eval.runner import make_specs

    specs = make_specs("fourrooms_grid", ["random", "eigenoptions"], [0, 1], "fair", "quick", TINY, str(tmp_path),
                       False)
    results = {}
    for backend in ("local", "ray"):
        got = {}
        sweep.run(specs, backend, 2, None, lambda s, r, got=got: got.__setitem__((s["method"], s["seed"]), r))
        results[backend] = got
    assert set(results["ray"]) == set(results["local"]) == {(m, s) for m in ("random", "eigenoptions") for s in (0, 1)}
    for key, record in results["local"].items():
        assert results["ray"][key]["metrics"] == record["metrics"]
        assert results["ray"][key]["episodes"] == record["episodes"]


@pytest.mark.slow
def test_iterative_exploration_budget_runs_dsaa_through_its_iterations(tmp_path):
    from dataclasses import asdict, replace

    from eval.runner import execute, make_specs

    budget = replace(TINY, exploration_iterations=2)
    spec, = make_specs("arm2d_easy", ["dsaa"], [0], "fair", "quick", budget, str(tmp_path), False)
    record = execute(spec)
    iterations = record["provenance"]["pretrain"]["iterations"]
    assert [it["policy"] for it in iterations] == ["uniform", "dsaa_options"]
    assert len(record["metrics"]["return"]) == TINY.n_episodes
    assert asdict(budget)["exploration_iterations"] == 2 and spec["budget"] == asdict(budget)


def test_help_explains_every_flag_and_lists_the_choices(capsys):
    with pytest.raises(SystemExit):
        eval_run.parse_args(["--help"])
    text = " ".join(capsys.readouterr().out.split())  # argparse wraps the lines
    for choices in ("--preset {quick,paper}", "--protocol {fair,paper}", "--backend {local,ray}"):
        assert choices in text, choices
    assert "not a result" in text and "one Ray task per run" in text and "--device" not in text
    with pytest.raises(SystemExit):  # the agents run on the CPU: the flag that was always refused is gone
        eval_run.parse_args(["--task", "arm2d_hard", "--device", "cuda"])
    assert "unrecognized arguments: --device cuda" in capsys.readouterr().err


def test_a_wheel_records_the_commit_it_was_built_from(tmp_path, monkeypatch):
    """Runs from an installed wheel recorded git_commit None: setup.py now writes it into the wheel."""
    import subprocess
    import sys
    import types
    import zipfile

    from eval import runner

    root = Path(__file__).resolve().parents[2]
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", str(root),
                    "-w", str(tmp_path)], check=True, capture_output=True)
    [wheel] = tmp_path.glob("dsaa_bench-*.whl")
    head = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, cwd=root).stdout.strip()
    with zipfile.ZipFile(wheel) as archive:
        assert f"GIT_COMMIT = {head!r}" in archive.read("eval/_build.py").decode()
    monkeypatch.setitem(sys.modules, "eval._build", types.SimpleNamespace(GIT_COMMIT="abc123"))
    assert runner.git_commit() == "abc123"  # an installed wheel's, before any git repository around it
    monkeypatch.delitem(sys.modules, "eval._build")
    assert runner.git_commit() == head and not (root / "eval" / "_build.py").exists()
