"""The results' own machinery: Figure 1's exact SR, the abstraction metrics and the abstraction sweep."""

import csv
import json
import re
import subprocess
from functools import cache, partial
from pathlib import Path

import numpy as np
import pytest

from agents.abstraction import abstraction_metrics, room_purity
from agents.dsaa import iteration_seeds
from eval import abstraction_sweep
from eval.sr_distance import (
    cell_successor_representation,
    distances,
    figure,
    transition_matrix,
    wall_hugging_moves,
    wall_sides,
)
from suite.layout import MOVES, get_layout

TWO_ROOMS = get_layout("tworooms")
ROOT = Path(__file__).resolve().parents[1]


def test_wall_hugging_option_keeps_the_wall_on_its_right_and_ends_beside_the_door():
    moves = wall_hugging_moves(TWO_ROOMS)
    assert set(moves) == {cell for cell in TWO_ROOMS.free_cells if wall_sides(TWO_ROOMS, cell)}
    assert moves[(3, 1)] == 2 and moves[(8, 3)] == 1 and moves[(5, 8)] == 0 and moves[(1, 5)] == 3  # W, S, E, N walls
    assert moves[(8, 1)] == 1  # south-west corner: along the bottom wall
    ends = set()
    for start in moves:
        cell = start
        while cell in moves:
            cell = TWO_ROOMS.step(cell, moves[cell])
        ends.add(cell)
    assert ends == {(4, 8), (4, 10)}  # beside the door (4, 9), the only border cells with no wall next to them


def test_exact_sr_without_the_option_is_the_inverse_of_the_grid_random_walk():
    gamma = 0.9
    cells = TWO_ROOMS.free_cells
    P = np.zeros((len(cells), len(cells)))
    for i, cell in enumerate(cells):
        for action in range(len(MOVES)):
            P[i, TWO_ROOMS.cell_index[TWO_ROOMS.step(cell, action)]] += 0.25
    expected = np.linalg.inv(np.eye(len(cells)) - gamma * P)
    np.testing.assert_allclose(cell_successor_representation(TWO_ROOMS, False, gamma), expected, atol=1e-10)


@pytest.mark.parametrize("with_option", [False, True])
def test_exact_sr_is_a_discounted_occupancy(with_option):
    P, states = transition_matrix(TWO_ROOMS, with_option)
    np.testing.assert_allclose(P.sum(axis=1), 1.0)
    psi = cell_successor_representation(TWO_ROOMS, with_option, 0.95)
    np.testing.assert_allclose(psi.sum(axis=1), 1 / (1 - 0.95))  # every step is spent in some cell
    assert (psi >= 0).all() and np.all(np.diag(psi) >= 1)


def test_the_option_shrinks_sr_distances_as_in_figure_1(tmp_path):
    """The paper's caption: distances are significantly smaller with the wall-hugging option."""
    for reference in ((4, 4), (4, 13), (6, 6)):
        plain = distances(TWO_ROOMS, cell_successor_representation(TWO_ROOMS, False), reference)
        hugging = distances(TWO_ROOMS, cell_successor_representation(TWO_ROOMS, True), reference)
        assert hugging.max() < 0.9 * plain.max() and hugging.mean() < 0.9 * plain.mean()
    summary = figure(tmp_path / "figure1.png")
    assert (tmp_path / "figure1.png").stat().st_size > 10_000
    assert set(summary["rows"]) == {"uniform random", "uniform random + wall-hugging option"}


def test_room_purity_is_one_for_a_refinement_of_the_rooms_and_less_otherwise():
    rooms = np.array([0, 0, 0, 0, 1, 1, 1, 1])
    assert room_purity(np.array([0, 0, 1, 1, 2, 2, 3, 3]), rooms) == 1.0  # N=4 splitting each room in two
    assert room_purity(np.array([0, 0, 0, 1, 1, 1, 1, 1]), rooms) == 7 / 8  # one cell on the wrong side
    metrics = abstraction_metrics(np.array([0, 0, 1, 1, 2, 2, 3, 3, 0]), 4, np.append(rooms, -1))  # a door
    assert metrics["room_purity"] == 1.0 and metrics["adjusted_rand_index"] < 1


def test_abstraction_sweep_summarizes_seeds_and_resumes(tmp_path, capsys):
    argv = ["--group", "figure5", "--seeds", "1", "--workers", "1", "--out", str(tmp_path),
            "--extra", "--steps 2000 --updates 20 --batch-size 64"]
    assert abstraction_sweep.main(argv) == 0
    rows = (tmp_path / "figure5.csv").read_text().splitlines()
    assert len(rows) == 1 + len(abstraction_sweep.GROUPS["figure5"])
    assert (tmp_path / "figure5.png").exists() and "room purity" in (tmp_path / "figure5.md").read_text()
    with open(tmp_path / "figure5_per_seed.csv") as handle:
        per_seed = {row["config"]: row for row in csv.DictReader(handle)}
    assert list(per_seed) == list(abstraction_sweep.GROUPS["figure5"])
    summary = {row["config"]: row for row in csv.DictReader(rows)}
    for name, row in per_seed.items():  # one seed: the summary's mean is that seed's value
        assert row["seed"] == "0" and float(row["balance"]) == float(summary[name]["balance_mean"])
    assert per_seed["noisy_n16"]["noise_invariance"] and per_seed["uniform_n4"]["noise_invariance"] == ""
    metrics = json.loads((tmp_path / "expert_n8" / "seed0" / "metrics.json").read_text())
    assert metrics["config"]["n_states"] == 8 and metrics["dataset"]["policy"] == "expert"
    noisy = json.loads((tmp_path / "noisy_n16" / "seed0" / "metrics.json").read_text())
    assert 0 <= noisy["noise_invariance"] <= 1 and "noise_invariance" not in metrics
    capsys.readouterr()
    assert abstraction_sweep.main(argv) == 0  # the same sweep again: nothing to run
    assert "4 already done, 0 to run" in capsys.readouterr().out


def test_sweep_cells_print_no_negative_zero():
    """A mean that rounds to zero (an ARI of -2e-5 on a collapsed run) prints 0.00, a missing field '-'."""
    assert abstraction_sweep._pm({"ari_mean": -2.03e-05, "ari_std": 1e-5}, "ari") == "0.00 ± 0.00"
    assert abstraction_sweep._pm({"ari_mean": -0.012, "ari_std": 0.0}, "ari") == "-0.01 ± 0.00"
    assert abstraction_sweep._pm({}, "ari") == "-"


def test_abstraction_sweep_rejects_an_unknown_group():
    with pytest.raises(SystemExit):
        abstraction_sweep.main(["--group", "figure9"])


@pytest.mark.parametrize("task", ["arm2d_easy", "arm10_easy"])
def test_arm_points_follow_the_links_from_the_base_to_the_fingertip(task):
    import suite

    env = suite.make(task).unwrapped
    zero = env.arm_points(np.zeros(env.n_joints))
    assert zero.shape == (env.n_joints + 1, 2)
    np.testing.assert_allclose(zero[0], [0, 0], atol=1e-9)
    np.testing.assert_allclose(zero[-1], [30, 0], atol=1e-9)  # both arms reach 30 along +x
    up = env.arm_points(np.r_[90.0, np.zeros(env.n_joints - 1)])
    np.testing.assert_allclose(up[-1], [0, 30], atol=1e-9)
    links = np.linalg.norm(np.diff(env.arm_points(np.linspace(-40, 40, env.n_joints)), axis=0), axis=1)
    np.testing.assert_allclose(links, 30 / env.n_joints)
    with pytest.raises(ValueError, match="shape"):
        env.arm_points([0.0])


def _docs_script(name: str):
    """A script of docs/ (not a package) loaded as a module."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, ROOT / "docs" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_probe_pixels_tells_whether_the_cnn_can_see_the_rooms_and_which_abstraction_the_loss_prefers(tmp_path,
                                                                                                      capsys):
    """docs/probe_pixels.py on a small grid budget: the fresh CNN tells the cells apart, trained on the room
    labels it finds the rooms exactly, and DSAA's loss still scores the constant abstraction (Gumbel noise,
    a uniform marginal) below the rooms, whose SR error is higher."""
    probe = _docs_script("probe_pixels")
    assert probe.main(["--task", "fourrooms_grid", "--steps", "20000", "--updates", "300", "--seeds", "1",
                       "--out", str(tmp_path)]) == 0
    with open(tmp_path / "fourrooms_grid.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 1 and tuple(rows[0]) == probe.FIELDS
    row = {k: float(v) for k, v in rows[0].items() if k != "task"}
    assert row["seed"] == 0 and row["updates"] == 300 and row["beta"] == 2.0
    assert row["init_feature_similarity"] < 0.5 and row["init_logit_std"] > 0.01
    assert row["probe_ari"] == 1.0 and row["probe_balance"] > 0.95
    assert abs(row["constant_negentropy"] + np.log(4)) < 0.01  # the noise's batch marginal is nearly uniform
    assert row["rooms_sr_error"] > 2 * row["constant_sr_error"] and row["constant_loss"] < row["rooms_loss"]
    for field in ("rooms", "constant"):
        assert row[f"{field}_loss"] == pytest.approx(row[f"{field}_sr_error"] + 2.0 * row[f"{field}_negentropy"])
    assert "| seed | init_feature_similarity |" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        probe.main(["--seeds", "0"])
    assert "--seeds must be at least 1, got 0" in capsys.readouterr().err


@pytest.mark.slow
def test_check_iterations_compares_a_rerun_with_the_committed_iterations(monkeypatch, capsys):
    """docs/check_iterations.py on a tiny budget: it cannot match the paper-budget run, and must say so."""
    import agents.abstraction
    import agents.dsaa
    from eval import presets

    check = _docs_script("check_iterations")
    tiny = presets.Budget(2000, 1, 1, 1, 100, training_scale=0.01, exploration_iterations=2)
    monkeypatch.setattr(presets, "budget", lambda task, preset, protocol: tiny)
    entropy, train = agents.abstraction.negative_entropy, agents.dsaa.train_abstraction
    coverage = agents.dsaa.coverage
    assert check.main(["--task", "arm2d_hard", "--step", "arm2d_hard_beta2", "--set", "dsaa.abstraction.beta=2",
                       "--seed", "0"]) == 1
    out = capsys.readouterr().out
    assert "| iteration | data balance | committed |" in out and "some iterations differ" in out
    assert "Retrained with the committed run's seeding, 'offset' (agents.dsaa.iteration_seeds)." in out  # made before
    assert re.search(r"^\| 1 \| [0-9.]+ \| [0-9.]+ \| \d+ \| \d+ \| \d+ \| [\d,]+ \|", out, re.M)
    final = re.findall(r"^\| (\d) \| ([\d,]+) \| ([\d,]+) \| [-\d, ]+ \|$", out, re.M)
    assert [int(s) for s, _, _ in final] == list(range(8))  # the arms' N = 8 abstract states
    assert sum(int(n.replace(",", "")) for _, n, _ in final) == tiny.reward_free_steps
    assert all(int(b.replace(",", "")) <= int(n.replace(",", "")) for _, n, b in final)
    restored = (agents.abstraction.negative_entropy, agents.dsaa.train_abstraction, agents.dsaa.coverage)
    assert restored == (entropy, train, coverage)
    # --iterations 1: the abstraction of the seed's uniform data alone, compared with the committed iteration 0
    check.main(["--task", "arm2d_hard", "--seed", "0", "--iterations", "1"])
    out = capsys.readouterr().out
    assert re.findall(r"^\| (\d) \| [0-9.]+ \| [0-9.]+ \| \d+ \| \d+ \| \d+ \| [\d,]+ \|", out, re.M) == ["0"]
    check.main(["--task", "arm10_easy", "--step", ARM10_INDEPENDENT_SEEDS8_9, "--seed", "8", "--iterations", "1"])
    assert "Retrained with the committed run's seeding, 'independent'" in capsys.readouterr().out  # its rows name it
    for bad in (["--seed", "99"],  # no such committed seed
                ["--iterations", "3", "--seed", "0"],  # more than the preset's 2
                ["--step", "arm2d_easy", "--seed", "0"],  # another task's runs
                ["--step", "nope", "--seed", "0"],
                ["--set", "dsaa.abstraction.betta=2", "--seed", "0"]):
        with pytest.raises(SystemExit):
            check.main(["--task", "arm2d_hard", *bad])
    errors = capsys.readouterr().err
    for named in ("seed 99", "--iterations must be in 1..2 (the preset's), got 3", "arm2d_easy", "'nope'", "betta"):
        assert named in errors, named


def test_arm_abstraction_cli_draws_poses_per_abstract_state(tmp_path):
    from agents.abstraction import main

    assert main(["--task", "arm2d_hard", "--steps", "2000", "--updates", "20", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "poses.png").stat().st_size > 10_000


def committed_rows(step: str, metric: str) -> dict[str, dict[str, str]]:
    """The rows of one metric, by method, of the leaderboard that docs/reproduce.sh STEP committed."""
    with open(ROOT / "docs" / "results" / step / "leaderboard.csv") as handle:
        return {r["method"]: r for r in csv.DictReader(handle) if r["metric"] == metric}


def committed_diffusion_times(step: str) -> dict[str, dict[str, str]]:
    return committed_rows(step, "diffusion_time")


def iqm_with_ci(row: dict[str, str]) -> str:
    """A leaderboard row's IQM and 95% CI as the README prints them: '1.38 [1.22, 1.62]'."""
    return f"{float(row['iqm']):.2f} [{float(row['ci_low']):.2f}, {float(row['ci_high']):.2f}]"


def printed_iqm_with_ci(step: str, method: str, metric: str) -> str:
    """A method's IQM and 95% CI as the committed leaderboard.md prints them, from full precision: the CSV
    keeps 6 significant digits, and rounding those again can differ in the last digit (5.27499 is 5.275 in
    the CSV, which iqm_with_ci would print as 5.28)."""
    for line in (ROOT / "docs" / "results" / step / "leaderboard.md").read_text().splitlines():
        cells = [cell.strip() for cell in line.strip("|").split("|")]
        if len(cells) == 12 and cells[3] == method and cells[4] == metric:
            printed = f"{cells[8]} [{cells[9]}, {cells[10]}]"
            row = committed_rows(step, metric)[method]
            assert all(abs(float(cells[i]) - float(row[key])) <= 0.005 + 1e-9
                       for i, key in ((8, "iqm"), (9, "ci_low"), (10, "ci_high"))), (printed, row)
            return printed
    raise AssertionError(f"no {method} {metric} row in docs/results/{step}/leaderboard.md")


@pytest.mark.parametrize("doc", ["README.md", "docs/results.md"])
def test_every_file_a_document_links_is_committed(doc):
    """A picture or table the report (or the README) links, such as a sweep's montage, exists in the repository."""
    path = ROOT / doc
    targets = [t for t in re.findall(r"\]\(([^)#\s]+)", path.read_text()) if not t.startswith(("http:", "https:"))]
    assert targets
    assert [t for t in targets if not (path.parent / t).exists()] == []


def test_readme_headline_table_matches_the_committed_exports():
    """The README's Table 1 is copied from docs/results/*/leaderboard.csv: the two must not drift apart."""
    paper, fair = committed_diffusion_times("table1_grid_paper"), committed_diffusion_times("table1_grid_fair")
    readme = (ROOT / "README.md").read_text()
    names = {"random": "random", "eigenoptions": "eigenoptions", "successor_options": "successor options",
             "contrastive": "contrastive", "dsaa": "DSAA"}
    for method, shown in names.items():
        row = re.search(rf"^\| {shown} \| [^|]+ \| (.+) \| (.+) \|$", readme, re.M)
        assert row, f"no README row for {shown}"
        p, f = paper[method], fair[method]
        expected_paper = f"{float(p['mean']):.2f} ± {float(p['std']):.2f}, {p['unsolved']}/30"
        expected_fair = f"{iqm_with_ci(f)}, {f['unsolved']}/150"
        assert row.group(1).replace("**", "") == expected_paper
        assert row.group(2).replace("**", "") == expected_fair


def test_readme_point_mass_sentence_matches_the_committed_fair_export():
    """The README quotes contrastive's and DSAA's point-mass IQMs from docs/results/table1_fourrooms_fair."""
    rows = committed_diffusion_times("table1_fourrooms_fair")
    readme = " ".join((ROOT / "README.md").read_text().split())  # the sentence wraps across lines
    quote = f"contrastive beats DSAA (IQM {iqm_with_ci(rows['contrastive'])} against {iqm_with_ci(rows['dsaa'])}"
    assert quote in readme


ARM2D_TASKS = ("arm2d_easy", "arm2d_hard")
SHOWN = {"soft_q": "soft Q", "dsaa": "DSAA"}


def _committed_episodes(step: str) -> list[dict[str, str]]:
    """The online episodes (method, seed, episode, episode_return, success, ...) that docs/reproduce.sh STEP
    committed."""
    with (ROOT / "docs" / "results" / step / "per_episode.csv").open() as handle:
        return list(csv.DictReader(handle))


def _committed_iterations(step: str) -> list[dict[str, str]]:
    """DSAA's exploration iterations (method, seed, iteration, balance, edges, ...) that docs/reproduce.sh
    STEP committed."""
    with (ROOT / "docs" / "results" / step / "per_iteration.csv").open() as handle:
        return list(csv.DictReader(handle))


def _reproduce_commands() -> str:
    """docs/reproduce.sh as one line: continuation lines joined, whitespace runs collapsed, so a test can look
    for a whole command however the script wraps it."""
    return " ".join((ROOT / "docs" / "reproduce.sh").read_text().replace("\\\n", " ").split())


def _listed(items) -> str:
    """Items as the report's sentences list them: 'a', 'a and b', 'a, b and c'."""
    items = [str(item) for item in items]
    return items[0] if len(items) == 1 else f"{', '.join(items[:-1])} and {items[-1]}"


def _spanned(items) -> str:
    """A run of consecutive numbers as the report's sentences give it: 'a to b' for more than two, else _listed."""
    items = sorted(items)
    if len(items) > 2 and items == list(range(items[0], items[-1] + 1)):
        return f"{items[0]} to {items[-1]}"
    return _listed(items)


def _seeds_named(seeds) -> str:
    """Seeds as the report's sentences name them: 'seed 1', 'seeds 1 and 3'."""
    return f"seed{'s' * (len(seeds) > 1)} {_listed(seeds)}"


def _rewarded_cell(row: dict[str, str]) -> str:
    """A rewarded episode as the report's tables show it: 'episode (return)'."""
    return f"{row['episode']} ({int(float(row['episode_return'])):,})"


def _rewarded_by_seed(rows: list[dict[str, str]], method: str) -> dict[int, list[str]]:
    """Every seed of `method` in these committed episodes, with its rewarded episodes as 'episode (return)'
    ([] for a seed never rewarded)."""
    seeds: dict[int, list[str]] = {}
    for row in rows:
        if row["method"] == method:
            seeds.setdefault(int(row["seed"]), []).extend([_rewarded_cell(row)] * (row["success"] == "True"))
    return seeds


def _rewarded_in_words(cell: str) -> str:
    """A rewarded-episode cell as the report's sentences give it: '11 (1,476)' -> '11, return 1,476'."""
    return cell.replace(" (", ", return ").rstrip(")")


def _rewarded_episodes_cell(cells: list[str]) -> str:
    """A seed's rewarded episodes as the report's tables list them: 'a, b', or '-' for none."""
    return ", ".join(cells) or "-"


def _balance_cell(seed: dict) -> str:
    """A DSAA seed's data balance as the report's tables show it: the mean over its exploration iterations,
    the final iteration's in brackets."""
    return f"{np.mean(seed['balance']):.2f} ({seed['balance'][-1]:.2f})"


def test_arm2d_per_seed_table_matches_the_committed_episodes():
    """docs/results.md's per-seed Arm2D table is read off docs/results/arm2d_*/per_episode.csv."""
    successes = {}
    for task in ARM2D_TASKS:
        for row in _committed_episodes(task):
            cell = successes.setdefault((task, row["method"], int(row["seed"])), [])
            if row["success"] == "True":
                cell.append(_rewarded_cell(row))
    seeds = sorted({seed for _, _, seed in successes})
    report = (ROOT / "docs" / "results.md").read_text()
    for seed in seeds:
        cells = [_rewarded_episodes_cell(successes[key]) if key in successes else "not run"
                 for key in ((task, method, seed) for task in ARM2D_TASKS for method in SHOWN)]
        assert f"| {seed} | " + " | ".join(cells) + " |" in report, f"seed {seed}"


def _without_task(rows: list[dict[str, str]]) -> list[dict[str, str]]:
    return [{k: v for k, v in row.items() if k != "task"} for row in rows]


def _assert_the_tasks_agree_until_easys_first_reward(easy_steps, hard_step: str) -> None:
    """arm2d_hard's runs committed by HARD_STEP against arm2d_easy's of the same seeds (in EASY_STEPS): the
    reward-free phase does not see the task line, so DSAA's exploration iterations are the same row for row;
    online, both tasks reward nothing until the ball is below y = 11, so every method's episodes are the same
    up to the first one arm2d_easy rewards, and that one differs (its reward is learnt from)."""
    hard = _without_task(_committed_episodes(hard_step))
    runs = sorted({(r["method"], r["seed"]) for r in hard})
    easy = _without_task([r for step in easy_steps for r in _committed_episodes(step)
                          if (r["method"], r["seed"]) in runs])
    assert runs == sorted({(r["method"], r["seed"]) for r in easy})
    assert _without_task([r for step in easy_steps for r in _committed_iterations(step)
                          if (r["method"], r["seed"]) in runs]) == _without_task(_committed_iterations(hard_step))
    for method, seed in runs:
        mine = [[r for r in rows if (r["method"], r["seed"]) == (method, seed)] for rows in (easy, hard)]
        first = next((i for i, r in enumerate(mine[0]) if float(r["episode_return"]) > 0), len(mine[0]))
        assert mine[0][:first] == mine[1][:first], (method, seed)
        assert first == len(mine[0]) or mine[0][first] != mine[1][first], (method, seed)


