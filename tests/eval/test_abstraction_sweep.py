"""The abstraction metrics and the abstraction sweep (eval.abstraction_sweep), and the arm's pose pictures."""

import csv
import json

import numpy as np
import pytest

from agents.dsaa.abstraction import abstraction_metrics, room_purity
from eval import abstraction_sweep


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


def test_arm_abstraction_cli_draws_poses_per_abstract_state(tmp_path):
    from agents.dsaa.abstraction import main

    assert main(["--task", "arm2d_hard", "--steps", "2000", "--updates", "20", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "poses.png").stat().st_size > 10_000
