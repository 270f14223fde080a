"""Evaluating a method of your own: the plug-in path (agents.registry), its identity in the store, and the
README's example run end to end from outside the repository."""

import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from gymnasium import spaces

from agents import registry
from agents.base import Method
from eval.presets import QUICK_EPISODES
from eval.store import ResultsStore

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "my_method.py"


def _run(cwd: Path, *args: str) -> subprocess.CompletedProcess:
    result = subprocess.run([sys.executable, "-m", *args], cwd=cwd, capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stdout + result.stderr
    return result


@pytest.mark.slow
def test_the_example_method_is_scored_on_two_tasks_and_compared_with_the_reference_runs(tmp_path):
    """The example's own commands, from a folder outside the repository that holds only the example; 2
    seeds on the grid (so that the pool's workers import the method too)."""
    shutil.copy(EXAMPLE, tmp_path / "my_method.py")
    name = "my_method:StickyRandom"
    _run(tmp_path, "eval.run", "--task", "fourrooms_grid", "--preset", "paper", "--methods", name, "--seeds", "2",
         "--workers", "2", "--no-video", "--out", "runs/mine")
    # the arms at the quick preset (the example's paper preset is 200 episodes of 5000 steps, 3 min a seed)
    _run(tmp_path, "eval.run", "--task", "arm2d_hard", "--preset", "quick", "--methods", name, "--seeds", "1",
         "--no-video", "--out", "runs/mine_arm")
    [arm_run] = ResultsStore(tmp_path / "runs" / "mine_arm").runs()
    assert arm_run["method"] == name and len(arm_run["metrics"]["return"]) == QUICK_EPISODES
    compared = _run(tmp_path, "eval.leaderboard", "--runs", "runs/mine", "--reference", "--focus", name,
                    "--out", "runs/compared")
    table = (tmp_path / "runs" / "compared" / "leaderboard.md").read_text()
    for method in ("random", "eigenoptions", "successor_options", "contrastive", "dsaa", name):
        assert f"| fourrooms_grid | fair | paper | {method} | diffusion_time |" in table, method
    assert "| fourrooms_grid | fair | paper | diffusion_time | dsaa |" in table  # P(StickyRandom better than DSAA)
    assert "ran on different numbers of seeds" in compared.stderr  # 2 seeds against the reference's 5


class _Plain(Method):
    def pretrain(self, dataset):
        return {}

    def solve(self, env, n_episodes, reset_options, seed):
        return []


def test_a_registered_method_is_built_and_a_bad_one_is_named(monkeypatch):
    monkeypatch.setattr(registry, "_TABLE", dict(registry._TABLE))
    assert registry.register_method("plain", _Plain) == "plain"
    method = registry.make_method("plain", "arm2d_hard", spaces.Box(-1, 1, (2,)), 4, seed=3)
    assert isinstance(method, _Plain) and method.seed == 3 and registry.default_config("plain", "arm2d_hard") is None
    with pytest.raises(ValueError, match="'dsaa' is a built-in method"):
        registry.register_method("dsaa", _Plain)
    with pytest.raises(ValueError, match="is not an agents.base.Method subclass"):
        registry.register_method("nope", dict)
    for name, message in (("no_such_module:X", "cannot import 'no_such_module'"),
                          ("agents.base:Nope", "agents.base has no 'Nope'"),
                          ("sticky", "valid methods: random, eigenoptions, successor_options, contrastive, soft_q, "
                                     "soft_q_authors, dsaa, plain, or a method of your own as package.module:Class")):
        with pytest.raises(ValueError, match=message):
            registry.check_method(name)


def test_changed_code_is_a_new_identity_and_never_resumes_old_runs(tmp_path, monkeypatch):
    """A plug-in's config hash covers its version, or its source file where it declares none: editing the
    file gives new runs instead of the stored ones."""
    from eval.presets import budget
    from eval.runner import make_specs

    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(registry, "_TABLE", dict(registry._TABLE))

    def digest(module: str, body: str) -> str:
        (tmp_path / f"{module}.py").write_text(textwrap.dedent(body))
        sys.modules.pop(module, None)
        registry._TABLE.pop(f"{module}:M", None)
        [spec] = make_specs("arm2d_hard", [f"{module}:M"], [0], "fair", "quick", budget("arm2d_hard", "quick", "fair"),
                            str(tmp_path), False)
        return spec["config_hash"]

    plain = "from agents.base import Method\nclass M(Method):\n    pretrain = solve = None\n"
    assert digest("unversioned", plain) == digest("unversioned", plain)
    assert digest("unversioned", plain) != digest("unversioned", plain + "# an edit\n")  # its source changed
    versioned = plain + "    version = '1'\n"
    assert digest("versioned", versioned) == digest("versioned", versioned + "# an edit\n")  # the version decides
    assert digest("versioned", versioned) != digest("versioned", versioned.replace("'1'", "'2'"))
    assert registry.method_identity("dsaa", "arm2d_hard") == {}  # the built-in methods' hashes are unchanged


def test_a_folder_with_its_own_agents_package_does_not_shadow_ours(tmp_path):
    """OGBench's layout has an agents/ package at the top; run from there, `python -m eval.run` imported it
    instead of dsaa-bench's and failed (ModuleNotFoundError: agents.registry). Now ours come first, and a
    warning names the folder's package."""
    (tmp_path / "agents").mkdir()
    (tmp_path / "agents" / "__init__.py").write_text("")
    result = _run(tmp_path, "eval.run", "--help")
    assert "usage: python -m eval.run" in result.stdout
    assert f"{tmp_path / 'agents'} shadows dsaa-bench's `agents` package" in result.stderr
    assert "shadows" not in _run(ROOT, "eval.run", "--help").stderr