def test_arm2d_easy_and_hard_runs_agree_until_easys_first_reward():
    """Section 5's determinism check: the tasks' runs of a seed are one run until arm2d_easy's first reward."""
    _assert_the_tasks_agree_until_easys_first_reward(["arm2d_easy"], "arm2d_hard")
    text = " ".join((ROOT / "docs" / "results.md").read_text().split())
    assert ("for all 10 seeds, `per_iteration.csv` is the same on both tasks, apart from the task column. The "
            "online episodes are identical too until the first episode with the ball below y = 11 (`arm2d_easy`'s "
            "reward), for both methods") in text


def _improvements(folder: Path) -> dict[str, str]:
    """P(DSAA better) by baseline, two decimals as the report shows it, from FOLDER/improvements.csv."""
    with open(folder / "improvements.csv") as handle:
        return {row["baseline"]: f"{float(row['p_dsaa_better']):.2f}" for row in csv.DictReader(handle)}


def _committed_improvements(step: str) -> dict[str, str]:
    """P(DSAA better) by baseline from the improvements.csv that docs/reproduce.sh STEP committed."""
    return _improvements(ROOT / "docs" / "results" / step)


def _rounded_iqm(row: dict[str, str]) -> str:
    """A leaderboard row's IQM and 95% CI as section 5's tables show returns: '48 [7, 154]'."""
    return f"{round(float(row['iqm'])):,} [{round(float(row['ci_low'])):,}, {round(float(row['ci_high'])):,}]"


def test_arm2d_summary_table_matches_the_committed_leaderboards():
    """Section 5's summary rows (seeds rewarded, mean_return IQM [CI], P(DSAA better)) are the exports' numbers."""
    report = (ROOT / "docs" / "results.md").read_text()
    for task in ARM2D_TASKS:
        rows = committed_rows(task, "mean_return")
        p_better = _committed_improvements(task)["soft_q"]
        for method, shown in SHOWN.items():
            row = rows[method]
            line = next((line for line in report.splitlines() if line.startswith(f"| `{task}` ")
                         and f" | {shown} | " in line), None)
            assert line, f"no summary row for {task}, {shown}"
            n, rewarded = int(row["n"]), int(row["n"]) - int(row["unsolved"])
            iqm = _rounded_iqm(row)
            assert f"| {rewarded} of {n}" in line, (task, method, rewarded, n)
            assert f"| {iqm} |" in line, (task, method, iqm)
            assert f"| {p_better if method == 'dsaa' else '-'} |" in line, (task, method, p_better)


def test_readme_arm2d_hard_sentence_matches_the_committed_leaderboard():
    """The README quotes arm2d_hard's P(DSAA better) and seed count from docs/results/arm2d_hard."""
    dsaa = committed_rows("arm2d_hard", "mean_return")["dsaa"]
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert f"its {dsaa['n']} seeds" in readme
    assert f"P(DSAA better) = {_committed_improvements('arm2d_hard')['soft_q']} on the mean return" in readme


@pytest.mark.parametrize("path", sorted((ROOT / "docs" / "results").glob("*/*_per_seed.csv")), ids=lambda p: p.stem)
def test_a_committed_per_seed_table_is_the_runs_of_its_summary(path):
    """A sweep's per-seed export holds every seed of every configuration of its summary, and the summary's
    mean and std over seeds are those of the per-seed rows."""
    group = path.stem.removesuffix("_per_seed")
    with open(path) as handle:
        runs = list(csv.DictReader(handle))
    with open(path.with_name(f"{group}.csv")) as handle:
        summary = list(csv.DictReader(handle))
    assert [row["config"] for row in summary] == list(abstraction_sweep.GROUPS[group])
    for row in summary:
        mine = [run for run in runs if run["config"] == row["config"]]
        assert [int(run["seed"]) for run in mine] == list(range(int(row["n_seeds"])))
        for field in ("adjusted_rand_index", "room_purity", "balance", "edges", "train_seconds"):
            if row.get(f"{field}_mean"):
                values = np.array([float(run[field]) for run in mine])
                assert np.isclose(values.mean(), float(row[f"{field}_mean"]), rtol=0, atol=1e-12), field
                assert np.isclose(values.std(), float(row[f"{field}_std"]), rtol=0, atol=1e-12), field
    assert len(runs) == sum(int(row["n_seeds"]) for row in summary)


def _kept_seeds(group: str, config: str, keep) -> tuple[list[str], int]:
    """The seeds of one configuration whose committed per-seed row passes keep, and how many seeds it has."""
    with open(ROOT / "docs" / "results" / group / f"{group}_per_seed.csv") as handle:
        runs = [row for row in csv.DictReader(handle) if row["config"] == config]
    kept = [row["seed"] for row in runs if keep({k: float(v) for k, v in row.items() if v and k != "config"})]
    return kept, len(runs)


def test_pixel_sentences_match_the_committed_per_seed_runs():
    """Section 6's counts of the seeds that found the rooms (ARI 1) or refined them (purity 1) at each budget,
    and of those that collapsed (grid and 64x64 renders), are the committed per-seed runs'."""
    report = " ".join((ROOT / "docs" / "results.md").read_text().split())
    rooms, refines = (lambda run: run["adjusted_rand_index"] > 0.999), (lambda run: run["room_purity"] == 1.0)
    collapsed = lambda run: run["balance"] < COLLAPSED  # noqa: E731
    kept = {(config, what): _kept_seeds(group, config, keep) for group, config, what, keep in [
        ("pixels_grid_paper", "pixels_grid_n4_paper", "rooms", rooms),
        ("pixels_grid_paper", "pixels_grid_n4_paper_beta10", "rooms", rooms),
        ("pixels_grid_paper", "pixels_grid_n4_paper_beta10", "collapsed", collapsed),
        ("pixels_grid_paper", "pixels_grid_n8_paper", "refines", refines),
        ("pixels_grid_paper", "pixels_grid_n8_paper_beta10", "collapsed", collapsed),
        ("pixels_grid", "pixels_grid_n4", "rooms", rooms),
        ("pixels_grid", "pixels_grid_n8", "refines", refines),
        ("pixels_mujoco", "pixels_fourrooms_n4", "collapsed", collapsed),
        ("pixels_mujoco", "pixels_arm2d_n16", "collapsed", collapsed),
        ("pixels_mujoco_paper", "pixels_fourrooms_n4_paper", "collapsed", collapsed)]}
    said = {key: f"{len(seeds)} of {n} seeds ({_listed(seeds)})" for key, (seeds, n) in kept.items()}
    expected = [
        f"the four rooms exactly, on {said['pixels_grid_n4_paper', 'rooms']} with beta 2 and on "
        f"{said['pixels_grid_n4_paper_beta10', 'rooms']} with the paper's beta 10",
        f"the CNN refines the rooms on {said['pixels_grid_n8_paper', 'refines']}",
        f"N=8 collapses on {said['pixels_grid_n8_paper_beta10', 'collapsed']}",
        f"beta 10 collapses on {said['pixels_grid_n4_paper_beta10', 'collapsed']}",
        f"beta 2 finds the rooms at N=4 on {said['pixels_grid_n4', 'rooms']}",
        f"N=8 refines the rooms on {said['pixels_grid_n8', 'refines']}",
        f"the point mass collapses on {said['pixels_fourrooms_n4', 'collapsed']}",
        f"So does the arm, at N=16, on {said['pixels_arm2d_n16', 'collapsed']}",
        f"At the paper's budget the point mass still collapses, on {said['pixels_fourrooms_n4_paper', 'collapsed']}",
    ]
    assert [sentence for sentence in expected if sentence not in report] == []
    readme = " ".join((ROOT / "README.md").read_text().split())
    with open(ROOT / "docs" / "results" / "ablations" / "ablations.csv") as handle:  # the MLP, the paper's beta 10
        mlp = next(row for row in csv.DictReader(handle) if row["config"] == "uniform_n4")
    found, n = kept["pixels_grid_n4_paper_beta10", "rooms"]
    assert (f"beta 10, the CNN finds the grid's four rooms on {len(found)} of {n} seeds (the MLP on "
            f"{mlp['rooms_recovered']} of {mlp['n_seeds']})") in readme
    # the README's "collapses ... on every seed tried"
    for config in ("pixels_fourrooms_n4", "pixels_arm2d_n16", "pixels_fourrooms_n4_paper"):
        seeds, n = kept[config, "collapsed"]
        assert len(seeds) == n, config


def _runs_of(runs: list[dict], config: str) -> list[dict]:
    """The per-seed runs of one configuration of a sweep group."""
    return [run for run in runs if run["config"] == config]


def _per_seed_runs(group: str) -> list[dict]:
    with open(ROOT / "docs" / "results" / group / f"{group}_per_seed.csv") as handle:
        return [{k: (v if k == "config" else float(v) if v else None) for k, v in row.items()}
                for row in csv.DictReader(handle)]


def test_figure5_sentences_match_the_committed_per_seed_runs():
    """Section 2's per-seed statements with the paper's beta 10: which seeds find the rooms, how many of the
    N = 8 and 16 runs collapse, and which run is the best of those."""
    report = " ".join((ROOT / "docs" / "results.md").read_text().split())
    runs = _per_seed_runs("figure5")
    uniform = [run for run in runs if run["config"] == "uniform_n4"]
    missed = [run for run in uniform if run["adjusted_rand_index"] < 0.999]
    assert len(missed) == 1
    assert (f"**(a) reproduces**: on {len(uniform) - 1} of {len(uniform)} seeds the abstraction is exactly the four "
            f"rooms") in report
    assert f"On seed {missed[0]['seed']:.0f}, two abstract states split" in report
    assert f"(ARI {missed[0]['adjusted_rand_index']:.2f})" in report
    larger = [run for run in runs if run["config"] != "uniform_n4"]
    near_zero = sum(round(run["balance"], 2) <= 0.01 for run in larger)
    assert (f"(balance 0.00 or 0.01 on {near_zero} of the {len(larger)} runs, and under 0.3 on "
            f"{sum(run['balance'] < 0.3 for run in larger)})") in report
    best = max(larger, key=lambda run: run["balance"])
    assert (f"The best seed here, {best['config'].split('_')[0]} seed {best['seed']:.0f} (balance "
            f"{best['balance']:.2f}, purity {best['room_purity']:.2f})") in report


def test_figure5_beta2_sentences_match_the_committed_per_seed_runs():
    """Section 2's per-seed statements with beta 2: (b) collapses on no seed, (d) refines the rooms on some
    seeds and ignores the noise there, and the count of runs that give the paper's pictures."""
    report = " ".join((ROOT / "docs" / "results.md").read_text().split())
    runs = _per_seed_runs("figure5_beta2")
    of = partial(_runs_of, runs)
    expert = [run["balance"] for run in of("expert_n8_beta2")]
    assert f"No seed collapses (balance {min(expert):.2f} to {max(expert):.2f})" in report
    noisy = of("noisy_n16_beta2")
    refine = [run for run in noisy if run["room_purity"] == 1.0]
    invariance = [100 * run["noise_invariance"] for run in refine]
    seeds = lambda kept: _listed(int(run["seed"]) for run in kept)  # noqa: E731
    assert (f"Seeds {seeds(refine)} refine the rooms (purity 1.00) and give {min(invariance):.0f} to "
            f"{max(invariance):.0f}% of the cells the same abstract state") in report
    rest = [run for run in noisy if run not in refine]
    balances = _listed(format(run["balance"], ".2f") for run in rest)
    assert f"Seeds {seeds(rest)} still collapse, fully or in part (balance {balances})" in report
    rooms = sum(run["adjusted_rand_index"] > 0.999 for run in of("uniform_n4_beta2"))
    paper_like = rooms + len(of("expert_n8_beta2")) + len(of("options_n16_beta2")) + len(refine)
    assert f"So Figure 5 reproduces with beta 2 on {paper_like} of its {len(runs)} runs" in report


def test_centred_pixel_sentences_match_the_committed_per_seed_runs():
    """Section 6's statements on DSAA with the mean image subtracted, against the runs without it."""
    report = " ".join((ROOT / "docs" / "results.md").read_text().split())
    runs = _per_seed_runs("pixels_centred")
    of = partial(_runs_of, runs)
    span = lambda values, digits=2: f"{min(values):.{digits}f} to {max(values):.{digits}f}"  # noqa: E731
    mass = of("pixels_fourrooms_n4_centred")
    assert all(run["balance"] >= COLLAPSED and run["adjusted_rand_index"] < 0.999 for run in mass)
    assert (f"the point mass collapses on none of its {len(mass)} seeds (balance "
            f"{span([run['balance'] for run in mass])}), but finds the rooms on none either (ARI "
            f"{span([run['adjusted_rand_index'] for run in mass])}, purity "
            f"{span([run['room_purity'] for run in mass])})") in report
    grid = of("pixels_grid_n4_centred")
    found, n = _kept_seeds("pixels_grid", "pixels_grid_n4", lambda run: run["adjusted_rand_index"] > 0.999)
    assert (f"finds them on {sum(run['adjusted_rand_index'] > 0.999 for run in grid)} of {len(grid)} seeds (ARI "
            f"{span([run['adjusted_rand_index'] for run in grid])}), against {len(found)} of {n} uncentred") in report
    arm = of("pixels_arm2d_n16_centred")
    collapsed = [int(run["seed"]) for run in arm if run["balance"] < COLLAPSED]
    assert (f"the arm still collapses on {len(collapsed)} of {len(arm)} seeds ({_listed(collapsed)}; balance under "
            f"{COLLAPSED})") in report
    with open(ROOT / "docs" / "results" / "probe_pixels" / "fourrooms.csv") as handle:
        probe = [{k: float(v) for k, v in row.items() if k != "task"} for row in csv.DictReader(handle)]
    blind = sum(row["probe_ari"] < 0.005 for row in probe)
    (summary,) = [line for line in (ROOT / "docs" / "results.md").read_text().splitlines()
                  if line.startswith("| 6a | Appendix A.5: abstractions from pixels | ")]
    assert (f"cannot tell the point mass's rooms apart (ARI 0 on {blind} of {len(probe)} seeds), and with the "
            f"mean image subtracted it can (ARI 1)") in summary and all(row["centred_ari"] == 1 for row in probe)
    assert (f"collapses on none of the point mass's {len(mass)} seeds but finds no rooms, and still collapses on "
            f"the arm on {len(collapsed)} of {len(arm)}") in summary


def test_ablation_sentences_match_the_committed_per_seed_runs():
    """Section 4's per-seed statements: per-sample entropy's collapses, the D-VAE's one inexact seed,
    softmax beta 100's vanishing SR error, and beta 2's refinements at N = 8 and 16."""
    report = " ".join((ROOT / "docs" / "results.md").read_text().split())
    runs = _per_seed_runs("ablations")
    of = partial(_runs_of, runs)
    one_state = sum(run["balance"] == 0 for run in of("per_sample_entropy"))
    assert f"{one_state} of {len(of('per_sample_entropy'))} seeds end with one abstract state" in report
    inexact = [run for run in of("reconstruction") if run["adjusted_rand_index"] < 0.999]
    assert len(inexact) == 1
    assert (f"(exactly on {len(of('reconstruction')) - 1} of {len(of('reconstruction'))} seeds; seed "
            f"{inexact[0]['seed']:.0f} misses by ARI {inexact[0]['adjusted_rand_index']:.2f})") in report
    assert all(round(run["final_sr_loss"], 2) == 0 for run in of("softmax_beta100"))  # "falls to 0.00"
    assert "the SR error falls to 0.00" in report
    weight = _per_seed_runs("entropy_weight")
    refined = _runs_of(weight, "uniform_n8_beta2") + _runs_of(weight, "uniform_n16_beta2")
    assert all(run["room_purity"] == 1 and run["empty_states"] == 0 for run in refined)
    balances = [run["balance"] for run in refined]
    assert (f"N=8 and N=16 use every abstract state (balance {min(balances):.2f} to {max(balances):.2f} on every "
            f"seed) and refine the rooms on every seed") in report
    errors = [run["final_sr_loss"] for run in _runs_of(weight, "uniform_n8_beta2")]
    assert f"these refinements' SR error ({min(errors):.1f} to {max(errors):.1f} at N=8)" in report


def test_arm_entropy_weight_sentences_match_the_committed_per_seed_runs():
    """Section 4's statements on the arms with beta 25 and 2: the collapsed runs' edges, beta 2's per-seed
    data balance and edges, the SR errors, and the wall time per run."""
    report = " ".join((ROOT / "docs" / "results.md").read_text().split())
    runs = _per_seed_runs("arms_entropy_weight")
    of = partial(_runs_of, runs)
    assert all(len(of(c)) == 5 for c in ("arm2d_n8", "arm2d_n8_beta2", "arm10_n8", "arm10_n8_beta2"))
    edges = [int(run["edges"]) for run in of("arm2d_n8") + of("arm10_n8")]
    assert f"the graph has {min(edges)} to {max(edges)} edges" in report
    arm2d, arm10 = of("arm2d_n8_beta2"), of("arm10_n8_beta2")
    assert min(run["dataset_balance"] for run in arm2d + arm10) > COLLAPSED  # "no seed collapses"
    span = lambda group, key, digits=2: (f"{min(run[key] for run in group):.{digits}f} to "  # noqa: E731
                                         f"{max(run[key] for run in group):.{digits}f}")
    assert (f"With beta 2, no seed collapses: the data balance is {span(arm2d, 'dataset_balance')} on Arm2D, with "
            f"{span(arm2d, 'edges', 0)} graph edges, and {span(arm10, 'dataset_balance')} on the 10-joint "
            "arm") in report
    collapsed_error = np.mean([run["final_sr_loss"] for run in of("arm2d_n8")])
    assert (f"the collapsed solution keeps the lower SR error (about {collapsed_error:.2f}, against "
            f"{span(arm2d, 'final_sr_loss', 1)} with beta 2 on Arm2D)") in report
    assert f"{span(runs, 'wall_seconds', 0)} s a run" in report


# section 6's probe table: (row label, the docs/probe_pixels.py field, digits)
PROBE_TABLE = (
    ("fresh phi: cosine similarity of two cells' features", "init_feature_similarity", 3),
    ("fresh phi: std of its logits across cells", "init_logit_std", 3),
    ("phi trained on the room labels: accuracy on its data", "probe_accuracy", 2),
    ("phi trained on the room labels: ARI against the rooms", "probe_ari", 2),
    ("minus the mean image, fresh phi: cosine similarity", "centred_feature_similarity", 3),
    ("minus the mean image, trained on the room labels: accuracy", "centred_accuracy", 2),
    ("minus the mean image, trained on the room labels: ARI", "centred_ari", 2),
    ("DSAA's loss (beta 2), the true rooms: SR error", "rooms_sr_error", 2),
    ("DSAA's loss (beta 2), the true rooms: loss", "rooms_loss", 2),
    ("DSAA's loss (beta 2), constant (Gumbel noise): SR error", "constant_sr_error", 2),
    ("DSAA's loss (beta 2), constant (Gumbel noise): loss", "constant_loss", 2),
)


def _probe_cell(task: str, field: str, digits: int) -> str:
    """'mean ± std' over the seeds of docs/results/probe_pixels/TASK.csv, as the sweeps' tables print it."""
    with open(ROOT / "docs" / "results" / "probe_pixels" / f"{task}.csv") as handle:
        values = np.array([float(row[field]) for row in csv.DictReader(handle)])
    return f"{round(values.mean(), digits) + 0.0:.{digits}f} ± {values.std():.{digits}f}"


def test_probe_table_in_the_report_matches_the_committed_probe():
    """Section 6's probe table: every cell is the mean ± std of the committed probe's seeds, grid then renders;
    and the runs have the settings the report says (seeds 0-4; 200k grid steps and 50k renders; 2k x 256)."""
    report = (ROOT / "docs" / "results.md").read_text()
    for label, field, digits in PROBE_TABLE:
        cells = [_probe_cell(task, field, digits) for task in ("fourrooms_grid", "fourrooms")]
        row = f"| {label} | {cells[0]} | {cells[1]} |"
        assert row in report, row
    runs = {}
    for task, steps in (("fourrooms_grid", 200_000), ("fourrooms", 50_000)):
        with open(ROOT / "docs" / "results" / "probe_pixels" / f"{task}.csv") as handle:
            runs[task] = [{k: float(v) for k, v in row.items() if k != "task"} for row in csv.DictReader(handle)]
        assert [row["seed"] for row in runs[task]] == list(range(5)), task
        assert {(r["steps"], r["updates"], r["batch_size"], r["beta"]) for r in runs[task]} == {(steps, 2000, 256, 2)}
    text = " ".join(report.split())
    renders = runs["fourrooms"]
    blind = [row for row in renders if row["probe_ari"] < 0.005]
    accuracy = [row["probe_accuracy"] for row in renders]
    assert (f"puts every cell in one room (ARI 0.00 on {len(blind)} of {len(renders)} seeds) and gets "
            f"{min(accuracy):.2f} to {max(accuracy):.2f} of its own training samples right") in text
    assert all(row["probe_balance"] == 0 for row in blind)  # "every cell in one room"
    assert all(row["centred_ari"] == 1 for rows in runs.values() for row in rows)  # "exactly on every seed"
    assert all(row["constant_loss"] < row["rooms_loss"] for rows in runs.values() for row in rows)
    assert (f"(-{-np.mean([r['constant_loss'] for r in renders]):.2f} against "
            f"-{-np.mean([r['rooms_loss'] for r in renders]):.2f})") in text


# the exported columns of an abstraction sweep's table (eval.abstraction_sweep.write_tables)
SWEEP_COLUMNS = ("config", "seeds", "ari", "recovered", "purity", "balance", "data_balance", "noise", "edges",
                 "seconds")


@pytest.mark.parametrize("group, section, columns", [
    ("entropy_weight", 4, ("ari", "recovered", "purity", "balance", "edges")),
    ("figure5_beta2", 2, ("ari", "recovered", "purity", "balance", "noise", "edges")),
    ("arms_entropy_weight", 4, ("balance", "data_balance", "edges")),
    *[(group, 6, ("seeds", "ari", "recovered", "purity", "balance", "edges", "seconds"))
      for group in ("pixels_grid", "pixels_grid_paper", "pixels_mujoco", "pixels_mujoco_paper", "pixels_arm2d_paper",
                    "pixels_centred")],
])
def test_sweep_tables_in_the_report_match_the_committed_exports(group, section, columns):
    """The report section's rows for a sweep group end with the sweep's exported cells, one per configuration."""
    report = next(part for part in (ROOT / "docs" / "results.md").read_text().split("\n## ")
                  if part.startswith(f"{section}. "))
    exported = (ROOT / "docs" / "results" / group / f"{group}.md").read_text().splitlines()[2:]
    assert len(exported) == len(abstraction_sweep.GROUPS[group])
    for line in exported:
        cells = dict(zip(SWEEP_COLUMNS, (c.strip() for c in line.strip("|").split("|"))))
        row = next((row for row in report.splitlines() if row.startswith(f"| {cells['config']} |")), None)
        assert row, f"no report row for {cells['config']} of {group}"
        assert row.endswith("| " + " | ".join(cells[c] for c in columns) + " |"), (row, line)


COLLAPSED = 0.15  # section 5 calls an iteration's abstraction nearly collapsed below this data balance


def _seeds_rewarded(runs: dict, seeds) -> int:
    """How many of the runs of SEEDS (_dsaa_by_seed) got the ball below the line at least once."""
    return sum(bool(runs[s]["rewarded"]) for s in seeds)


def _rewarded_episodes(runs: dict, seeds) -> int:
    """How many episodes of the runs of SEEDS (_dsaa_by_seed) got the ball below the line."""
    return sum(len(runs[s]["rewarded"]) for s in seeds)


def _dsaa_by_seed(step: str) -> dict[int, dict]:
    """Per DSAA seed of a committed step: the data balance and graph edges of each exploration iteration, the
    rewarded episodes as 'episode (return)', the return averaged over the online episodes, and the options run
    online and how many of them reached their target abstract state."""
    seeds: dict[int, dict] = {}
    for row in _committed_iterations(step):
        if row["method"] == "dsaa":
            seed = seeds.setdefault(int(row["seed"]), {"balance": [], "edges": [], "rewarded": [], "returns": [],
                                                       "options": 0, "reached": 0})
            seed["balance"].append(float(row["balance"]))
            seed["edges"].append(int(row["edges"]))
    for row in _committed_episodes(step):
        if row["method"] == "dsaa":
            seed = seeds[int(row["seed"])]
            seed["returns"].append(float(row["episode_return"]))
            seed["options"] += int(row["options_run"])
            seed["reached"] += int(row["option_successes"])
            if row["success"] == "True":
                seed["rewarded"].append(_rewarded_cell(row))
    return seeds


def test_arm2d_beta2_table_and_sentence_match_the_committed_runs():
    """Section 5's beta-2 table (per seed, both betas) and its totals are read off the committed CSVs."""
    report = (ROOT / "docs" / "results.md").read_text()
    low, high = _dsaa_by_seed("arm2d_hard_beta2"), _dsaa_by_seed("arm2d_hard")
    seeds = sorted(low)
    assert seeds == list(range(len(seeds))) and all(len(low[s]["balance"]) == 10 for s in seeds)
    for seed in seeds:
        cells = [_balance_cell(runs[seed]) for runs in (high, low)]
        cells += [_rewarded_episodes_cell(runs[seed]["rewarded"]) for runs in (high, low)]
        assert f"| {seed} | " + " | ".join(cells) + " |" in report, f"seed {seed}"

    def totals(runs):
        balance = [b for s in seeds for b in runs[s]["balance"]]
        return (sum(b < COLLAPSED for b in balance), len(balance), _seeds_rewarded(runs, seeds),
                _rewarded_episodes(runs, seeds))

    p_better = _p_better_than_soft_q(seeds, low, high, soft_q_steps=("arm2d_hard",))
    text = " ".join(report.split())
    low_collapsed, n, low_seeds, low_episodes = totals(low)
    high_collapsed, _, high_seeds, high_episodes = totals(high)
    assert (f"nearly collapsed (data balance below {COLLAPSED}) in {low_collapsed} of the {n} iterations with beta 2, "
            f"against {high_collapsed} with beta 25") in text
    assert (f"beta 2 reached the reward on {low_seeds} of the {len(seeds)} seeds ({low_episodes} episodes), beta 25 "
            f"on {high_seeds} ({high_episodes} episodes)") in text
    assert f"P(DSAA better than soft Q) on these seeds is {p_better[0]} with beta 2 and {p_better[1]}" in text
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert (f"on seeds 0-{seeds[-1]} DSAA's abstraction nearly collapsed in {low_collapsed} of {n} exploration "
            f"iterations instead of {high_collapsed}, and DSAA reached the reward on {low_seeds} of the "
            f"{len(seeds)} seeds instead of {high_seeds}") in readme


def _reached_cell(seed: dict) -> str:
    """The options of a seed's online episodes that reached their target, as section 5 shows them."""
    if not seed["options"]:
        return "none run"
    return f"{seed['reached']:,} of {seed['options']:,} ({seed['reached'] / seed['options']:.2f})"


def test_arm2d_option_table_and_sentence_match_the_committed_runs():
    """Section 5's table of options that reached their target (per seed, both betas) and the totals over
    the seeds whose final abstraction had structure are read off the committed per_episode.csv files."""
    report = (ROOT / "docs" / "results.md").read_text()
    low, high = _dsaa_by_seed("arm2d_hard_beta2"), _dsaa_by_seed("arm2d_hard")
    seeds = sorted(low)
    for seed in seeds:
        cells = [cell for runs in (high, low) for cell in (f"{runs[seed]['balance'][-1]:.2f}",
                                                           _reached_cell(runs[seed]))]
        assert f"| {seed} | " + " | ".join(cells) + " |" in report, f"seed {seed}"
    text = " ".join(report.split())
    for beta, runs in (("2", low), ("25", high)):
        structured = [s for s in seeds if runs[s]["balance"][-1] >= COLLAPSED]
        options, reached = (sum(runs[s][key] for s in structured) for key in ("options", "reached"))
        sentence = (f"with beta {beta}, on seed{'s' * (len(structured) > 1)} {_listed(structured)}, {reached:,} of "
                    f"the {options:,} options run online reached their target ({reached / options:.2f})")
        assert sentence in text, sentence
        if beta == "2":  # the README rounds it to a percentage
            readme = " ".join((ROOT / "README.md").read_text().split())
            assert f"{round(100 * reached / options)}% of its options reached their target abstract state" in readme


def _committed_check(name: str) -> tuple[list[list[str]], list[str]]:
    """docs/results/check_iterations/NAME.md: its per-iteration rows (as cells) and the final abstraction's
    table (as lines)."""
    text = (ROOT / "docs" / "results" / "check_iterations" / f"{name}.md").read_text()
    iterations, final = text.split("trained on:")
    rows = [[c.strip() for c in line.strip("|").split("|")] for line in iterations.splitlines()
            if re.match(r"^\| \d+ \|", line)]
    assert "every iteration as committed" in iterations and len(rows) == 10, name
    return rows, [line for line in final.strip().splitlines() if line.startswith("|")]


@pytest.mark.parametrize("name, step, seed", [("arm2d_hard_beta2_seed0", "arm2d_hard_beta2", 0),
                                              ("arm2d_hard_seed7", "arm2d_hard", 7),
                                              ("arm2d_hard_seed9", "arm2d_hard", 9)])
def test_committed_checks_are_reruns_of_the_committed_iterations(name, step, seed):
    """Each committed check_iterations output shows the committed seed's balance and edges, iteration by
    iteration (so its counts are about that run), and the report links it with its command."""
    rows, _ = _committed_check(name)
    committed = [r for r in _committed_iterations(step) if r["method"] == "dsaa" and int(r["seed"]) == seed]
    assert [(float(r[1]), int(r[3])) for r in rows] == [(round(float(c["balance"]), 6), int(c["edges"]))
                                                        for c in committed]
    command = (ROOT / "docs" / "results" / "check_iterations" / f"{name}.md").read_text().split("`")[1]
    assert command in (ROOT / "docs" / "results.md").read_text()


def test_section5_reward_sentences_match_the_committed_checks():
    """Section 5's counts of samples with the ball below the line, and beta 2 seed 0's table of where the
    final abstraction puts them, are the committed check outputs."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())

    def below(rows):  # iteration -> samples with the ball below the line, where there were any
        return {int(r[0]): r[6] for r in rows if r[6] != "0"}

    rows, final = _committed_check("arm2d_hard_beta2_seed0")
    assert "\n".join(final) in report
    counts = below(rows)
    assert f"{_listed(counts.values())} of the 100k samples of iterations {_listed(counts)} had it there" in text
    state = next(line for line in final[2:] if line.split("|")[3].strip() != "0").split("|")
    samples, in_reward = (int(state[i].replace(",", "")) for i in (2, 3))
    assert in_reward == int(counts[9].replace(",", ""))  # every such sample of the final data is in one state
    assert (f"all {in_reward:,} in abstract state {state[1].strip()}, with {samples - in_reward:,} other samples"
            in text)
    assert f"the reward's poses are {round(100 * in_reward / samples)}% of the largest abstract state" in text
    assert samples == max(int(line.split("|")[2].replace(",", "")) for line in final[2:])
    zero_batches = sum(int(r[5]) for r in rows)
    assert f"seed 0 counted {zero_batches:,} of its 200,000 training batches" in text
    rows, _ = _committed_check("arm2d_hard_seed7")
    counts = below(rows)
    assert 9 not in counts and f"iterations {_listed(counts)} had {_listed(counts.values())}" in text
    rows, _ = _committed_check("arm2d_hard_seed9")
    counts = below(rows)
    assert 9 not in counts and f"iterations {_listed(counts)} had {_listed(counts.values())})" in text
    for name in ("arm2d_hard_seed7", "arm2d_hard_seed9"):  # section 4: the beta-25 reruns had no such batch
        assert all(r[5] == "0" for r in _committed_check(name)[0]), name
    commands = (ROOT / "docs" / "reproduce.sh").read_text()
    for path in (ROOT / "docs" / "results" / "check_iterations").glob("*.md"):
        args = path.read_text().split("`")[1].removeprefix("python docs/check_iterations.py ")
        assert f"check_one {path.stem} {args}\n" in commands, path.name  # reproduce.sh regenerates it


ARM10_BETA2 = ("arm10_easy_beta2", "arm10_easy_beta2_seeds3_4")  # seeds 0-2, then 3-4 (--first-seed 3)
ARM10_BETA25 = ("arm10_easy", "arm10_easy_seed1", "arm10_easy_seeds2_4")  # DSAA seed 0 (and soft Q's), 1, 2-4
ARM10_BETA25_POOL = ("arm10_easy:dsaa", "arm10_easy_seed1", "arm10_easy_seeds2_4", "arm10_easy_beta2:soft_q",
                     "arm10_easy_beta2_seeds3_4:soft_q")  # docs/results/arm10_easy_seeds0_4, as reproduce.sh pools it


def _pooled_dsaa_by_seed(steps) -> dict[int, dict]:
    seeds = {}
    for step in steps:
        more = _dsaa_by_seed(step)
        assert not set(more) & set(seeds), step  # each seed in one step
        seeds.update(more)
    return seeds


def test_arm10_beta2_table_and_sentences_match_the_committed_runs():
    """Section 6's arm10_easy table (per seed: DSAA's data balance with beta 25 and 2, the rewarded episodes
    of soft Q and of both DSAAs, beta 2's options) and its sentences are read off the committed CSVs; soft Q's
    seed 0, run again in this step, gave the episodes of the arm10_easy step."""
    report = (ROOT / "docs" / "results.md").read_text()
    low, high = _pooled_dsaa_by_seed(ARM10_BETA2), _pooled_dsaa_by_seed(ARM10_BETA25)
    soft_q = _rewarded_by_seed([row for step in ARM10_BETA2 for row in _committed_episodes(step)], "soft_q")
    seeds = sorted(low)
    assert seeds == sorted(soft_q) == list(range(len(seeds))) and all(len(low[s]["balance"]) == 10 for s in seeds)
    assert sorted(high) == seeds
    for seed in seeds:
        beta25 = [_balance_cell(high[seed]), _rewarded_episodes_cell(high[seed]["rewarded"])]
        cells = [beta25[0], _balance_cell(low[seed]), _rewarded_episodes_cell(soft_q[seed]), beta25[1],
                 _rewarded_episodes_cell(low[seed]["rewarded"]), _reached_cell(low[seed])]
        assert f"| {seed} | " + " | ".join(cells) + " |" in report, f"seed {seed}"
    text = " ".join(report.split())
    balances = [b for s in seeds for b in low[s]["balance"]]
    assert (f"nearly collapsed (data balance below {COLLAPSED}) in {sum(b < COLLAPSED for b in balances)} of its "
            f"{len(balances)} iterations") in text
    high_balances = [b for s in sorted(high) for b in high[s]["balance"]]
    collapsed_high = sum(b < COLLAPSED for b in high_balances)
    assert f"where beta 25 was in {collapsed_high} of {len(high_balances)}." in text
    assert f"{collapsed_high} of DSAA's {len(high_balances)} iterations on the 10-joint arm ({len(high)} seeds)" in text
    options, reached = (sum(low[s][key] for s in seeds) for key in ("options", "reached"))
    rewarded = [s for s in seeds if low[s]["rewarded"]]
    episodes = _rewarded_episodes(low, seeds)
    soft_q_rewarded = [s for s in seeds if soft_q[s]]
    soft_q_episodes = sum(len(soft_q[s]) for s in seeds)
    assert (f"DSAA reached the reward on {len(rewarded)} of {len(seeds)} seeds ({episodes} of {20 * len(seeds)} "
            f"episodes), soft Q on {len(soft_q_rewarded)} (seed {_listed(soft_q_rewarded)}: {soft_q_episodes} of "
            f"{20 * len(seeds)})") in text
    high_rewarded = [s for s in seeds if high[s]["rewarded"]]
    assert (f"beta 25 on {len(high_rewarded)} (seed{'s' * (len(high_rewarded) > 1)} {_listed(high_rewarded)}: "
            f"{sum(len(high[s]['rewarded']) for s in seeds)} of {20 * len(seeds)}, with random actions") in text
    share = f"{reached / options:.2f}"
    assert f"{reached:,} of the {options:,} options it ran online reached their target ({share})" in text
    p_better = [_committed_improvements(step)["soft_q"] for step in (*ARM10_BETA2, "arm10_easy_beta2_seeds0_4")]
    assert (f"P(DSAA better than soft Q) = {p_better[0]} (seeds 0-2), {p_better[1]} (seeds 3-4) and {p_better[2]} "
            "(seeds 0-4)") in text
    seed1 = high[1]["balance"]
    assert (f"nearly collapsed in {sum(b < COLLAPSED for b in seed1)} of the 10 iterations (data balance "
            f"{min(seed1[:-1]):.2f} to {max(seed1[:-1]):.2f}; the final iteration's {seed1[-1]:.2f}") in text
    assert len(rewarded) == len(seeds)  # the README's "all"
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert (f"DSAA with beta 2 reached the reward on all {len(rewarded)} seeds and soft Q on {len(soft_q_rewarded)}, "
            f"again without keeping it (P(DSAA better) = {p_better[2]};") in readme
    final_returns = [float(r["episode_return"]) for step in ARM10_BETA2 for r in _committed_episodes(step)
                     if r["episode"] == "20"]  # "every final return of either method is 0"
    assert len(final_returns) == 2 * len(seeds) and not any(final_returns)
    rows = {m: committed_rows("arm10_easy_beta2_seeds0_4", "mean_return")[m] for m in ("dsaa", "soft_q")}
    assert f"mean return per episode, IQM {iqm_with_ci(rows['dsaa'])} against {iqm_with_ci(rows['soft_q'])}" in text
    columns = ("episode", "env_steps", "episode_return", "success")
    again, before = ([tuple(r[c] for c in columns) for r in _committed_episodes(step)
                      if r["method"] == "soft_q" and r["seed"] == "0"] for step in ("arm10_easy_beta2", "arm10_easy"))
    assert again == before and len(before) == 20


def test_arm10_beta25_sentences_match_the_committed_runs():
    """Section 6's paragraph on DSAA with beta 25, seeds 0-4: the collapsed iterations, the empty final
    graphs, the two rewarded episodes that ran no option, and the pool's IQMs and P(DSAA better)."""
    text = " ".join((ROOT / "docs" / "results.md").read_text().split())
    high = _pooled_dsaa_by_seed(ARM10_BETA25)
    seeds = sorted(high)
    assert seeds == list(range(5))
    balances = [b for s in seeds for b in high[s]["balance"]]
    assert (f"nearly collapsed in {sum(b < COLLAPSED for b in balances)} of the {len(balances)} iterations of "
            f"seeds 0 to 4") in text
    empty = [s for s in seeds if high[s]["edges"][-1] == 0]
    assert f"the final graph had no edges on seeds {_listed(empty)}" in text
    rewarded = [s for s in seeds if high[s]["rewarded"]]
    assert all(len(high[s]["rewarded"]) == 1 and high[s]["options"] == 0 and s in empty for s in rewarded)
    cells = [_rewarded_in_words(high[s]["rewarded"][0]) for s in rewarded]
    assert (f"Yet seeds {_listed(rewarded)} got the ball below the line, once each (episode {cells[0]}; episode "
            f"{cells[1]}). Those episodes ran no option") in text
    rows = committed_rows("arm10_easy_seeds0_4", "mean_return")
    p_better = _committed_improvements("arm10_easy_seeds0_4")["soft_q"]
    assert (f"DSAA with beta 25 has IQM {iqm_with_ci(rows['dsaa'])} against soft Q's {iqm_with_ci(rows['soft_q'])}, "
            f"and P(DSAA better than soft Q) = {p_better}") in text
    assert f"did no better than soft Q (P = {p_better})" in text
    episodes = _rewarded_episodes(high, seeds)
    assert (f"DSAA with beta 25 on {len(rewarded)} ({episodes} of {20 * len(seeds)}, by the random actions of its "
            f"self-loop: its graph is empty; P(DSAA better) = {p_better})") in text  # the summary's row 6c
    assert f"did no better than soft Q (P = {p_better};" in " ".join((ROOT / "README.md").read_text().split())


# the check on seeds 5-7: soft Q and DSAA with beta 2 in one step, random in another
ARM10_BETA2_SEEDS5_7, ARM10_RANDOM_SEEDS5_7 = "arm10_easy_beta2_seeds5_7", "arm10_easy_random_seeds5_7"
ARM10_BETA2_SEEDS0_7 = (*ARM10_BETA2, ARM10_BETA2_SEEDS5_7)  # DSAA with beta 2 and soft Q, seeds 0-7
ARM10_BETA2_SEEDS0_7_POOL = (*ARM10_BETA2_SEEDS0_7, "arm10_easy_random", ARM10_RANDOM_SEEDS5_7)
# and on seeds 8-9, the last two of the paper's ten
ARM10_BETA2_SEEDS8_9, ARM10_RANDOM_SEEDS8_9 = "arm10_easy_beta2_seeds8_9", "arm10_easy_random_seeds8_9"
ARM10_BETA2_SEEDS0_9_POOL = (*ARM10_BETA2, ARM10_BETA2_SEEDS5_7, ARM10_BETA2_SEEDS8_9, "arm10_easy_random",
                             ARM10_RANDOM_SEEDS5_7, ARM10_RANDOM_SEEDS8_9)


def _arm10_check_table(step: str, random_step: str, seeds: list[int], report: str) -> tuple[dict, dict, dict]:
    """A check on new arm10_easy seeds (soft Q and DSAA with beta 2 in `step`, random in `random_step`): asserts
    that both ran exactly `seeds` and that the report's per-seed table row of each seed is read off them. Returns
    DSAA's seeds (_dsaa_by_seed), soft Q's rewarded episodes per seed and random's (rewarded seeds only)."""
    low = _dsaa_by_seed(step)
    assert sorted(low) == seeds and all(len(low[s]["balance"]) == 10 for s in seeds)
    soft_q = _rewarded_by_seed(_committed_episodes(step), "soft_q")
    assert sorted(soft_q) == seeds
    random, n = _random_rewarded(random_step)
    assert n == len(seeds) and set(random) <= set(seeds)
    for seed in seeds:
        cells = [_balance_cell(low[seed]), _rewarded_episodes_cell(soft_q[seed]),
                 _rewarded_episodes_cell(random.get(seed, [])), _rewarded_episodes_cell(low[seed]["rewarded"]),
                 _reached_cell(low[seed])]
        assert f"| {seed} | " + " | ".join(cells) + " |" in report, f"seed {seed}"
    return low, soft_q, random


def _options_run_and_reached(rows: list[dict[str, str]]) -> tuple[int, int]:
    """(options run, options that reached their target abstract state) over these committed episodes."""
    return sum(int(r["options_run"]) for r in rows), sum(int(r["option_successes"]) for r in rows)


def _rewarded_seeds_and_episodes(runs: dict[int, list[str]]) -> tuple[int, int]:
    """(seeds rewarded, episodes rewarded) of rewarded episodes per seed."""
    return sum(bool(cells) for cells in runs.values()), sum(len(cells) for cells in runs.values())


def _pooled_arm(text: str, pool: str, n_seeds: int, over: str,
                beta: int = 2) -> tuple[dict[str, int], dict[str, str]]:
    """Asserts the report's sentence on a committed pool of an arm task's seeds (arm10_easy's or arm2d_easy's:
    DSAA with this beta, soft Q, random): seeds rewarded, IQM [CI] of the mean return and P(DSAA better).
    Returns the seeds rewarded and P by method."""
    rows = committed_rows(pool, "mean_return")
    assert all(int(rows[m]["n"]) == n_seeds for m in ("dsaa", "soft_q", "random"))
    solved = {m: int(rows[m]["n"]) - int(rows[m]["unsolved"]) for m in ("dsaa", "soft_q", "random")}
    p_better = _committed_improvements(pool)

    def printed(method):
        return printed_iqm_with_ci(pool, method, "mean_return")

    pooled = (f"{over}, DSAA with beta {beta} reached the reward on {solved['dsaa']} of {n_seeds} seeds, soft Q on "
              f"{solved['soft_q']} and random actions on {solved['random']}; the IQM of the mean return per "
              f"episode is {printed('dsaa')} against {printed('soft_q')} (soft Q) and "
              f"{printed('random')} (random), and P(DSAA better) = {p_better['soft_q']} against soft Q "
              f"and {p_better['random']} against random")
    assert pooled in text, pooled
    return solved, p_better


def test_arm10_beta2_check_on_seeds_5_to_7_matches_the_committed_runs():
    """Section 6's check of the 5-seed beta-2 result on seeds 5-7 (DSAA with beta 2, soft Q and random): its
    per-seed table, its sentences on those seeds and on the pool of seeds 0-7, the summary's row 6c and the
    README's sentence are read off the committed CSVs."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    seeds = [5, 6, 7]
    low, soft_q, random = _arm10_check_table(ARM10_BETA2_SEEDS5_7, ARM10_RANDOM_SEEDS5_7, seeds, report)
    counted = _rewarded_seeds_and_episodes
    dsaa_new = counted({s: low[s]["rewarded"] for s in seeds})
    assert (f"On seeds 5 to 7, DSAA with beta 2 reached the reward on {dsaa_new[0]} of 3 ({dsaa_new[1]} of 60 "
            f"episodes), soft Q on {counted(soft_q)[0]} ({counted(soft_q)[1]} of 60) and random actions on "
            f"{counted(random)[0]} ({counted(random)[1]} of 60)") in text
    balances = [b for s in seeds for b in low[s]["balance"]]
    assert f"nearly collapsed in {sum(b < COLLAPSED for b in balances)} of these seeds' 30 iterations" in text
    options, reached = (sum(low[s][key] for s in seeds) for key in ("options", "reached"))
    share = f"{reached / options:.2f}"
    assert f"{reached:,} of the {options:,} options it ran online reached their target ({share})" in text

    _pooled_arm(text, "arm10_easy_beta2_seeds0_7_and_random", 8, "Over seeds 0 to 7")

    # the two ways seeds 5-7 differ: one run ends rewarded, the first on this arm; one final abstraction collapsed
    finals = {(step, r["method"], int(r["seed"])): float(r["episode_return"])
              for step in (*ARM10_BETA25, *ARM10_BETA2_SEEDS0_9_POOL)
              for r in _committed_episodes(step) if r["episode"] == "20"}
    ended_rewarded = [key for key, value in finals.items() if value > 0]
    assert ended_rewarded == [(ARM10_BETA2_SEEDS5_7, "dsaa", 6)]
    assert (f"Seed 6's last episode got the ball below the line (return {int(finals[ended_rewarded[0]]):,}), the "
            "first final return above 0 of any method on this arm") in text
    assert "Only one of these runs (seed 6) ended on a rewarded episode" in text  # the discussion
    seed7 = low[7]
    assert seed7["balance"][-1] < COLLAPSED and seed7["reached"] < seed7["options"] / 2
    assert (f"seed 7's final abstraction was nearly collapsed (data balance {seed7['balance'][-1]:.2f}, after "
            f"{np.mean(seed7['balance']):.2f} on average): fewer than half of its options reached their target, yet "
            f"it earned {len(seed7['rewarded'])} rewarded episodes") in text
    seed7_rewarded = [r for r in _committed_episodes(ARM10_BETA2_SEEDS5_7)
                      if r["method"] == "dsaa" and r["seed"] == "7" and r["success"] == "True"]
    run, reached_there = _options_run_and_reached(seed7_rewarded)
    assert f"In those episodes {reached_there} of the {run} options run reached their target" in text


def test_arm10_beta2_on_seeds_8_and_9_and_the_ten_seed_pool_match_the_committed_runs():
    """Section 6's last two seeds (DSAA with beta 2, soft Q and random on seeds 8-9): their per-seed table and
    sentences, the pool of the paper's 10 seeds, the option counts of rewarded and other episodes, and what the
    summary's row 6c, its prose, the discussion and the README say of seeds 5-9, read off the committed CSVs."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    seeds = [8, 9]
    low, soft_q, random = _arm10_check_table(ARM10_BETA2_SEEDS8_9, ARM10_RANDOM_SEEDS8_9, seeds, report)
    counted = _rewarded_seeds_and_episodes
    dsaa = counted({s: low[s]["rewarded"] for s in seeds})
    soft_q_returns = [cell.split(" (")[1].rstrip(")") for cells in soft_q.values() for cell in cells]
    assert (f"On seeds 8 and 9, DSAA with beta 2 reached the reward on {dsaa[0]} of 2 ({dsaa[1]} of 40 episodes), "
            f"soft Q on {counted(soft_q)[0]} ({counted(soft_q)[1]} of 40, a return of {soft_q_returns[0]}) and random "
            f"actions on {counted(random)[0]} ({counted(random)[1]} of 40)") in text
    first_five = [cell.split(" ")[0] for cell in low[8]["rewarded"][:5]]
    assert first_five == ["1", "2", "3", "4", "5"]
    assert (f"Seed 8 got the ball below the line in each of its first 5 episodes, and {low[8]['reached']:,} of its "
            f"{low[8]['options']:,} options reached their target") in text
    finals = [float(r["episode_return"]) for step in (ARM10_BETA2_SEEDS8_9, ARM10_RANDOM_SEEDS8_9)
              for r in _committed_episodes(step) if r["episode"] == "20"]
    assert len(finals) == 6 and max(finals) == 0 and "No run ended on a rewarded episode." in text

    solved, p_better = _pooled_arm(text, "arm10_easy_beta2_seeds0_9_and_random", 10,
                                   "Over the paper's 10 seeds")

    # the options of DSAA's rewarded episodes against those of its other episodes, over the 10 seeds
    episodes = [r for step in ARM10_BETA2_SEEDS0_9_POOL for r in _committed_episodes(step) if r["method"] == "dsaa"]
    assert len(episodes) == 10 * 20

    def options(rows):  # (episodes, options run, options that reached their target, that share)
        run, reached = _options_run_and_reached(rows)
        return len(rows), run, reached, f"{reached / run:.2f}"

    rewarded = options([r for r in episodes if r["success"] == "True"])
    other = options([r for r in episodes if r["success"] != "True"])
    assert abs(rewarded[2] / rewarded[1] - other[2] / other[1]) < 0.05  # "as often"
    assert (f"the options of DSAA's {rewarded[0]} rewarded episodes reached their target as often as those of its "
            f"{other[0]} other episodes ({rewarded[2]:,} of {rewarded[1]:,}, {rewarded[3]}, against {other[2]:,} of "
            f"{other[1]:,}, {other[3]};") in text

    # seeds 5-9 in the summary's row 6c and prose, the discussion and the README
    checked = {}
    for step, random_step in ((ARM10_BETA2_SEEDS5_7, ARM10_RANDOM_SEEDS5_7), (ARM10_BETA2_SEEDS8_9,
                                                                            ARM10_RANDOM_SEEDS8_9)):
        checked.setdefault("dsaa", {}).update({s: v["rewarded"] for s, v in _dsaa_by_seed(step).items()})
        checked.setdefault("soft_q", {}).update(_rewarded_by_seed(_committed_episodes(step), "soft_q"))
        checked.setdefault("random", {}).update(_random_rewarded(random_step)[0])
    assert sorted(checked["dsaa"]) == sorted(checked["soft_q"]) == [5, 6, 7, 8, 9]
    n = {method: counted(runs)[0] for method, runs in checked.items()}
    summary = (f"on seeds 5 to 9, a check run after the 5-seed result was written, DSAA with beta 2 on {n['dsaa']} "
               f"of 5, soft Q on {n['soft_q']}, random on {n['random']}; over the paper's 10 seeds, P(DSAA with beta "
               f"2 better) = {p_better['soft_q']} against soft Q and {p_better['random']} against random")
    assert summary in text, summary  # the summary's row 6c
    assert (f"held it: over the paper's 10 seeds, DSAA with beta 2 on {solved['dsaa']} of 10, soft Q on "
            f"{solved['soft_q']}.") in text
    assert (f"so did seeds 5 to 9 (DSAA {n['dsaa']} of 5, soft Q {n['soft_q']}, random {n['random']}; over the "
            f"paper's 10 seeds P(DSAA better) = {p_better['soft_q']} against soft Q, {p_better['random']} against "
            "random)") in text  # the discussion
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert (f"On `arm10_easy` seeds 5 to 9, run afterwards as a check, DSAA with beta 2 reached the reward on "
            f"{n['dsaa']} of 5 (soft Q {n['soft_q']}, random {n['random']}; over the paper's 10 seeds P(DSAA better) "
            f"= {p_better['soft_q']} against soft Q, {p_better['random']} against random;") in readme


ARM10_BETA2_WALK = "arm10_easy_beta2_walk"  # seeds 0-9 of arm10_easy_beta2 with dsaa.walk.epsilon=1
ARM10_BETA2_SMDP = (*ARM10_BETA2, ARM10_BETA2_SEEDS5_7, ARM10_BETA2_SEEDS8_9)  # beta 2's own runs, seeds 0-9
ARM10_BETA2_WALK_PAIRED = "arm10_easy_beta2_walk_paired"  # both in one leaderboard, the walk as dsaa_walk_only
WALK_PAIRED_SOURCES = [*(f"docs/results/{step}:dsaa" for step in ARM10_BETA2_SMDP),
                       f"docs/results/{ARM10_BETA2_WALK}:dsaa=dsaa_walk_only"]


def _dsaa_rows(load, steps, seed: int) -> list[dict[str, str]]:
    """DSAA's committed rows (load: _committed_episodes or _committed_iterations) of one seed over these steps."""
    return [r for step in steps for r in load(step) if r["method"] == "dsaa" and int(r["seed"]) == seed]


def _smdp_choice_ablation(report: str, smdp_steps, walk_steps) -> dict:
    """The SMDP-choice ablation of DSAA (walk_steps: the same seeds rerun with dsaa.walk.epsilon=1) against its
    own runs in smdp_steps: checks that both runs of every seed share the pretraining and every episode up to
    the first reward, and that the report's per-seed table row is read off the committed CSVs; returns what
    the sentences quote: the seeds, the episodes after the first reward of both arms, the seeds on which the
    walk earned the higher mean return and those on which both earned the same, the rewarded episodes of each
    arm, how many runs of each ended on a rewarded episode, and the seeds whose first rewarded episode earned
    different returns (SMDP's, walk's), and the SMDP arm's pooled runs of every seed in smdp_steps."""
    smdp, walk = _pooled_dsaa_by_seed(smdp_steps), _pooled_dsaa_by_seed(walk_steps)
    seeds = sorted(walk)
    assert set(seeds) <= set(smdp)
    after, ended, walk_higher, level, first_differs = {"smdp": [], "walk": []}, {"smdp": 0, "walk": 0}, [], [], {}
    for seed in seeds:
        both = {name: _dsaa_rows(_committed_iterations, steps, seed)
                for name, steps in (("smdp", smdp_steps), ("walk", walk_steps))}
        assert both["smdp"] == both["walk"], f"seed {seed}"  # the same pretraining, row for row
        means = [f"{np.mean(runs[seed]['returns']):,.2f}" for runs in (smdp, walk)]
        cells = [_balance_cell(smdp[seed]), *(_rewarded_episodes_cell(runs[seed]["rewarded"]) for runs in (smdp, walk)),
                 *(_reached_cell(runs[seed]) for runs in (smdp, walk)), *means]
        assert f"| {seed} | " + " | ".join(cells) + " |" in report, f"seed {seed}"
        if np.mean(walk[seed]["returns"]) == np.mean(smdp[seed]["returns"]):
            level.append(seed)
        elif np.mean(walk[seed]["returns"]) > np.mean(smdp[seed]["returns"]):
            walk_higher.append(seed)
        both = {name: _dsaa_rows(_committed_episodes, steps, seed)
                for name, steps in (("smdp", smdp_steps), ("walk", walk_steps))}
        first = min(int(r["episode"]) for r in both["smdp"] if r["success"] == "True")
        assert first == min(int(r["episode"]) for r in both["walk"] if r["success"] == "True")
        before = [[(r["episode_return"], r["options_run"], r["option_successes"]) for r in rows[:first - 1]]
                  for rows in both.values()]
        assert before[0] == before[1]  # the same episodes before the first reward
        if both["smdp"][first - 1]["episode_return"] != both["walk"][first - 1]["episode_return"]:
            # the values change as soon as they see the reward, so the first rewarded episode may differ after it
            first_differs[seed] = [int(float(rows[first - 1]["episode_return"])) for rows in both.values()]
        for name, rows in both.items():
            after[name] += rows[first:]
            ended[name] += rows[-1]["success"] == "True"
    assert len(after["smdp"]) == len(after["walk"])
    return {"seeds": seeds, "after": after, "walk_higher": walk_higher, "level": level, "ended": ended,
            "first_differs": first_differs, "smdp_runs": smdp,
            "rewarded": {name: _rewarded_episodes(runs, seeds) for name, runs in (("smdp", smdp), ("walk", walk))}}


def _check_smdp_choice_sentences(text: str, ablation: dict) -> None:
    """The ablation's sentences after its table (what follows the first reward, which arm earned more on
    which seeds), read off the committed episodes."""
    def steered(rows):  # options run, options that reached their target, that share, rewarded episodes
        run, reached = _options_run_and_reached(rows)
        return run, reached, f"{reached / run:.2f}", sum(r["success"] == "True" for r in rows)

    seeds, after, walk_higher = ablation["seeds"], ablation["after"], ablation["walk_higher"]
    n_after = len(after["smdp"])
    values, alone = steered(after["smdp"]), steered(after["walk"])
    assert (f"in the {n_after} episodes that follow it on the {len(seeds)} seeds, DSAA with them ran {values[0]:,} "
            f"options, of which {values[1]:,} reached their target ({values[2]}), and with the walk alone "
            f"{alone[0]:,}, of which {alone[1]:,} ({alone[2]})") in text
    assert (f"the SMDP choice reached it in {values[3]} of those {n_after} episodes, the walk alone in "
            f"{alone[3]}") in text
    level = ablation["level"]
    values_higher = [seed for seed in seeds if seed not in walk_higher + level]
    parts = [_seeds_named(walk_higher) if walk_higher else "",  # the seeds of each outcome, where it has any
             f"the values did better on {_seeds_named(values_higher)}" if values_higher else "",
             f"both earned the same on {_seeds_named(level)}" if level else ""]
    assert (f"the walk alone earned the higher mean return on {len(walk_higher)} of the {len(seeds)} seeds "
            f"({'; '.join(part for part in parts if part)})") in text


def _check_paired_pool(tmp_path, text: str, pool: str, sources: list[str], ablation: dict) -> str:
    """The pool of both arms on the ablation's seeds, rebuilt from the committed exports, equals what was
    committed, and the report's sentences quote its IQMs and how many runs of each arm ended on a rewarded
    episode; returns P(SMDP choice better)."""
    from eval import leaderboard

    seeds = ablation["seeds"]
    assert leaderboard.main(["--exports", *(str(ROOT / source) for source in sources),
                             "--seeds", *map(str, seeds), "--out", str(tmp_path)]) == 0
    for name in ("leaderboard.md", "leaderboard.csv", "improvements.csv"):
        assert (tmp_path / name).read_text() == (ROOT / "docs" / "results" / pool / name).read_text(), name
    rows = committed_rows(pool, "mean_return")
    assert {method: int(row["n"]) for method, row in rows.items()} == {"dsaa": len(seeds), "dsaa_walk_only": len(seeds)}
    p_values = _committed_improvements(pool)["dsaa_walk_only"]
    assert (f"the IQM of the mean return per episode is {iqm_with_ci(rows['dsaa'])} with the SMDP values and "
            f"{iqm_with_ci(rows['dsaa_walk_only'])} with the walk alone, and P(SMDP choice better) = "
            f"{p_values}") in text
    ended = ablation["ended"]
    assert f"{ended['walk']} of the walk's runs ended on a rewarded episode, {ended['smdp']} with the values" in text
    return p_values


def test_arm10_smdp_choice_ablation_matches_the_committed_runs(tmp_path):
    """Section 6's ablation of DSAA's SMDP choice (the lazy walk alone, epsilon 1, against the same seeds of
    arm10_easy_beta2): the same pretraining and the same episodes up to the first reward, its table, what
    follows the first reward, the pool of both on the same seeds, the discussion's and the README's
    sentences, read off the committed CSVs."""
    from eval import leaderboard

    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    ablation = _smdp_choice_ablation(report, ARM10_BETA2_SMDP, [ARM10_BETA2_WALK])
    seeds = ablation["seeds"]
    assert seeds == list(range(10))
    _check_smdp_choice_sentences(text, ablation)
    assert list(ablation["first_differs"]) == [9]
    values, alone = ablation["first_differs"][9]
    assert f"on seed 9 it earned {values:,} with the values and {alone:,} without" in text

    # the pool of both on the same seeds: the command docs/reproduce.sh runs, and what it committed
    commands = _reproduce_commands()
    assert f'--seeds "${{SEEDS:-{len(seeds)}}}" --methods dsaa' in commands  # the ablation's seeds, 0 to SEEDS-1
    assert (f"pool_exports {ARM10_BETA2_WALK_PAIRED} {' '.join(WALK_PAIRED_SOURCES)} "
            f"--seeds $(seq 0 $((${{SEEDS:-{len(seeds)}}} - 1)))") in commands
    p_values = _check_paired_pool(tmp_path, text, ARM10_BETA2_WALK_PAIRED, WALK_PAIRED_SOURCES, ablation)
    # the same pool on seeds 0-7 only, which an earlier version of the report gave
    eight = tmp_path / "seeds0_7"
    assert leaderboard.main(["--exports", *(str(ROOT / source) for source in WALK_PAIRED_SOURCES),
                             "--seeds", *map(str, range(8)), "--out", str(eight)]) == 0
    p_eight = _improvements(eight)["dsaa_walk_only"]
    assert f"At 8 seeds (0 to 7) the values were slightly ahead (P = {p_eight})" in text and float(p_eight) > 0.5

    rewarded = ablation["rewarded"]["walk"], ablation["rewarded"]["smdp"]
    span = f"seeds 0 to {seeds[-1]}"
    assert (f"on {span}, the walk alone, without the values, reached the reward in {rewarded[0]} episodes "
            f"against {rewarded[1]} with them (P(SMDP choice better) = {p_values};") in text  # the discussion
    assert (f"on {span}, the walk alone, without the SMDP values, reached the reward in {rewarded[0]} "
            f"episodes against {rewarded[1]} with them") in text  # the summary's prose
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert (f"without its SMDP values, reached the reward in {rewarded[0]} episodes against {rewarded[1]} with "
            f"them on {span} (P(SMDP choice better) = {p_values};") in readme


# The paper's DSAA (beta 25) on seeds 5-7, beside soft Q's and random's seeds 5-7 from the beta-2 check
ARM10_BETA25_SEEDS5_7 = "arm10_easy_seeds5_7"
ARM10_BETA25_SEEDS0_7_POOL = (*ARM10_BETA25_POOL[:3], ARM10_BETA25_SEEDS5_7, *ARM10_BETA25_POOL[3:],
                              f"{ARM10_BETA2_SEEDS5_7}:soft_q", "arm10_easy_random", ARM10_RANDOM_SEEDS5_7)


def _arm10_beta25_table(step: str, soft_q_step: str, random_step: str, seeds: list[int], report: str) -> dict:
    """More arm10_easy seeds of DSAA with beta 25 (`step`), beside soft Q's and random's same seeds from the
    beta-2 check: asserts that each ran exactly `seeds` and that the report's per-seed table row of each seed
    is read off them; returns DSAA's seeds (_dsaa_by_seed)."""
    high = _dsaa_by_seed(step)
    assert sorted(high) == seeds and all(len(high[s]["balance"]) == 10 for s in seeds)
    soft_q = _rewarded_by_seed(_committed_episodes(soft_q_step), "soft_q")
    random, n = _random_rewarded(random_step)
    assert n == len(seeds)
    for seed in seeds:
        cells = [_balance_cell(high[seed]), str(high[seed]["edges"][-1]), _rewarded_episodes_cell(soft_q[seed]),
                 _rewarded_episodes_cell(random.get(seed, [])), _rewarded_episodes_cell(high[seed]["rewarded"]),
                 _reached_cell(high[seed])]
        assert f"| {seed} | " + " | ".join(cells) + " |" in report, f"seed {seed}"
    return high

def test_arm10_beta25_on_seeds_5_to_7_matches_the_committed_runs():
    """Section 6's seeds 5-7 of DSAA with the paper's beta 25: its per-seed table (with soft Q's and random's
    seeds 5-7 from the beta-2 check), the collapsed iterations and empty graphs, where its rewards came from,
    the pool of seeds 0-7, and the summary's, the discussion's and the README's sentences, read off the
    committed CSVs."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    seeds = [5, 6, 7]
    high = _arm10_beta25_table(ARM10_BETA25_SEEDS5_7, ARM10_BETA2_SEEDS5_7, ARM10_RANDOM_SEEDS5_7, seeds, report)
    balances = [b for s in seeds for b in high[s]["balance"]]
    empty = [s for s in seeds if high[s]["edges"][-1] == 0]
    assert (f"nearly collapsed in {sum(b < COLLAPSED for b in balances)} of these seeds' {len(balances)} iterations, "
            f"and the final graph had no edges on seeds {_listed(empty)}") in text
    rewarded = [r for r in _committed_episodes(ARM10_BETA25_SEEDS5_7)
                if r["method"] == "dsaa" and r["success"] == "True"]
    by_seed = {s: [r for r in rewarded if int(r["seed"]) == s] for s in seeds}
    (alone,) = by_seed[5]
    assert int(alone["options_run"]) == 0 and 5 in empty
    assert (f"Seed 5's one rewarded episode (episode {_rewarded_in_words(_rewarded_cell(alone))}) ran no option"
            ) in text
    run, reached = _options_run_and_reached(by_seed[7])
    assert not by_seed[6] and reached == 0 and 7 not in empty
    assert (f"Seed 7 kept {high[7]['edges'][-1]} edges and earned {len(by_seed[7])} rewarded episodes, but none of "
            f"the {run} options run in those episodes reached its target") in text

    solved, p_better = _pooled_arm(text, "arm10_easy_seeds0_7_and_random", 8, "Over seeds 0 to 7", beta=25)
    beta2 = _committed_improvements("arm10_easy_beta2_seeds0_7_and_random")
    assert f"where beta 2 on the same seeds is (P = {beta2['soft_q']} and {beta2['random']})" in text
    assert (f"DSAA with beta 25 on seeds 5 to 7, run later, on {sum(bool(by_seed[s]) for s in seeds)} of 3 (over seeds "
            f"0 to 7, P(DSAA with beta 25 better) = {p_better['soft_q']} against soft Q and {p_better['random']} "
            "against random)") in text  # the summary's row 6c
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert (f"three more seeds of it left that so (over seeds 0 to 7, P = {p_better['soft_q']} against soft Q and "
            f"{p_better['random']} against random;") in readme


# ... and on seeds 8-9, the paper's last two, beside soft Q's and random's seeds 8-9 from the beta-2 check
ARM10_BETA25_SEEDS8_9 = "arm10_easy_seeds8_9"
ARM10_BETA25_SEEDS0_9_POOL = (*ARM10_BETA25_POOL[:3], ARM10_BETA25_SEEDS5_7, ARM10_BETA25_SEEDS8_9,
                              *ARM10_BETA25_POOL[3:], f"{ARM10_BETA2_SEEDS5_7}:soft_q",
                              f"{ARM10_BETA2_SEEDS8_9}:soft_q", "arm10_easy_random", ARM10_RANDOM_SEEDS5_7,
                              ARM10_RANDOM_SEEDS8_9)
ARM10_BETA25_ALL = (*ARM10_BETA25, ARM10_BETA25_SEEDS5_7, ARM10_BETA25_SEEDS8_9)  # DSAA beta 25, seeds 0-9


def _final_rewarded_streak(rows: list[dict[str, str]]) -> int:
    """How many of one run's episodes, counted back from its last, were rewarded in a row."""
    streak = 0
    for row in sorted(rows, key=lambda r: -int(r["episode"])):
        if row["success"] != "True":
            break
        streak += 1
    return streak


def _arm_runs() -> dict[tuple[str, str, str], list[dict[str, str]]]:
    """Every committed online run on an arm, (step, method, seed) -> its episodes."""
    runs: dict[tuple[str, str, str], list[dict[str, str]]] = {}
    for path in sorted((ROOT / "docs" / "results").glob("*/per_episode.csv")):
        for row in _committed_episodes(path.parent.name):
            if row["task"].startswith("arm"):
                runs.setdefault((path.parent.name, row["method"], row["seed"]), []).append(row)
    return runs


def test_arm10_beta25_on_seeds_8_and_9_and_the_ten_seed_pool_match_the_committed_runs():
    """Section 6's seeds 8-9 of DSAA with the paper's beta 25: its per-seed table (with soft Q's and random's
    seeds 8-9 from the beta-2 check), the one run that kept the reward, the pool of the paper's 10 seeds, and
    the summary's, the discussion's and the README's sentences, read off the committed CSVs."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    seeds = [8, 9]
    high = _arm10_beta25_table(ARM10_BETA25_SEEDS8_9, ARM10_BETA2_SEEDS8_9, ARM10_RANDOM_SEEDS8_9, seeds, report)
    balances = [b for s in seeds for b in high[s]["balance"]]
    assert high[8]["edges"][-1] == 0 and not high[8]["rewarded"]
    assert (f"nearly collapsed in {sum(b < COLLAPSED for b in balances)} of these seeds' {len(balances)} iterations, "
            "and seed 8's final graph had no edges") in text

    # seed 9: the one final abstraction of beta 25 on this arm that is not nearly collapsed, and the one run
    # on an arm that ended on a long run of rewarded episodes
    finals = {s: v["balance"][-1] for s, v in _pooled_dsaa_by_seed(ARM10_BETA25_ALL).items()}
    assert sorted(finals) == list(range(10)) and [s for s, b in finals.items() if b >= COLLAPSED] == [1, 9]
    nine, one = high[9], _dsaa_by_seed("arm10_easy_seed1")[1]
    assert not one["rewarded"]
    assert (f"its final abstraction is not nearly collapsed (data balance {nine['balance'][-1]:.2f}, "
            f"{nine['edges'][-1]} edges), as among the ten seeds only seed 1's was too ({one['balance'][-1]:.2f}, "
            f"{one['edges'][-1]} edges, and no reward; a copy of another seed's iteration, see the seeding flaw "
            f"below). With it DSAA reached the reward in {len(nine['rewarded'])} of its 20 episodes") in text
    runs = _arm_runs()
    streaks = {key: _final_rewarded_streak(rows) for key, rows in runs.items()}
    best = streaks.pop((ARM10_BETA25_SEEDS8_9, "dsaa", "9"))
    assert f"every one of its last {best} included" in text and max(streaks.values()) == 2
    assert f"ended on more than {max(streaks.values())} rewarded episodes in a row" in text
    run, reached = _options_run_and_reached([r for r in runs[(ARM10_BETA25_SEEDS8_9, "dsaa", "9")]
                                             if r["success"] == "True"])
    assert (f"{reached:,} of the {run:,} options run in those {len(nine['rewarded'])} episodes reached their target "
            f"({reached / run:.2f})") in text

    solved, p_better = _pooled_arm(text, "arm10_easy_seeds0_9_and_random", 10, "Over the paper's 10 seeds",
                                   beta=25)
    beta2 = _committed_improvements("arm10_easy_beta2_seeds0_9_and_random")
    assert f"where beta 2 is (P = {beta2['soft_q']} against soft Q and {beta2['random']} against random" in text
    assert (f"and on seeds 8 and 9 on {sum(bool(high[s]['rewarded']) for s in seeds)} of 2, seed 9 keeping it over "
            f"its last {best} episodes (over the paper's 10 seeds, P(DSAA with beta 25 better) = {p_better['soft_q']} "
            f"against soft Q and {p_better['random']} against random)") in text  # the summary's row 6c
    assert f"(P(DSAA better) = 0.56; {p_better['soft_q']} on the paper's 10 seeds, on one of which, seed 9," in text
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert (f"although seed 9 kept the reward over its last {best} episodes, the only arm run here that did (over "
            f"the paper's 10 seeds, P = {p_better['soft_q']} against soft Q and {p_better['random']} against "
            "random;") in readme


def _iteration_fingerprint(row: dict[str, str]) -> tuple:
    """What identifies an exploration iteration's outcome: the arm, the data's policy and coverage, the
    abstraction's balance and the graph's edges (two iterations with all of these equal ran the same)."""
    return (row["task"].split("_")[0], row["policy"], row["distinct_poses"], row["ball_pushed"], row["balance"],
            row["edges"])


@cache
def _runs_by_fingerprint() -> dict[tuple, frozenset[tuple[str, int, int]]]:
    """Every committed exploration iteration, as (step, seed, iteration), grouped by _iteration_fingerprint:
    a group with more than one seed is one iteration that several seeds ran."""
    groups: dict[tuple, set] = {}
    for path in sorted((ROOT / "docs" / "results").glob("*/per_iteration.csv")):
        for row in _committed_iterations(path.parent.name):
            groups.setdefault(_iteration_fingerprint(row), set()).add(
                (path.parent.name, int(row["seed"]), int(row["iteration"])))
    return {fingerprint: frozenset(runs) for fingerprint, runs in groups.items()}


def _dsaa_iteration(steps, seed: int, iteration: int = 0) -> dict[str, str]:
    """DSAA's exploration iteration ITERATION of SEED in the committed STEPS (exactly one of them ran it)."""
    (row,) = [r for step in steps for r in _committed_iterations(step)
              if r["method"] == "dsaa" and int(r["seed"]) == seed and int(r["iteration"]) == iteration]
    return row


def _same_data(earlier: dict[str, str], later: dict[str, str]) -> bool:
    """Whether two runs of an exploration iteration collected the same data (its coverage and pushes)."""
    return (earlier["distinct_poses"], earlier["ball_pushed"]) == (later["distinct_poses"], later["ball_pushed"])


def _first_iterations(earlier_steps, step: str, seeds: list[int]) -> tuple[dict, dict]:
    """Iteration 0 of each seed with the earlier seeding (EARLIER_STEPS) and with the fixed one (STEP), by seed;
    asserts that both collected the same data (the seed's uniform walk, which MuJoCo repeats on any machine)."""
    before, after = ({s: _dsaa_iteration(steps, s) for s in seeds} for steps in (earlier_steps, [step]))
    assert all(_same_data(before[s], after[s]) for s in seeds), seeds
    return before, after


def test_the_seeding_flaw_section_matches_the_committed_iterations():
    """Section 6's seeding flaw: every committed exploration iteration that repeats another's (the same data
    coverage, balance and graph) is DSAA with beta 25 on arm10_easy, on another seed s' with s' + k' = s + k,
    and the report's spans, copies and counts of collapsed iterations are read off the committed rows."""
    text = " ".join((ROOT / "docs" / "results.md").read_text().split())
    # the same seed in two steps is the same run (arm2d_easy and _hard share their reward-free iterations,
    # the walk ablation its beta-2 runs), so only other seeds count as copies; the fixed seeding's reruns
    # have tests of their own (_fixed_seeding_table)
    earlier = ({run for run in group if run[0] not in FIXED_SEEDING} for group in _runs_by_fingerprint().values())
    shared = [group for group in earlier if len({seed for _, seed, _ in group}) > 1]
    assert shared
    beta25 = {*ARM10_BETA25_ALL, *ARM2D_HARD_WALK}  # the walk runs: beta 25, made on another machine
    for group in shared:
        assert {step for step, _, _ in group} <= beta25, group
        assert len({seed + iteration for _, seed, iteration in group}) == 1, group  # one stream s + k

    def copies_of(later: int, earlier: int) -> list[int]:  # the iterations of seed `later` that seed `earlier` ran
        return sorted(i for g in shared for _, s, i in g if s == later and any(t == earlier for _, t, _ in g))

    def span(iterations):
        assert iterations == list(range(iterations[0], iterations[-1] + 1))
        return _spanned(iterations)

    assert {step for g in shared for step, _, _ in g if step in ARM2D_HARD_WALK} == {ARM2D_HARD_WALK[0]}
    for later, earlier in ((2, 1), (5, 2), (9, 8), (1, 0)):
        mine, theirs = copies_of(later, earlier), copies_of(earlier, later)
        assert [i + later - earlier for i in mine] == theirs
        assert f"seed {later}'s iterations {span(mine)} are seed {earlier}'s {span(theirs)}" in text
    rows = [r for step in ARM10_BETA25_ALL for r in _committed_iterations(step) if r["method"] == "dsaa"]
    assert len(rows) == 100
    distinct = {_iteration_fingerprint(r): float(r["balance"]) for r in rows}
    copies = len(rows) - len(distinct)
    assert copies == sum(len(group) - 1 for group in shared if not {step for step, _, _ in group} & {*ARM2D_HARD_WALK})
    assert f"so {copies} of the {len(rows)} iterations of the ten seeds are copies of another seed's" in text
    assert (f"Of the {len(distinct)} distinct iterations, {sum(b < COLLAPSED for b in distinct.values())} are nearly "
            f"collapsed, against {sum(float(r['balance']) < COLLAPSED for r in rows)} of {len(rows)} counted per "
            "seed") in text
    assert f"{copies} of the ten seeds' {len(rows)} exploration iterations are copies of another seed's" in text
    hard = [r for r in _committed_iterations("arm2d_hard") if r["method"] == "dsaa"]
    assert (f"in {sum(float(r['balance']) == 0 for r in hard)} of `arm2d_hard`'s {len(hard)} iterations against "
            f"{sum(float(r['balance']) == 0 for r in rows)} of these {len(rows)}") in text
    assert any({(s, i) for _, s, i in group} >= {(1, 9)} for group in shared)  # seed 1's last iteration
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert f"{copies} of the ten seeds' {len(rows)} exploration iterations are copies of another seed's" in readme
    summary = f"a seeding flaw makes {copies} of beta 25's {len(rows)} exploration iterations copies of another seed's"
    assert summary in text  # the summary's row 6d


ARM2D_HARD_WALK = ("arm2d_hard_walk_seeds0_1", "arm2d_hard_walk_seed7")  # seeds 0, 1 and 7 with epsilon 1
ARM10_INDEPENDENT_SEEDS8_9 = "arm10_easy_independent_seeds8_9"  # beta 25 with the fixed seeding (2026-12-17)
ARM10_INDEPENDENT_SEEDS0_1 = "arm10_easy_independent_seeds0_1"
ARM10_INDEPENDENT_SEEDS2_3 = "arm10_easy_independent_seeds2_3"
ARM10_INDEPENDENT_SEEDS4_5 = "arm10_easy_independent_seeds4_5"
ARM10_INDEPENDENT_SEEDS6_7 = "arm10_easy_independent_seeds6_7"
ARM10_BETA2_INDEPENDENT_SEEDS8_9 = "arm10_easy_beta2_independent_seeds8_9"  # beta 2 with the fixed seeding
ARM10_BETA2_INDEPENDENT = {  # beta 2's seeds 0-7 rerun with the fixed seeding (2026-12-18): each step's seeds
    "arm10_easy_beta2_independent_seeds0_1": [0, 1], "arm10_easy_beta2_independent_seeds2_3": [2, 3],
    "arm10_easy_beta2_independent_seeds4_5": [4, 5], "arm10_easy_beta2_independent_seeds6_7": [6, 7]}
ARM10_FIXED_SEEDING = (ARM10_INDEPENDENT_SEEDS8_9, ARM10_INDEPENDENT_SEEDS0_1, ARM10_INDEPENDENT_SEEDS2_3,
                       ARM10_INDEPENDENT_SEEDS4_5, ARM10_INDEPENDENT_SEEDS6_7, ARM10_BETA2_INDEPENDENT_SEEDS8_9,
                       *ARM10_BETA2_INDEPENDENT)
ARM2D_EASY_INDEPENDENT = {  # section 5's DSAA with the fixed seeding: each step's seeds
    "arm2d_easy_independent_seeds0_3": [0, 1, 2, 3], "arm2d_easy_independent_seeds4_5": [4, 5],
    "arm2d_easy_independent_seeds6_7": [6, 7], "arm2d_easy_independent_seeds8_9": [8, 9]}
ARM2D_EASY_INDEPENDENT_POOL = "arm2d_easy_independent_and_random"  # its ten seeds, soft Q's and random's
ARM2D_HARD_INDEPENDENT = {  # section 5's DSAA on arm2d_hard with the fixed seeding: each step's seeds
    "arm2d_hard_independent_seeds0_1": [0, 1], "arm2d_hard_independent_seeds2_3": [2, 3],
    "arm2d_hard_independent_seeds4_5": [4, 5], "arm2d_hard_independent_seeds6_7": [6, 7],
    "arm2d_hard_independent_seeds8_9": [8, 9]}
ARM2D_HARD_INDEPENDENT_POOL = "arm2d_hard_independent_and_random"  # its ten seeds, soft Q's and random's
ARM2D_HARD_WALK_INDEPENDENT = {  # section 5's SMDP-choice ablation with the fixed seeding: each step's seeds
    "arm2d_hard_walk_independent_seeds0_1": [0, 1], "arm2d_hard_walk_independent_seed3": [3],
    "arm2d_hard_walk_independent_seed6": [6], "arm2d_hard_walk_independent_seed8": [8]}
ARM2D_EASY_WALK_INDEPENDENT = {  # the same ablation on arm2d_easy
    "arm2d_easy_walk_independent_seeds0_1": [0, 1], "arm2d_easy_walk_independent_seeds2_3": [2, 3],
    "arm2d_easy_walk_independent_seeds6_7": [6, 7], "arm2d_easy_walk_independent_seed8": [8]}
ARM10_BETA2_WALK_INDEPENDENT = {  # the same ablation on arm10_easy, against beta 2's fixed-seeding runs
    "arm10_easy_beta2_walk_independent_seeds0_1": [0, 1], "arm10_easy_beta2_walk_independent_seeds2_3": [2, 3],
    "arm10_easy_beta2_walk_independent_seed4": [4], "arm10_easy_beta2_walk_independent_seeds6_7": [6, 7],
    "arm10_easy_beta2_walk_independent_seeds8_9": [8, 9]}
FIXED_SEEDING = (*ARM10_FIXED_SEEDING, *ARM2D_EASY_INDEPENDENT, *ARM2D_HARD_INDEPENDENT, *ARM2D_HARD_WALK_INDEPENDENT,
                 *ARM2D_EASY_WALK_INDEPENDENT, *ARM10_BETA2_WALK_INDEPENDENT)
ARM10_RERUN_BASELINES = ("arm10_easy_beta2:soft_q", "arm10_easy_beta2_seeds3_4:soft_q",
                         f"{ARM10_BETA2_SEEDS5_7}:soft_q", f"{ARM10_BETA2_SEEDS8_9}:soft_q", "arm10_easy_random",
                         ARM10_RANDOM_SEEDS5_7, ARM10_RANDOM_SEEDS8_9)  # soft Q's and random's, on the reruns' seeds
ARM10_RERUN_SEEDS = list(range(10))  # beta 25's seeds rerun with the fixed seeding: the paper's ten


def _cells_of_both_seedings(earlier: dict, fixed: dict) -> list[str]:
    """A row of section 6's table of a seed run with both seedings: balance, final edges, rewarded episodes
    and options that reached their target, for the earlier seeding and then the fixed one."""
    return [cell for run in (earlier, fixed) for cell in (_balance_cell(run), str(run["edges"][-1]),
                                                          _rewarded_episodes_cell(run["rewarded"]), _reached_cell(run))]


def _fixed_seeding_table(step: str, seeds: list[int], report: str, earlier_steps=ARM10_BETA25_ALL,
                         shared=()) -> tuple[dict, dict]:
    """arm10_easy seeds rerun with the fixed seeding (docs/results/STEP), against their runs with the earlier
    one (EARLIER_STEPS; beta 25's unless named): asserts that each ran 10 iterations, that every record names
    the seeding, that no iteration but the (seed, iteration) pairs SHARED has the fingerprint of another
    seed's in any committed step, and that the report's table row of each seed is read off both seedings'
    runs. Returns the earlier seeding's seeds and the fixed one's (_dsaa_by_seed)."""
    earlier, fixed = _pooled_dsaa_by_seed(earlier_steps), _fixed_seeding_runs(step, seeds, shared)
    for seed in seeds:
        assert f"| {seed} | " + " | ".join(_cells_of_both_seedings(earlier[seed], fixed[seed])) + " |" in report
    return earlier, fixed


def _fixed_seeding_runs(step: str, seeds: list[int], shared=()) -> dict:
    """DSAA's seeds run with the fixed seeding in docs/results/STEP (_dsaa_by_seed): asserts that each ran 10
    iterations, that every record names the seeding, and that no iteration but the (seed, iteration) pairs
    SHARED has the fingerprint of another seed's in any committed step."""
    fixed = _dsaa_by_seed(step)
    assert sorted(fixed) == seeds and all(len(fixed[s]["balance"]) == 10 for s in seeds)
    rows = [r for r in _committed_iterations(step) if r["method"] == "dsaa"]
    assert {r["seeding"] for r in rows} == {"independent"}  # the records name their seeding
    runs = _runs_by_fingerprint()
    assert {(int(r["seed"]), int(r["iteration"])) for r in rows
            if {seed for _, seed, _ in runs[_iteration_fingerprint(r)]} != {int(r["seed"])}} == set(shared)
    return fixed


def _collapsed_under_both_seedings(earlier: dict, fixed: dict, seeds: list[int]) -> dict[str, int]:
    return {name: sum(b < COLLAPSED for s in seeds for b in runs[s]["balance"])
            for name, runs in (("earlier", earlier), ("fixed", fixed))}


def test_the_fixed_seeding_on_seeds_8_and_9_matches_the_committed_runs():
    """Section 6's rerun of beta 25's seeds 8 and 9 with the fixed seeding, on the machine kind that made them:
    the same first iteration, then other runs; its table, counts and sentences (and the summary's, the
    discussion's and the README's) are read off the committed CSVs, and the check that the earlier seeding
    retrains the committed run is the committed check output."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    seeds = [8, 9]
    earlier, fixed = _fixed_seeding_table(ARM10_INDEPENDENT_SEEDS8_9, seeds, report)
    assert all("seeding" not in r for step in ARM10_BETA25_ALL for r in _committed_iterations(step))
    for seed in seeds:
        before, after = ([_dsaa_iteration([step], seed, i) for i in (0, 1)]
                         for step in (ARM10_BETA25_SEEDS8_9, ARM10_INDEPENDENT_SEEDS8_9))
        assert _iteration_fingerprint(before[0]) == _iteration_fingerprint(after[0])  # iteration 0 as committed
        assert _same_data(before[1], after[1])
        assert before[1]["balance"] != after[1]["balance"]  # iteration 1's data, another abstraction of them
    assert "No iteration of the fixed runs repeats another seed's." in text

    collapsed = _collapsed_under_both_seedings(earlier, fixed, seeds)
    assert (f"nearly collapsed in {collapsed['fixed']} of the two seeds' 20 fixed-seeding iterations, against "
            f"{collapsed['earlier']} of 20 with the earlier seeding") in text
    assert not earlier[8]["rewarded"] and fixed[8]["rewarded"] and earlier[9]["rewarded"] and not fixed[9]["rewarded"]
    assert (f"({np.mean(fixed[8]['returns']):.2f} on seed 8 with the fixed seeding, "
            f"{np.mean(earlier[9]['returns']):.2f} on seed 9 with the earlier one)") in text
    episodes = _committed_episodes(ARM10_INDEPENDENT_SEEDS8_9)
    streaks = [_final_rewarded_streak([r for r in episodes if int(r["seed"]) == s]) for s in seeds]
    kept = _final_rewarded_streak([r for r in _committed_episodes(ARM10_BETA25_SEEDS8_9) if r["seed"] == "9"])
    assert streaks == [0, 0] and f"the one run that kept the reward over its last {kept} episodes" in text
    last = max(int(cell.split()[0]) for cell in fixed[8]["rewarded"])
    assert f"seed 8's last rewarded episode is its {last}th of {len(fixed[8]['returns'])}" in text
    assert (f"seed 8 did in {len(fixed[8]['rewarded'])} episodes, none of its last {kept} (section 6)") in text
    assert (f"with it fixed, seeds 8 and 9 swap outcomes (seed 8 rewarded in {len(fixed[8]['rewarded'])} episodes, "
            "seed 9, the run that kept the reward, in none), and DSAA with beta 2") in text  # the summary's row 6d
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert (f"seed 9 never reached the reward and seed 8 did in {len(fixed[8]['rewarded'])} episodes, none of its "
            f"last {kept}: the one kept reward came from seed 9's random streams") in readme

    check = (ROOT / "docs" / "results" / "seeding_check" / "arm10_easy_seed9.md").read_text()
    command = check.split("`")[1]
    assert command.endswith("--seed 9 --iterations 3") and " ".join(command.split()) in text
    checked = [[c.strip() for c in line.strip("|").split("|")] for line in check.split("trained on:")[0].splitlines()
               if re.match(r"^\| \d+ \|", line)]
    committed = [r for r in _committed_iterations(ARM10_BETA25_SEEDS8_9) if r["seed"] == "9"][:3]
    assert "every iteration as committed" in check
    assert [(float(r[1]), int(r[3])) for r in checked] == [(round(float(c["balance"]), 6), int(c["edges"]))
                                                           for c in committed]


def _beta2_rerun(step: str, seeds: list[int], earlier_steps, report: str) -> tuple[dict, dict]:
    """DSAA with beta 2 on arm10_easy SEEDS rerun with the fixed seeding (docs/results/STEP) against their
    committed runs in EARLIER_STEPS, made on another machine: the runs say their beta, the uniform data of
    iteration 0 is the same and its abstraction is not, and the report's table row of each seed is read off
    both (_fixed_seeding_table). Returns the earlier seeding's runs and the fixed one's, by seed."""
    earlier, fixed = _fixed_seeding_table(step, seeds, report, earlier_steps=earlier_steps)
    assert "made with `--set dsaa.abstraction.beta=2`" in \
        (ROOT / "docs" / "results" / step / "leaderboard.md").read_text()
    before, after = _first_iterations(earlier_steps, step, seeds)
    assert all(before[s]["balance"] != after[s]["balance"] for s in seeds)  # another machine's first abstraction
    return {s: earlier[s] for s in seeds}, fixed


def test_the_fixed_seeding_on_beta2_seeds_8_and_9_matches_the_committed_runs():
    """Section 6's rerun of DSAA with beta 2 on seeds 8 and 9 with the fixed seeding (their committed runs came
    from another machine: the same uniform data, another first abstraction); its table, counts and sentences
    (and the summary's, the discussion's and the README's) are read off the committed CSVs."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    seeds = [8, 9]
    earlier, fixed = _beta2_rerun(ARM10_BETA2_INDEPENDENT_SEEDS8_9, seeds, (ARM10_BETA2_SEEDS8_9,), report)
    collapsed = _collapsed_under_both_seedings(earlier, fixed, seeds)
    assert (f"nearly collapsed in {collapsed['fixed']} of the 20 fixed-seeding iterations, against "
            f"{collapsed['earlier']} of 20 with the earlier seeding") in text
    episodes = {name: _rewarded_episodes(runs, seeds) for name, runs in (("earlier", earlier), ("fixed", fixed))}
    assert all(fixed[s]["rewarded"] and earlier[s]["rewarded"] for s in seeds)
    assert (f"reached the reward on 2 of 2 seeds ({episodes['fixed']} of 40 episodes), as with the earlier one "
            f"({episodes['earlier']} of 40)") in text
    soft_q = [r for r in _committed_episodes(ARM10_BETA2_SEEDS8_9) if r["method"] == "soft_q"]
    random = [r for r in _committed_episodes(ARM10_RANDOM_SEEDS8_9) if r["method"] == "random"]
    assert len(soft_q) == len(random) == 40
    assert sum(r["success"] == "True" for r in soft_q) == 1 and not any(r["success"] == "True" for r in random)
    means = [f"{np.mean(runs[s]['returns']):.2f}" for runs in (fixed, earlier) for s in seeds]
    assert f"was {means[0]} and {means[1]} (seeds 8 and 9) against {means[2]} and {means[3]}" in text
    streaks = [_final_rewarded_streak([r for r in _committed_episodes(ARM10_BETA2_INDEPENDENT_SEEDS8_9)
                                       if int(r["seed"]) == s]) for s in seeds]
    assert streaks == [0, 1] and "and seed 9's last episode is rewarded" in text
    assert (f"and DSAA with beta 2 still reaches it on both ({episodes['fixed']} of 40 episodes; "
            f"{episodes['earlier']} of 40 before) and on ") in text  # the summary's row 6d (and the next test)
    assert (f"seeds 8 and 9 of DSAA with beta 2, rerun, reached the reward on 2 of 2 again ({episodes['fixed']} of 40 "
            "episodes; section 6)") in text  # the discussion
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert (f"DSAA with beta 2, rerun with the fix on seeds 8 and 9, reached the reward on both, in "
            f"{episodes['fixed']} of 40 episodes against {episodes['earlier']} of 40 before") in readme


def _seeds_spanned(seeds) -> str:
    """Seeds as the report's sentences name a run of them: 'seeds 2 to 7' for more than two in a row."""
    return f"seed{'s' * (len(seeds) > 1)} {_spanned(seeds)}"


def test_the_fixed_seeding_on_beta2_first_seeds_matches_the_committed_runs():
    """Section 6's rerun of DSAA with beta 2 on its first seeds with the fixed seeding (ARM10_BETA2_INDEPENDENT;
    their committed runs came from another machine), what the ten seeds rerun with seeds 8 and 9 say together,
    and their pool against soft Q and random beside the earlier seeding's: the table, counts and sentences (and
    the summary's, the discussion's and the README's), read off the committed CSVs."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    earlier, fixed = {}, {}
    for step, step_seeds in ARM10_BETA2_INDEPENDENT.items():
        before, after = _beta2_rerun(step, step_seeds, ARM10_BETA2_SEEDS0_7, report)
        earlier, fixed = earlier | before, fixed | after
    seeds = sorted(fixed)
    named, spanned, n = _seeds_named(seeds), _seeds_spanned(seeds), len(seeds)
    start = text.index(f"**DSAA with beta 2, rerun on {spanned}**")
    paragraph = text[start:text.index("## 7.", start)]
    reached = {name: _seeds_rewarded(runs, seeds) for name, runs in (("earlier", earlier), ("fixed", fixed))}
    episodes = {name: _rewarded_episodes(runs, seeds) for name, runs in (("earlier", earlier), ("fixed", fixed))}
    assert (f"With the fixed seeding, DSAA with beta 2 reached the reward on {reached['fixed']} of {n} seeds "
            f"({episodes['fixed']} of {20 * n} episodes), the earlier one on {reached['earlier']} of {n} "
            f"({episodes['earlier']} of {20 * n})") in paragraph
    missed = [s for s in seeds if not fixed[s]["rewarded"]]
    assert missed == [5] and all(earlier[s]["rewarded"] for s in seeds)
    assert fixed[5]["balance"][-1] < COLLAPSED and fixed[5]["edges"][-1] == 0 and fixed[5]["options"] == 0
    assert (f"Seed 5 is the fixed seeding's one miss: its last iteration's abstraction collapsed (data balance "
            f"{fixed[5]['balance'][-1]:.2f}, no graph edge), so no option ran online") in paragraph
    baselines = [r for step in ARM10_BETA2_SEEDS0_7_POOL for r in _committed_episodes(step) if int(r["seed"]) in seeds]
    soft_q, random = ([r for r in baselines if r["method"] == method] for method in ("soft_q", "random"))
    assert len(soft_q) == len(random) == 20 * n
    assert (f"on the same seeds soft Q reached it in {sum(r['success'] == 'True' for r in soft_q)} episodes and "
            f"random actions in {sum(r['success'] == 'True' for r in random)}.") in paragraph
    means = [_listed(f"{np.mean(runs[s]['returns']):,.2f}" for s in seeds) for runs in (fixed, earlier)]
    assert f"The mean return per episode was {means[0]} ({named}) against {means[1]}" in paragraph
    step_of = {s: step for step, step_seeds in ARM10_BETA2_INDEPENDENT.items() for s in step_seeds}
    ended = [s for s in seeds if _final_rewarded_streak([r for r in _committed_episodes(step_of[s])
                                                         if int(r["seed"]) == s])]
    assert f"the last episode is rewarded on {_seeds_named(ended) if ended else 'no seed'}." in paragraph
    collapsed = _collapsed_under_both_seedings(earlier, fixed, seeds)
    assert (f"nearly collapsed in {collapsed['fixed']} of the {10 * n} fixed-seeding iterations, against "
            f"{collapsed['earlier']} of {10 * n} with the earlier seeding. No iteration of these runs repeats "
            "another seed's.") in paragraph
    commands = _reproduce_commands()
    assert ("arm10_beta2_independent_pair() { # FIRST: arm10_easy_beta2_independent_seedsFIRST_NEXT "
            'arm10_independent_pair "$1" beta2_ --set dsaa.abstraction.beta=2 }') in commands
    for step in ARM10_BETA2_INDEPENDENT:  # each step's command, and the step it runs
        assert f"`bash docs/reproduce.sh {step}`" in paragraph and \
            f"{step}() {{ arm10_beta2_independent_pair {ARM10_BETA2_INDEPENDENT[step][0]}; }}" in commands

    # with seeds 8 and 9 (the paragraph before): every seed of beta 2 rerun with the fix
    late = _dsaa_by_seed(ARM10_BETA2_INDEPENDENT_SEEDS8_9)  # checked by the seeds 8 and 9 test
    late_before = _pooled_dsaa_by_seed((ARM10_BETA2_SEEDS8_9,))
    rerun = [*seeds, 8, 9]
    everyone = {"earlier": earlier | {s: late_before[s] for s in (8, 9)}, "fixed": fixed | late}
    total = {name: _rewarded_episodes(runs, rerun) for name, runs in everyone.items()}
    assert (f"Over the {len(rerun)} seeds rerun ({_listed(rerun)}), DSAA with beta 2 reached the reward on "
            f"{_seeds_rewarded(everyone['fixed'], rerun)} of {len(rerun)} with the fix, in "
            f"{total['fixed']} of {20 * len(rerun)} episodes against {total['earlier']} of {20 * len(rerun)} "
            "before") in paragraph
    collapsed_all = _collapsed_under_both_seedings(everyone["earlier"], everyone["fixed"], rerun)
    assert collapsed_all["fixed"] > collapsed_all["earlier"]
    assert (f"and its abstractions collapse more often ({collapsed_all['fixed']} of {10 * len(rerun)} iterations "
            f"against {collapsed_all['earlier']} of {10 * len(rerun)})") in paragraph

    # the paper's ten seeds pooled against soft Q and random, beside the earlier seeding's pool of them
    fixed_pool, earlier_pool = "arm10_easy_beta2_independent_and_random", "arm10_easy_beta2_seeds0_9_and_random"
    assert sorted(everyone["fixed"]) == list(range(10))
    solved, p_fixed = _pooled_arm(paragraph, fixed_pool, 10, "Over the paper's 10 seeds with the fixed seeding")
    assert solved["dsaa"] == _seeds_rewarded(everyone["fixed"], rerun)
    assert "`bash docs/reproduce.sh arm10_easy_beta2_independent_pools`" in paragraph
    p_earlier = _committed_improvements(earlier_pool)
    assert (f"With the earlier seeding (the pool of the paper's 10 seeds above) the IQM was "
            f"{printed_iqm_with_ci(earlier_pool, 'dsaa', 'mean_return')} and P(DSAA better) = {p_earlier['soft_q']} "
            f"against soft Q and {p_earlier['random']} against random") in paragraph
    bounds = {(pool, m): committed_rows(pool, "mean_return")[m] for pool in (fixed_pool, earlier_pool)
              for m in ("dsaa", "soft_q", "random")}
    assert all(float(bounds[fixed_pool, "dsaa"]["ci_low"]) > float(bounds[fixed_pool, m]["ci_high"])
               for m in ("soft_q", "random"))
    assert "DSAA's IQM interval stays clear of soft Q's and random's" in paragraph
    assert float(bounds[fixed_pool, "dsaa"]["ci_low"]) < float(bounds[earlier_pool, "dsaa"]["ci_high"]) and \
        float(bounds[earlier_pool, "dsaa"]["ci_low"]) < float(bounds[fixed_pool, "dsaa"]["ci_high"])
    assert "and the two seedings' intervals overlap" in paragraph
    assert "have not been rerun with it" not in paragraph  # every seed is (the pool above)
    walk_seeds = {seed for seeds in ARM10_BETA2_WALK_INDEPENDENT.values() for seed in seeds}
    assert len(walk_seeds) == _seeds_rewarded(everyone["fixed"], rerun)  # every seed they rewarded
    assert (f"and every seed of beta 2 (below); this section's walk ablation is rerun with it on all {len(walk_seeds)} "
            "seeds the fixed beta-2 runs rewarded") in text
    late_episodes = _rewarded_episodes(late, [8, 9]), _rewarded_episodes(late_before, [8, 9])
    assert (f"and DSAA with beta 2 still reaches it on both ({late_episodes[0]} of 40 episodes; {late_episodes[1]} "
            f"of 40 before) and on {reached['fixed']} of {spanned} ({episodes['fixed']} of {20 * n}; "
            f"{episodes['earlier']} of {20 * n} before); over the paper's ten seeds of beta 2, P(DSAA better than "
            f"soft Q) = {p_fixed['soft_q']} with the fix, {p_earlier['soft_q']} before; over the paper's ten seeds "
            "of beta 25") in text  # the summary's row 6d
    assert (f"and {spanned} on {reached['fixed']} of {n} ({episodes['fixed']} of {20 * n} episodes). Over the "
            f"paper's ten seeds with the fix, P(DSAA better) = {p_fixed['soft_q']} against soft Q and "
            f"{p_fixed['random']} against random ({p_earlier['soft_q']} and {p_earlier['random']} before): the "
            "result stands.") in text  # the discussion
    readme = " ".join((ROOT / "README.md").read_text().split())
    on = "both" if reached["fixed"] == n == 2 else f"{reached['fixed']} of {n}"
    assert (f"and on {spanned} on {on}, in {episodes['fixed']} of {20 * n} episodes against {episodes['earlier']} "
            f"of {20 * n}") in readme
    assert (f"over the ten seeds P(DSAA better than soft Q) = {p_fixed['soft_q']} with the fix against "
            f"{p_earlier['soft_q']}, and DSAA's IQM interval stays clear of soft Q's and random's (`bash "
            "docs/reproduce.sh arm10_easy_beta2_independent_pools`)") in readme


def test_the_cpu_dependence_section_matches_the_committed_runs():
    """Section 5's last paragraph: iteration 0 of arm2d_hard's DSAA seeds 0, 1 and 7, rerun on the 2026-12-17
    machine (the walk runs, and docs/check_iterations.py with the default config), has the committed uniform
    data but another abstraction; its table and numbers are read off the committed CSVs and check outputs."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    committed = {int(r["seed"]): r for r in _committed_iterations("arm2d_hard")
                 if r["method"] == "dsaa" and r["iteration"] == "0"}
    here = {int(r["seed"]): r for step in ARM2D_HARD_WALK for r in _committed_iterations(step) if r["iteration"] == "0"}
    assert sorted(here) == [0, 1, 7]
    for seed, rerun in here.items():
        old = committed[seed]
        assert _same_data(old, rerun)
        assert old["balance"] != rerun["balance"]
        cells = [f"{old['distinct_poses']} / {rerun['distinct_poses']}",
                 f"{float(old['ball_pushed']):.2f} / {float(rerun['ball_pushed']):.2f}",
                 f"{float(old['balance']):.4f} / {float(rerun['balance']):.4f}", f"{old['edges']} / {rerun['edges']}"]
        assert f"| {seed} | " + " | ".join(cells) + " |" in report, f"seed {seed}"
    for step in ARM2D_HARD_WALK:  # the one setting the walk runs change
        assert "these runs were made with `--set dsaa.walk.epsilon=1`" in \
            (ROOT / "docs" / "results" / step / "leaderboard.md").read_text()
    balances = []
    for seed in (0, 7):  # the default config (epsilon 0.2) retrained on this machine gives the walk runs' values
        out = (ROOT / "docs" / "results" / "cpu_check" / f"arm2d_hard_seed{seed}.md").read_text()
        assert "AVX2" in out.splitlines()[0] and "some iterations differ from the committed run" in out
        (row,) = re.findall(r"^\| 0 \| ([0-9.]+) \| ([0-9.]+) \| (\d+) \| (\d+) \|", out, re.M)
        assert row == (f"{float(here[seed]['balance']):.6f}", f"{float(committed[seed]['balance']):.6f}",
                       here[seed]["edges"], committed[seed]["edges"])
        balances.append(row[0])
    assert f"they give the walk runs' balances ({balances[0]} and {balances[1]})" in text
    earlier = (ROOT / "docs" / "results" / "check_iterations" / "arm2d_hard_seed7.md").read_text()
    assert "every iteration as committed" in earlier  # seed 7 on an earlier session's machine
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert (f"DSAA's `arm2d_hard` seeds {_listed(sorted(here))} trained a different first abstraction from the same "
            "uniform data as the committed runs") in readme


# The floor: random's runs on the arms, and each DSAA-soft Q comparison pooled with them (docs/reproduce.sh
# arms_random; sections 5 and 6)
RANDOM_POOLS = {"arm2d_easy_and_random": ("arm2d_easy", "arm2d_easy_random"),
                "arm2d_hard_and_random": ("arm2d_hard", "arm2d_hard_random"),
                "arm2d_hard_beta2_and_random": ("arm2d_hard_beta2", "arm2d_hard_random"),
                "arm10_easy_seeds0_4_and_random": (*ARM10_BETA25_POOL, "arm10_easy_random"),
                "arm10_easy_beta2_seeds0_4_and_random": (*ARM10_BETA2, "arm10_easy_random"),
                "arm10_easy_beta2_seeds0_7_and_random": ARM10_BETA2_SEEDS0_7_POOL,
                "arm10_easy_beta2_seeds0_9_and_random": ARM10_BETA2_SEEDS0_9_POOL,
                "arm10_easy_seeds0_7_and_random": ARM10_BETA25_SEEDS0_7_POOL,
                "arm10_easy_seeds0_9_and_random": ARM10_BETA25_SEEDS0_9_POOL}


def _random_rewarded(step: str) -> tuple[dict[int, list[str]], int]:
    """Random's rewarded episodes per seed ('episode (return)') in docs/results/STEP, and its seed count."""
    rows = _committed_episodes(step)
    assert {row["method"] for row in rows} == {"random"}
    seeds = _rewarded_by_seed(rows, "random")
    return {seed: cells for seed, cells in seeds.items() if cells}, len(seeds)


def test_arm2d_random_floor_table_and_sentences_match_the_committed_runs():
    """Section 5's table of random actions on Arm2D (seeds rewarded, episodes, mean_return IQM [CI], P(DSAA
    better than random) with beta 25 and 2) and its sentences are read off the committed runs and pools."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    seeds_rewarded, episodes_rewarded, p_beta25 = {}, {}, {}
    beta2 = _committed_improvements("arm2d_hard_beta2_and_random")["random"]
    for task in ARM2D_TASKS:
        rewarded, n = _random_rewarded(f"{task}_random")
        row = committed_rows(f"{task}_and_random", "mean_return")["random"]
        assert int(row["n"]) == n == 10 and int(row["n"]) - int(row["unsolved"]) == len(rewarded)
        iqm = _rounded_iqm(row)
        improvements = _committed_improvements(f"{task}_and_random")
        assert improvements["soft_q"] == _committed_improvements(task)["soft_q"]  # the pool changes no old number
        p_beta25[task] = improvements["random"]
        p_beta2 = beta2 if task == "arm2d_hard" else "not run"
        episodes = sum(len(cells) for cells in rewarded.values())
        line = (f"| random | {len(rewarded)} of {n} ({', '.join(map(str, sorted(rewarded)))}) | {episodes} of {20 * n} "
                f"| {iqm} | {p_beta25[task]} | {p_beta2} |")
        assert line in report, line
        listed = ", ".join(f"seed {seed}: {', '.join(rewarded[seed])}" for seed in sorted(rewarded))
        assert f"on `{task}`, {listed}" in text, listed
        seeds_rewarded[task], episodes_rewarded[task] = len(rewarded), episodes
    assert (f"P(DSAA better than random) is {p_beta25['arm2d_easy']} on `arm2d_easy` and {p_beta25['arm2d_hard']} on "
            f"`arm2d_hard` ({beta2} with beta 2)") in text
    summary = (f"easy {seeds_rewarded['arm2d_easy']} of 10 seeds ({episodes_rewarded['arm2d_easy']} episodes), hard "
               f"{seeds_rewarded['arm2d_hard']} of 10 ({episodes_rewarded['arm2d_hard']}); P(DSAA better than "
               f"random) = {p_beta25['arm2d_easy']} (easy) and {p_beta25['arm2d_hard']} (hard)")
    assert summary in text  # the summary's row 5
    soft_q = {task: committed_rows(task, "mean_return")["soft_q"] for task in ARM2D_TASKS}
    soft_q_seeds = {task: int(row["n"]) - int(row["unsolved"]) for task, row in soft_q.items()}
    soft_q_episodes = sum(row["method"] == "soft_q" and row["success"] == "True"
                          for row in _committed_episodes("arm2d_easy"))
    easy = committed_rows("arm2d_easy_and_random", "mean_return")["random"]
    assert (f"On `arm2d_easy` random actions reached the reward on {seeds_rewarded['arm2d_easy']} seeds "
            f"({episodes_rewarded['arm2d_easy']} episodes) and soft Q on {soft_q_seeds['arm2d_easy']} "
            f"({soft_q_episodes} episodes), with IQMs of {_rounded_iqm(easy)} and "
            f"{_rounded_iqm(soft_q['arm2d_easy'])}") in text
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert (f"they reached the reward on {seeds_rewarded['arm2d_easy']} of 10 seeds of `arm2d_easy` (soft Q "
            f"{soft_q_seeds['arm2d_easy']}), {seeds_rewarded['arm2d_hard']} of 10 of `arm2d_hard` (soft Q "
            f"{soft_q_seeds['arm2d_hard']})") in readme


def test_arm10_random_floor_sentences_match_the_committed_runs():
    """Section 6's paragraph on random actions on arm10_easy, the summary's row 6c and the README's sentence."""
    text = " ".join((ROOT / "docs" / "results.md").read_text().split())
    rewarded, n = _random_rewarded("arm10_easy_random")
    assert n == 5 and len(rewarded) == 2 and all(len(cells) == 1 for cells in rewarded.values())
    (first, a), (second, b) = sorted(rewarded.items())
    assert (f"Random actions got the ball below the line on {len(rewarded)} of the {n} seeds (seed {first}: episode "
            f"{_rewarded_in_words(a[0])}; seed {second}: episode {_rewarded_in_words(b[0])})") in text
    row = committed_rows("arm10_easy_seeds0_4_and_random", "mean_return")["random"]
    assert f"Their IQM of the mean return is {iqm_with_ci(row)}." in text
    beta25 = _committed_improvements("arm10_easy_seeds0_4_and_random")
    beta2 = _committed_improvements("arm10_easy_beta2_seeds0_4_and_random")
    assert beta25["soft_q"] == _committed_improvements("arm10_easy_seeds0_4")["soft_q"]
    assert beta2["soft_q"] == _committed_improvements("arm10_easy_beta2_seeds0_4")["soft_q"]
    assert (f"P(DSAA better than random) is {beta25['random']} with beta 25 and {beta2['random']} with beta 2") in text
    assert (f"random actions on {len(rewarded)} ({len(rewarded)} of {20 * n}; P(DSAA better than random) = "
            f"{beta25['random']} with beta 25, {beta2['random']} with beta 2)") in text  # the summary's row 6c
    hard_beta2 = _committed_improvements("arm2d_hard_beta2_and_random")["random"]
    assert f"which on `arm2d_hard` it was not (P = {hard_beta2})" in text
    readme = " ".join((ROOT / "README.md").read_text().split())
    hard = _committed_improvements("arm2d_hard_and_random")["random"]
    assert (f"{len(rewarded)} of {n} of `arm10_easy` (soft Q 1), so DSAA's margin over them is the same (P(DSAA "
            f"better than random) = {hard} on `arm2d_hard`, {beta2['random']} with beta 2 on `arm10_easy`") in readme


@pytest.mark.parametrize("pool, sources", [("arm10_easy_beta2_seeds0_4", ARM10_BETA2),
                                           ("arm10_easy_seeds0_4", ARM10_BETA25_POOL), *RANDOM_POOLS.items()])
def test_a_committed_pool_is_the_pool_of_the_exports_reproduce_sh_names(pool, sources, tmp_path):
    """docs/results/POOL is `eval.leaderboard --exports` of its sources, in the order docs/reproduce.sh gives
    them: seeds 0-2 and 3-4 with beta 2; beta 25's DSAA seeds with soft Q's seeds from the beta-2 steps; each
    comparison with random's runs."""
    _assert_pool_rebuilds(pool, sources, [], tmp_path)


def _pool_exports_of_step(step: str) -> list[str]:
    """The arguments docs/reproduce.sh's STEP gives pool_exports (NAME SOURCE...), as bash expands them: the
    script's functions run with a pool_exports that only prints its arguments."""
    script = (ROOT / "docs" / "reproduce.sh").read_text()
    functions = script[script.index("export_leaderboard() {"):script.index("\nSTEPS=(")]
    printed = subprocess.run(["bash", "-c", f'{functions}\npool_exports() {{ printf "%s\\n" "$@"; }}\n{step}'],
                             capture_output=True, text=True, check=True).stdout
    return printed.split()


def _assert_pool_rebuilds(pool: str, sources, seeds: list[int], tmp_path, step: str = "") -> None:
    """docs/results/POOL is `eval.leaderboard --exports SOURCES [--seeds SEEDS]`, as docs/reproduce.sh writes it
    (or, for a STEP whose sources bash builds, as the step passes them)."""
    from eval import leaderboard

    seeds_args = ["--seeds", *map(str, seeds)] if seeds else []
    if step:
        assert _pool_exports_of_step(step) == [pool, *(f"docs/results/{source}" for source in sources)]
    else:
        assert " ".join([*(f"docs/results/{source}" for source in sources), *seeds_args]) in _reproduce_commands()
    exports = [str(ROOT / "docs" / "results" / source) for source in sources]
    assert leaderboard.main(["--exports", *exports, *seeds_args, "--out", str(tmp_path)]) == 0
    for name in ("leaderboard.md", "leaderboard.csv", "improvements.csv"):
        assert (tmp_path / name).read_text() == (ROOT / "docs" / "results" / pool / name).read_text(), name


@pytest.mark.parametrize("pool, sources, step", [
    ("arm10_easy_independent_and_random", (ARM10_INDEPENDENT_SEEDS0_1, ARM10_INDEPENDENT_SEEDS2_3,
                                           ARM10_INDEPENDENT_SEEDS4_5, ARM10_INDEPENDENT_SEEDS6_7,
                                           ARM10_INDEPENDENT_SEEDS8_9, *ARM10_RERUN_BASELINES),
     "arm10_easy_independent_pools"),
    ("arm10_easy_beta2_independent_and_random", (*ARM10_BETA2_INDEPENDENT, ARM10_BETA2_INDEPENDENT_SEEDS8_9,
                                                 *ARM10_RERUN_BASELINES), "arm10_easy_beta2_independent_pools"),
    (ARM2D_EASY_INDEPENDENT_POOL, (*ARM2D_EASY_INDEPENDENT, "arm2d_easy:soft_q", "arm2d_easy_random"), ""),
    (ARM2D_HARD_INDEPENDENT_POOL, (*ARM2D_HARD_INDEPENDENT, "arm2d_hard:soft_q", "arm2d_hard_random"), "")])
def test_the_ten_seed_pools_of_the_fixed_seeding_are_the_pools_reproduce_sh_names(pool, sources, step, tmp_path):
    """The fixed seeding's DSAA on the paper's ten seeds against soft Q and random, on arm10_easy (beta 25 and
    beta 2), arm2d_easy and arm2d_hard (the earlier seeding's pools of the same seeds, arm10_easy_seeds0_9_and_random,
    arm10_easy_beta2_seeds0_9_and_random, arm2d_easy_and_random and arm2d_hard_and_random, are rebuilt by another
    test). The two arm10_easy pools share one step function, so bash's expansion of it is what is checked."""
    _assert_pool_rebuilds(pool, sources, [], tmp_path, step)


@pytest.mark.parametrize("step", ["arm2d_easy", "arm2d_hard", "arm2d_hard_beta2", "arm10_easy", "arm10_easy_beta2",
                                  "arm10_easy_seeds2_4", "arm2d_easy_random", "arm2d_hard_random", "arm10_easy_random",
                                  ARM10_BETA2_SEEDS5_7, ARM10_RANDOM_SEEDS5_7, ARM10_BETA2_SEEDS8_9,
                                  ARM10_RANDOM_SEEDS8_9, ARM10_BETA2_WALK, ARM10_BETA25_SEEDS5_7,
                                  ARM10_BETA25_SEEDS8_9, *ARM2D_HARD_WALK, ARM10_INDEPENDENT_SEEDS8_9,
                                  ARM10_INDEPENDENT_SEEDS0_1, ARM10_INDEPENDENT_SEEDS2_3, ARM10_INDEPENDENT_SEEDS4_5,
                                  ARM10_INDEPENDENT_SEEDS6_7, ARM10_BETA2_INDEPENDENT_SEEDS8_9,
                                  *ARM10_BETA2_INDEPENDENT, *ARM2D_EASY_INDEPENDENT, *ARM2D_HARD_INDEPENDENT,
                                  *ARM2D_HARD_WALK_INDEPENDENT, *ARM2D_EASY_WALK_INDEPENDENT,
                                  *ARM10_BETA2_WALK_INDEPENDENT])
def test_a_committed_arm_export_pools_back_to_itself(step, tmp_path):
    """An export holds every number its leaderboard is computed from: rebuilt from the export alone
    (eval/pooling.py), it gives the committed files byte for byte, so pooling exports loses nothing."""
    from eval import leaderboard

    folder = ROOT / "docs" / "results" / step
    assert leaderboard.main(["--exports", str(folder), "--out", str(tmp_path)]) == 0
    for name in ("leaderboard.md", "leaderboard.csv", "improvements.csv", "per_episode.csv", "per_iteration.csv"):
        if (folder / name).exists():
            assert (tmp_path / name).read_text() == (folder / name).read_text(), name


def test_a_pool_of_committed_exports_refuses_two_betas_of_dsaa(capsys, tmp_path):
    from eval import leaderboard

    exports = [str(ROOT / "docs" / "results" / step) for step in ("arm2d_hard", "arm2d_hard_beta2")]
    with pytest.raises(SystemExit):
        leaderboard.main(["--exports", *exports, "--out", str(tmp_path)])
    assert "dsaa of arm2d_hard (fair protocol, paper preset) was run with different --set overrides" in \
        capsys.readouterr().err


def test_the_fixed_seeding_on_seeds_0_and_1_matches_the_committed_runs():
    """Section 6's seeds 0 and 1 with the fixed seeding (committed with the earlier one on other machines),
    read off the committed CSVs."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    seeds = [0, 1]
    earlier, fixed = _fixed_seeding_table(ARM10_INDEPENDENT_SEEDS0_1, seeds, report)
    before, after = _first_iterations(ARM10_BETA25[:2], ARM10_INDEPENDENT_SEEDS0_1, seeds)
    same_run = [s for s in seeds if _iteration_fingerprint(before[s]) == _iteration_fingerprint(after[s])]
    assert (f"iteration 0's abstraction came out as committed on {len(same_run)} of the 2 seeds"
            if same_run != seeds else "iteration 0 came out as committed on both seeds") in text
    assert "none of their iterations repeats another seed's either" in text
    collapsed = _collapsed_under_both_seedings(earlier, fixed, seeds)
    assert (f"nearly collapsed in {collapsed['fixed']} of seeds 0 and 1's 20 fixed-seeding iterations, against "
            f"{collapsed['earlier']} of 20 with the earlier seeding") in text
    assert not any(run["rewarded"] for runs in (earlier, fixed) for s, run in runs.items() if s in seeds)
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert "On seeds 0 and 1 neither seeding reached it" in readme


def test_the_fixed_seeding_on_seeds_2_and_3_matches_the_committed_runs():
    """Section 6's seeds 2 and 3 with the fixed seeding (their committed runs came from the 2026-12-16
    machine), read off the committed CSVs."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    seeds = [2, 3]
    earlier, fixed = _fixed_seeding_table(ARM10_INDEPENDENT_SEEDS2_3, seeds, report, shared=[(2, 1)])
    before, after = _first_iterations(ARM10_BETA25, ARM10_INDEPENDENT_SEEDS2_3, seeds)
    assert _iteration_fingerprint(before[2]) == _iteration_fingerprint(after[2]) and after[2]["balance"] == "0.0"
    assert before[3]["balance"] != after[3]["balance"]
    assert (f"(data balance {float(after[3]['balance']):.4f} against the committed {float(before[3]['balance']):.4f}, "
            f"{after[3]['edges']} edges against {before[3]['edges']})") in text
    # seed 2's one shared iteration: iteration 1's data, the earlier seeding's, which copied seed 1's iteration 2
    second = _dsaa_iteration([ARM10_INDEPENDENT_SEEDS2_3], 2, 1)
    shared = _runs_by_fingerprint()[_iteration_fingerprint(second)]
    assert shared == {(ARM10_INDEPENDENT_SEEDS2_3, 2, 1), ("arm10_easy_seeds2_4", 2, 1), ("arm10_easy_seed1", 1, 2)}
    assert second["edges"] == "0"
    assert "Seed 2's iteration 1 has the fingerprint of another seed's" in text
    collapsed = _collapsed_under_both_seedings(earlier, fixed, seeds)
    assert (f"nearly collapsed in {collapsed['fixed']} of seeds 2 and 3's 20 fixed-seeding iterations, against "
            f"{collapsed['earlier']} of 20 with the earlier seeding") in text
    assert [len(fixed[s]["rewarded"]) for s in seeds] == [3, 3] and not earlier[2]["rewarded"]
    assert len(earlier[3]["rewarded"]) == 1 and "both seeds reached the reward, in 3 episodes each" in text
    means = [f"{np.mean(runs[s]['returns']):.2f}" for runs in (fixed, earlier) for s in seeds]
    assert f"was {means[0]} and {means[1]} (seeds 2 and 3) against {means[2]} and {means[3]}" in text
    episodes = _committed_episodes(ARM10_INDEPENDENT_SEEDS2_3)
    assert [_final_rewarded_streak([r for r in episodes if int(r["seed"]) == s]) for s in seeds] == [0, 0]


def test_the_fixed_seeding_on_seeds_4_and_5_matches_the_committed_runs():
    """Section 6's seeds 4 and 5 with the fixed seeding (their committed runs came from other machines), read
    off the committed CSVs."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    seeds = [4, 5]
    earlier, fixed = _fixed_seeding_table(ARM10_INDEPENDENT_SEEDS4_5, seeds, report)
    before, after = _first_iterations(ARM10_BETA25_ALL, ARM10_INDEPENDENT_SEEDS4_5, seeds)
    assert not any(_iteration_fingerprint(before[s]) == _iteration_fingerprint(after[s]) for s in seeds)
    first = [f"data balance {float(after[s]['balance']):.4f} against the committed {float(before[s]['balance']):.4f}"
             for s in seeds]
    assert f"(seed 4: {first[0]}, {after[4]['edges']} edges against {before[4]['edges']}; seed 5: 0.0086" in text
    assert first[1] == "data balance 0.0086 against the committed 0.0000" and after[5]["edges"] == before[5]["edges"]
    assert "No iteration of these runs repeats another seed's." in text
    collapsed = _collapsed_under_both_seedings(earlier, fixed, seeds)
    assert (f"nearly collapsed in {collapsed['fixed']} of seeds 4 and 5's 20 fixed-seeding iterations, against "
            f"{collapsed['earlier']} of 20 with the earlier seeding") in text
    assert all(run[s]["edges"][-1] == 0 for run in (earlier, fixed) for s in seeds)
    assert not any(fixed[s]["rewarded"] for s in seeds) and all(len(earlier[s]["rewarded"]) == 1 for s in seeds)
    assert all(earlier[s]["options"] == 0 for s in seeds)  # "by the self-loop's random actions (no option ran)"
    means = [f"{np.mean(runs[s]['returns']):.2f}" for runs in (earlier, fixed) for s in seeds]
    assert (f"for a mean return per episode of {means[0]} and {means[1]} (seeds 4 and 5) against {means[2]} and "
            f"{means[3]}") in text
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert "on seeds 4 and 5 the fix reached it on neither, the earlier seeding once on each, by random" in readme


def _p_better_than_soft_q(seeds: list[int], *dsaa_by_seed: dict,
                          soft_q_steps=(*ARM10_BETA2, ARM10_BETA2_SEEDS5_7, ARM10_BETA2_SEEDS8_9)) -> list[str]:
    """P(DSAA better than soft Q) on SEEDS, printed as the leaderboards print it, for each DSAA's runs (by
    seed) against soft Q's in SOFT_Q_STEPS (arm10_easy's unless named: the beta-2 steps ran it on seeds 0-9)."""
    from eval.metrics import probability_of_improvement

    soft_q = {}
    for step in soft_q_steps:
        for row in _committed_episodes(step):
            if row["method"] == "soft_q":
                soft_q.setdefault(int(row["seed"]), []).append(float(row["episode_return"]))
    theirs = [np.mean(soft_q[s]) for s in seeds]
    ours = ([np.mean(runs[s]["returns"]) for s in seeds] for runs in dsaa_by_seed)
    return [f"{probability_of_improvement(mine, theirs, lower_is_better=False):.2f}" for mine in ours]


def test_the_fixed_seeding_on_seeds_6_and_7_and_the_ten_seed_pool_match_the_committed_runs():
    """Section 6's seeds 6 and 7 with the fixed seeding, and the pool of all ten seeds rerun against soft Q
    and random beside the earlier seeding's pool of the same seeds, read off the committed CSVs (and the
    summary's, the discussion's and the README's sentences)."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    seeds = [6, 7]
    earlier, fixed = _fixed_seeding_table(ARM10_INDEPENDENT_SEEDS6_7, seeds, report, shared=[(7, 1)])
    before, after = _first_iterations(ARM10_BETA25_ALL, ARM10_INDEPENDENT_SEEDS6_7, seeds)
    assert _iteration_fingerprint(before[6]) == _iteration_fingerprint(after[6]) and after[6]["balance"] == "0.0"
    assert (f"(data balance {float(after[7]['balance']):.4f} against the committed {float(before[7]['balance']):.4f}, "
            f"no edges against {before[7]['edges']})") in text and after[7]["edges"] == "0"
    # seed 7's one shared iteration: data from an agent seeded 7 (fully collapsed) under both seedings
    second = _dsaa_iteration([ARM10_INDEPENDENT_SEEDS6_7], 7, 1)
    shared = _runs_by_fingerprint()[_iteration_fingerprint(second)]
    assert shared == {(ARM10_INDEPENDENT_SEEDS6_7, 7, 1), (ARM10_BETA25_SEEDS5_7, 6, 2)}
    assert second["edges"] == "0" and second["balance"] == "0.0" and after[7]["balance"] == "0.0"
    assert iteration_seeds(7, 0)[0] == 7 == iteration_seeds(6, 1, "offset")[0]  # the agent seeded 7 of both
    assert "Seed 7's iteration 1 has the fingerprint of the earlier seeding's seed 6 iteration 2" in text
    collapsed = _collapsed_under_both_seedings(earlier, fixed, seeds)
    assert (f"nearly collapsed in {collapsed['fixed']} of seeds 6 and 7's 20 fixed-seeding iterations, against "
            f"{collapsed['earlier']} of 20 with the earlier seeding") in text
    assert all(len(fixed[s]["rewarded"]) == 1 and fixed[s]["options"] == 0 and fixed[s]["edges"][-1] == 0
               for s in seeds)
    assert not earlier[6]["rewarded"] and len(earlier[7]["rewarded"]) == 4
    means = [f"{np.mean(runs[s]['returns']):.2f}" for runs in (fixed, earlier) for s in seeds]
    assert (f"for a mean return per episode of {means[0]} and {means[1]} (seeds 6 and 7) against {means[2]} and "
            f"{means[3]}") in text

    fixed_pool, earlier_pool = "arm10_easy_independent_and_random", "arm10_easy_seeds0_9_and_random"
    solved, p_fixed_all = _pooled_arm(text, fixed_pool, 10, "Over the paper's 10 seeds with the fixed seeding",
                                      beta=25)
    solved_earlier, p_earlier_all = _pooled_arm(text, earlier_pool, 10, "With the earlier seeding, over the "
                                                "same seeds (the pool above)", beta=25)
    p_fixed, p_earlier = p_fixed_all["soft_q"], p_earlier_all["soft_q"]
    reruns = {seed: run for step in (ARM10_INDEPENDENT_SEEDS0_1, ARM10_INDEPENDENT_SEEDS2_3, ARM10_INDEPENDENT_SEEDS4_5,
                                     ARM10_INDEPENDENT_SEEDS6_7, ARM10_INDEPENDENT_SEEDS8_9)
              for seed, run in _dsaa_by_seed(step).items()}
    assert sorted(reruns) == ARM10_RERUN_SEEDS == list(range(10))
    assert sum(bool(run["rewarded"]) for run in reruns.values()) == solved["dsaa"]
    assert _p_better_than_soft_q(ARM10_RERUN_SEEDS, reruns, earlier) == [p_fixed, p_earlier]  # the pools agree
    six, eight = ([0, 1, 2, 3, 8, 9], [0, 1, 2, 3, 4, 5, 8, 9])
    p_six, p_eight = (_p_better_than_soft_q(subset, reruns, earlier) for subset in (six, eight))
    assert (f"On the first six seeds rerun (0 to 3, 8 and 9) the fixed seeding had done better against soft Q (P = "
            f"{p_six[0]} against {p_six[1]}), on eight (with 4 and 5) the two were level ({p_eight[0]} against "
            f"{p_eight[1]})") in text
    assert float(committed_rows(fixed_pool, "mean_return")["dsaa"]["ci_low"]) == 0
    assert float(committed_rows(earlier_pool, "mean_return")["dsaa"]["ci_low"]) == 0
    assert (f"over the paper's ten seeds of beta 25, P(DSAA better than soft Q) = {p_fixed} with the fix, {p_earlier} "
            "before;") in text  # the summary's row 6d
    assert (f"the fix reached the reward on {solved['dsaa']} and the earlier seeding on {solved_earlier['dsaa']}, "
            f"with P(DSAA better than soft Q) = {p_fixed} against {p_earlier}") in text  # the discussion
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert (f"on seeds 6 and 7 the fix reached it once on each, by random actions, the earlier seeding on seed 7 in "
            f"{len(earlier[7]['rewarded'])} episodes") in readme
    assert (f"Over the ten seeds P(DSAA better) = {p_fixed} against soft Q with the fix and {p_earlier} with the "
            "earlier seeding, and DSAA's IQM interval still reaches 0 under both") in readme


def _assert_the_fixed_seeding_sentences(task: str, text: str, rewarded_seeds: tuple[int, int],
                                        p_better: tuple[str, str]) -> None:
    """The summary's row 6d, the discussion and the README say, in one wording for each arm2d task, on how
    many of its ten seeds the fixed and the earlier seeding reached the reward and P(DSAA better than soft Q)
    under each (the report's text with its whitespace joined)."""
    (fixed, earlier), (p_fixed, p_earlier) = rewarded_seeds, p_better
    assert (f"on `{task}`'s ten seeds (other machines' runs before), DSAA reached the reward on {fixed} of 10 "
            f"with the fix and {earlier} before, P(DSAA better than soft Q) = {p_fixed} against {p_earlier}") in text
    assert (f"On `{task}`'s ten seeds (section 5, against other machines' runs) the fix reached the reward on "
            f"{fixed} and the earlier seeding on {earlier}, with P(DSAA better than soft Q) = {p_fixed} against "
            f"{p_earlier}: the same") in text  # the discussion
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert (f"On `{task}`'s ten seeds the fix reached the reward on {fixed} of 10 seeds, the earlier seeding on "
            f"{earlier} (P(DSAA better than soft Q) = {p_fixed} against {p_earlier}") in readme


def test_the_fixed_seeding_on_arm2d_easy_and_its_ten_seed_pool_match_the_committed_runs():
    """Section 5's rerun of DSAA on arm2d_easy's ten seeds with the fixed seeding (the committed runs came
    from other machines: the same uniform data, another first abstraction, which on seeds 0, 1 and 7 is the
    walk runs' of this machine), and its pool against soft Q and random beside the earlier seeding's: the
    table, counts and sentences (and the summary's and the README's) are read off the committed CSVs."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    earlier, fixed, last_rewarded, first_as_committed = _dsaa_by_seed("arm2d_easy"), {}, [], {}
    for step, step_seeds in ARM2D_EASY_INDEPENDENT.items():
        fixed.update(_fixed_seeding_table(step, step_seeds, report, earlier_steps=("arm2d_easy",))[1])
        assert "`e3cf0b7740d3`" in (ROOT / "docs" / "results" / step / "leaderboard.md").read_text()
        before, after = _first_iterations(["arm2d_easy"], step, step_seeds)
        first_as_committed.update({s: after[s] for s in step_seeds
                                   if _iteration_fingerprint(before[s]) == _iteration_fingerprint(after[s])})
        last = {int(r["seed"]): float(r["episode_return"]) for r in _committed_episodes(step) if r["episode"] == "20"}
        assert sorted(last) == step_seeds
        assert float(committed_rows(step, "final_return")["dsaa"]["mean"]) == pytest.approx(np.mean([*last.values()]),
                                                                                             abs=0.005)
        last_rewarded += [(s, r) for s, r in last.items() if r > 0]
    seeds = sorted(fixed)
    assert seeds == list(range(10))
    walk = {s: _dsaa_iteration(ARM2D_HARD_WALK, s) for s in (0, 1, 7)}  # this machine's, of the same data
    assert all(_iteration_fingerprint(walk[s]) == _iteration_fingerprint(_dsaa_iteration(ARM2D_EASY_INDEPENDENT, s))
               for s in walk)
    assert list(first_as_committed) == [8] and first_as_committed[8]["balance"] == "0.0"
    assert first_as_committed[8]["edges"] == "0"
    assert ("on every seed iteration 0's data came out as committed, and on seeds 0, 1 and 7 iteration 0 is the "
            "walk runs' (the same machine, seed and data); its abstraction came out as committed on seed 8 only, "
            "where both are fully collapsed (data balance 0, no edges)") in text

    collapsed = _collapsed_under_both_seedings(earlier, fixed, seeds)
    assert (f"nearly collapsed in {collapsed['fixed']} of the ten seeds' 100 fixed-seeding iterations, against "
            f"{collapsed['earlier']} of 100 with the earlier seeding") in text
    soft_q = _rewarded_by_seed(_committed_episodes("arm2d_easy"), "soft_q")
    assert sorted(earlier) == sorted(soft_q) == seeds
    (fixed_seeds, fixed_episodes), (earlier_seeds, earlier_episodes), (soft_q_seeds, soft_q_episodes) = (
        _rewarded_seeds_and_episodes(runs) for runs in ({s: fixed[s]["rewarded"] for s in seeds},
                                                        {s: earlier[s]["rewarded"] for s in seeds}, soft_q))
    assert (f"DSAA reached the reward on {fixed_seeds} of the 10 seeds ({fixed_episodes} episodes) with the fixed "
            f"seeding and on {earlier_seeds} ({earlier_episodes} episodes) with the earlier one; soft Q, on the "
            f"same seeds, on {soft_q_seeds} ({soft_q_episodes} episodes)") in text
    means = [f"{np.mean(runs[s]['returns']):.2f}" for runs in (fixed, earlier) for s in seeds]
    assert f"mean return per episode of {', '.join(means[:10])} (seeds 0 to 9) against {', '.join(means[10:])}" in text
    empty = [s for s in seeds if not fixed[s]["edges"][-1] and not fixed[s]["options"] and not fixed[s]["rewarded"]]
    assert f"Seeds {_listed(empty)} ended with an empty graph, ran no option and earned nothing" in text
    assert f"seed 9 ran {fixed[9]['options']:,} options and earned nothing" in text and not fixed[9]["rewarded"]
    committed_last = [float(r["episode_return"]) for r in _committed_episodes("arm2d_easy") if r["episode"] == "20"]
    assert len(committed_last) == 20 and not any(committed_last)  # no committed run's last episode is rewarded
    assert last_rewarded == [(3, 3391.0)]
    assert ("Seed 3's 20th episode is rewarded (return 3,391), the one last episode of the ten: no committed "
            "`arm2d_easy` run's last episode is") in text

    solved, p_fixed = _pooled_arm(text, ARM2D_EASY_INDEPENDENT_POOL, 10, "Over the ten seeds with the fixed "
                                  "seeding", beta=25)
    solved_earlier, p_earlier = _pooled_arm(text, "arm2d_easy_and_random", 10, "With the earlier seeding "
                                            "(the pool above)", beta=25)
    assert (solved["dsaa"], solved_earlier["dsaa"], solved["soft_q"]) == (fixed_seeds, earlier_seeds, soft_q_seeds)
    assert _p_better_than_soft_q(seeds, fixed, earlier, soft_q_steps=("arm2d_easy",)) == [
        p_fixed["soft_q"], p_earlier["soft_q"]]  # the pools agree with the per-seed means
    _assert_the_fixed_seeding_sentences("arm2d_easy", text, (fixed_seeds, earlier_seeds),
                                        (p_fixed["soft_q"], p_earlier["soft_q"]))


def test_the_fixed_seeding_on_arm2d_hard_matches_the_committed_runs():
    """Section 5's rerun of DSAA on arm2d_hard with the fixed seeding, on the paper's ten seeds: each run is the
    arm2d_easy rerun of its seed until that one's first reward, and the table, counts, sentences and pools (and
    the summary's and the README's) are read off the committed CSVs."""
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    earlier, fixed = _dsaa_by_seed("arm2d_hard"), {}
    for step, step_seeds in ARM2D_HARD_INDEPENDENT.items():
        _assert_the_tasks_agree_until_easys_first_reward(ARM2D_EASY_INDEPENDENT, step)
        fixed.update(_fixed_seeding_runs(step, step_seeds))
        assert "`e3cf0b7740d3`" in (ROOT / "docs" / "results" / step / "leaderboard.md").read_text()
    seeds = sorted(fixed)
    assert seeds == list(range(10))
    for seed in seeds:
        cells = [cell for run in (earlier[seed], fixed[seed])
                 for cell in (_rewarded_episodes_cell(run["rewarded"]), _reached_cell(run))]
        assert f"| {seed} | " + " | ".join(cells) + " |" in report, seed

    soft_q = _rewarded_by_seed(_committed_episodes("arm2d_hard"), "soft_q")
    random = _rewarded_by_seed(_committed_episodes("arm2d_hard_random"), "random")
    (fixed_seeds, fixed_episodes), (earlier_seeds, earlier_episodes), soft_q_counts, random_counts = (
        _rewarded_seeds_and_episodes({s: runs[s] for s in seeds}) for runs in (
            {s: fixed[s]["rewarded"] for s in seeds}, {s: earlier[s]["rewarded"] for s in seeds}, soft_q, random))
    n = len(seeds)
    assert (f"DSAA reached the reward on {fixed_seeds} of the {n} seeds ({fixed_episodes} episodes) with the fixed "
            f"seeding and on {earlier_seeds} ({earlier_episodes} episodes) with the earlier one; soft Q, on the same "
            f"seeds, on {soft_q_counts[0]} ({soft_q_counts[1]} episode{'s' * (soft_q_counts[1] != 1)}) and random "
            f"actions on {random_counts[0]} ({random_counts[1]} episode{'s' * (random_counts[1] != 1)})") in text
    means = [f"{np.mean(runs[s]['returns']):.2f}" for runs in (fixed, earlier) for s in seeds]
    assert f"mean return per episode of {', '.join(means[:n])} (seeds 0 to 9) against {', '.join(means[n:])}" in text
    only = [[s for s in seeds if bool(a[s]["rewarded"]) and not b[s]["rewarded"]] for a, b in ((earlier, fixed),
                                                                                               (fixed, earlier))]
    assert only == [[7], [3, 6, 8]]
    assert (f"Seed {_listed(only[0])} is the one seed the earlier seeding rewarded and the fix did not; seeds "
            f"{_listed(only[1])} are the other way round") in text
    options, reached = (sum(fixed[s][key] for s in seeds) for key in ("options", "reached"))
    before, before_reached = (sum(earlier[s][key] for s in seeds) for key in ("options", "reached"))
    share, before_share = f"{reached / options:.2f}", f"{before_reached / before:.2f}"
    assert options > before and (f"{reached:,} of the {options:,} options it ran online reached their target "
                                 f"({share}), against {before_reached:,} of {before:,} ({before_share})") in text
    easy = _pooled_dsaa_by_seed(ARM2D_EASY_INDEPENDENT)
    whole = [s for s in seeds if not easy[s]["rewarded"]]  # so the run is arm2d_easy's, all 20 episodes
    empty = [s for s in whole if not fixed[s]["options"] and not fixed[s]["edges"][-1]]
    assert whole == [4, 5, 9] and empty == [4, 5] and fixed[9]["options"] == easy[9]["options"]
    assert (f"On seeds {_listed(whole)} the run is the `arm2d_easy` rerun's, all 20 episodes: that one never "
            f"reached its line (seeds {_listed(empty)} with an empty graph ran no option)") in text
    assert [s for s in seeds if fixed[s]["returns"][-1] > 0] == [] and [
        s for s in seeds if earlier[s]["returns"][-1] > 0] == [1]
    assert "none of the fixed runs' 20th episodes is rewarded (the earlier seeding's seed 1's is)" in text

    solved, p_fixed = _pooled_arm(text, ARM2D_HARD_INDEPENDENT_POOL, n, "Over the ten seeds with the fixed seeding",
                                  beta=25)
    solved_earlier, p_earlier = _pooled_arm(text, "arm2d_hard_and_random", n, "With the earlier seeding (the pool "
                                            "above)", beta=25)
    assert (solved["dsaa"], solved_earlier["dsaa"], solved["soft_q"], solved["random"]) == (
        fixed_seeds, earlier_seeds, soft_q_counts[0], random_counts[0])
    assert _p_better_than_soft_q(seeds, fixed, earlier, soft_q_steps=("arm2d_hard",)) == [
        p_fixed["soft_q"], p_earlier["soft_q"]]  # the pools agree with the per-seed means
    _assert_the_fixed_seeding_sentences("arm2d_hard", text, (fixed_seeds, earlier_seeds),
                                        (p_fixed["soft_q"], p_earlier["soft_q"]))
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert (f"Rerun with the seeding flaw below fixed, on another CPU, DSAA reached it on {fixed_seeds} seeds "
            f"(P(DSAA better) = {p_fixed['soft_q']})") in readme  # the main job's bullet


WALK_ABLATIONS = {  # task: the fixed runs (the SMDP choice) and the walk's runs of the seeds those rewarded
    "arm2d_hard": (ARM2D_HARD_INDEPENDENT, ARM2D_HARD_WALK_INDEPENDENT),
    "arm2d_easy": (ARM2D_EASY_INDEPENDENT, ARM2D_EASY_WALK_INDEPENDENT),
    "arm10_easy": ({**ARM10_BETA2_INDEPENDENT, ARM10_BETA2_INDEPENDENT_SEEDS8_9: [8, 9]},  # beta 2's
                   ARM10_BETA2_WALK_INDEPENDENT)}
WALK_ABLATION_POOLS = {"arm2d_hard": "arm2d_hard_walk_independent_paired",
                       "arm2d_easy": "arm2d_easy_walk_independent_paired",
                       "arm10_easy": "arm10_easy_beta2_walk_independent_paired"}


def _walk_paired_sources(task: str) -> list[str]:
    """The exports the task's paired pool reads: the fixed runs of the ablation's seeds, then the walk's, renamed."""
    fixed, walk = WALK_ABLATIONS[task]
    seeds = {seed for seeds in walk.values() for seed in seeds}
    return [*(f"docs/results/{step}" for step, step_seeds in fixed.items() if seeds & set(step_seeds)),
            *(f"docs/results/{step}:dsaa=dsaa_walk_only" for step in walk)]


def _walk_ablation_paragraph(text: str, task: str) -> str:
    """The report's part on the task's SMDP-choice ablation on one machine (whitespace-joined text), up to the
    next part or section, so that each ablation's sentences are checked where they stand."""
    start = text.index(f"**The SMDP-choice ablation on `{task}`, on one machine**")
    ends = [text.find(marker, start + 1) for marker in ("**The SMDP-choice ablation on", "## ")]
    return text[start:min(end for end in ends if end > 0)]


@pytest.mark.parametrize("task", list(WALK_ABLATIONS))
def test_smdp_choice_ablation_on_one_machine_matches_the_committed_runs(task, tmp_path):
    """The ablations of DSAA's SMDP choice made with the fixed seeding on the machine of the fixed runs (the
    lazy walk alone, epsilon 1; section 5's on arm2d_hard and arm2d_easy, section 6's on arm10_easy with beta
    2): on the seeds the fixed runs rewarded, the same pretraining and the same episodes up to the first
    reward as the fixed runs, the table, what follows the first reward, the pool of both on the same seeds,
    and the summary's, the discussion's and the README's sentences, read off the committed CSVs."""
    from eval.pooling import _export_overrides  # the --set overrides an export's leaderboard.md names

    fixed_steps, walk_steps = WALK_ABLATIONS[task]
    report = (ROOT / "docs" / "results.md").read_text()
    text = " ".join(report.split())
    (fixed_config,) = {tuple(_export_overrides(ROOT / "docs" / "results" / step)) for step in fixed_steps}
    for step in walk_steps:  # the walk's runs differ from the fixed runs (all alike) by epsilon alone
        assert _export_overrides(ROOT / "docs" / "results" / step) == sorted([*fixed_config, "dsaa.walk.epsilon=1"])
    ablation = _smdp_choice_ablation(report, fixed_steps, walk_steps)
    seeds = ablation["seeds"]
    fixed = ablation["smdp_runs"]
    assert seeds == [s for s in sorted(fixed) if fixed[s]["rewarded"]]  # every seed the fixed runs rewarded
    paragraph = _walk_ablation_paragraph(text, task)
    _check_smdp_choice_sentences(paragraph, ablation)
    if ablation["first_differs"]:  # the values change as soon as they see the reward, within that episode
        for seed, (values, alone) in ablation["first_differs"].items():
            assert f"on seed {seed} it earned {values:,} with the values and {alone:,} without" in paragraph
    else:
        assert "on every seed the first rewarded episode earned the same return with and without the values" \
            in paragraph

    pool, sources = WALK_ABLATION_POOLS[task], _walk_paired_sources(task)
    # the pool's step (named as the pool) and what bash gives pool_exports
    assert _pool_exports_of_step(pool) == [pool, *sources, "--seeds", *map(str, seeds)]
    p_values = _check_paired_pool(tmp_path, paragraph, pool, sources, ablation)

    rewarded = ablation["rewarded"]["walk"], ablation["rewarded"]["smdp"]
    sentence = (f"on `{task}`'s {len(seeds)} seeds that the fixed seeding rewarded, the walk alone reached the "
                f"reward in {rewarded[0]} episodes against {rewarded[1]} with the values (P(SMDP choice better) = "
                f"{p_values}")
    assert text.count(sentence) == 2  # the summary's prose and the discussion
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert sentence in readme


def test_the_episodes_rewarded_without_ending_in_success_are_the_four_the_report_names():
    """Section 6: a rewarded episode, in the report's tables, ends with the ball below the line; the report
    names every committed arm episode that earned a reward without it, and the leaderboards count those
    runs as rewarded (eval.leaderboard counts from the returns)."""
    text = " ".join((ROOT / "docs" / "results.md").read_text().split())
    odd = sorted((step, seed, row["episode"], row["episode_return"]) for (step, _, seed), rows in _arm_runs().items()
                 for row in rows if float(row["episode_return"]) > 0 and row["success"] != "True")
    assert odd == [("arm10_easy_beta2_independent_seeds2_3", "3", "19", "1073.0"),
                   (ARM10_BETA2_WALK, "2", "13", "37.0"),
                   ("arm10_easy_beta2_walk_independent_seeds6_7", "6", "16", "1572.0"),
                   (ARM10_INDEPENDENT_SEEDS2_3, "3", "20", "1724.0")]
    assert ("Seed 3's 20th episode earned a return of 1,724 but ended with the ball above the line again" in text
            and "only it, one of the walk ablation's (seed 2's 13th, return 37), one of beta 2's rerun with the fix "
            "(seed 3's 19th, return 1,073; below) and one of that rerun's walk ablation (seed 6's 16th, return "
            "1,572; the end of this section) earned a reward without ending in success" in text
            and "Seed 3's 19th episode earned a return of 1,073 but ended with the ball above the line" in text
            and "Seed 6's 16th episode with the walk alone earned a return of 1,572 but ended with the ball above "
            "the line, so the table leaves it out" in text)
