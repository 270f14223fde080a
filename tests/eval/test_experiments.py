"""The declared experiments (eval.experiments): their archives, their seeds, and run -> archive end to end."""

import pytest

from eval import archive, experiments, report
from eval.experiments import EXPERIMENTS, RunExperiment


def _run_experiments():
    """The run experiments with an archive (one declared but not run yet has none: the report says so)."""
    return [e for e in EXPERIMENTS.values() if isinstance(e, RunExperiment) and report.archived(e.name)]


def test_list_names_every_experiment_and_each_has_its_archive(capsys):
    """Every archive is a declared experiment's; every experiment that today's code cannot rerun (legacy,
    reference data, runs of an older commit) has one, and so does each that the README's table reads."""
    assert experiments.main(["list"]) == 0
    out = capsys.readouterr().out
    for name, experiment in EXPERIMENTS.items():
        assert name in out
        rerunnable = isinstance(experiment, experiments.AbstractionExperiment) or \
            (isinstance(experiment, RunExperiment) and experiment.runnable)
        if not rerunnable or name.startswith("table1_"):
            header, records = archive.read(experiments.archive_path(name))
            assert header["experiment"] == name and records
    assert {p.name.removesuffix(".jsonl.gz") for p in experiments.ARCHIVES.glob("*.jsonl.gz")} <= set(EXPERIMENTS)


@pytest.mark.parametrize("experiment", _run_experiments(), ids=lambda e: e.name)
def test_an_experiments_archive_holds_each_declared_seed_of_each_arm_with_todays_config(experiment):
    """Every own arm has exactly the declared seeds archived (an experiment of today's arms: a subset, the
    rest still to run), and where a run recorded its config hash it is the one today's code computes: a
    change of a default that would change these runs fails here."""
    runs = archive.runs_of(experiments.archive_path(experiment.name))
    for label, arm in experiment.arms.items():
        source, source_arm = arm.shared_from or (experiment.name, label)
        found = [r for r in archive.runs_of(experiments.archive_path(source)) if r["method"] == source_arm]
        if experiment.runnable and not experiment.name.startswith("table1_"):
            # seeds may still be to run: every archived one is declared, once (the report names the rest)
            mine = [r["seed"] for r in found]
            assert len(mine) == len(set(mine)) and set(mine) <= set(experiment.seeds), label
        else:
            assert set(experiment.seeds) <= {r["seed"] for r in found}, label
            if arm.shared_from is None:
                assert sorted(r["seed"] for r in runs if r["method"] == label) == sorted(experiment.seeds), label
        if experiment.runnable:  # runs of an older commit hash that commit's defaults
            digest = experiments.config_hash(experiment, label)
            assert {r["config_hash"] for r in found} - {None} <= {digest}, label
        assert all(r["task"] == experiment.task and r["protocol"] == experiment.protocol for r in found)
    assert {r["method"] for r in runs} <= set(experiment.arms)


@pytest.mark.parametrize("name", ["smdp_choice_arm2d_easy", "smdp_choice_arm2d_hard", "smdp_choice_arm10_easy"])
def test_an_smdp_ablation_runs_on_the_seeds_its_main_runs_rewarded(name):
    """Elsewhere the SMDP values stay 0 and the walk alone would repeat the run."""
    experiment = EXPERIMENTS[name]
    source, arm = experiment.arms["dsaa"].shared_from
    main = [r for r in report.experiment_runs(source) if r["method"] == arm]
    assert tuple(report.seeds_rewarded(main)) == experiment.seeds


def test_seeds_parse_and_bad_requests_are_named(capsys):
    assert experiments.parse_seeds("0-3,7") == (0, 1, 2, 3, 7)
    for text in ("a-b", "-1", ""):
        with pytest.raises(ValueError, match="--seeds"):
            experiments.parse_seeds(text)
    assert experiments.main(["run", "nope"]) == 2
    assert "unknown experiment 'nope'; valid experiments: table1_grid_paper" in capsys.readouterr().err
    assert experiments.main(["run", "legacy_offset_seeding"]) == 2
    assert "git checkout e335eaa" in capsys.readouterr().err
    assert experiments.main(["run", "figure7e_hard", "--seeds", "12"]) == 2
    assert "declares seeds 0-9, not 12" in capsys.readouterr().err
    assert experiments.main(["run", "figure7e_easy", "--arms", "dsaa,nope"]) == 2
    assert "figure7e_easy has no arm nope of its own; its arms: random, soft_q_authors, dsaa" in capsys.readouterr().err
    assert experiments.main(["run", "figure1", "--arms", "dsaa"]) == 2
    assert "--arms: figure1 is an experiment of kind 'exact', not eval.run" in capsys.readouterr().err
    assert experiments.main(["run", "arms_one_action", "--seeds", "3"]) == 2  # it has none: never ignored silently
    assert "--seeds: arms_one_action is an experiment of kind 'probe', which has no seeds" in capsys.readouterr().err
    assert experiments.main(["run", "arm2d_hard"]) == 2  # runs of an older protocol: the commit that repeats them
    assert f"git checkout {experiments.PRETRAINED_PROTOCOL}" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        experiments.main(["frobnicate"])


def test_run_then_archive_resumes_from_the_store_and_the_archive(tmp_path, monkeypatch, capsys):
    """A tiny declared experiment: `run` stores its runs, `archive` writes them, a second `run` has nothing
    to do, and an archived run that the store contradicts is refused."""
    tiny = RunExperiment("tiny", "(a test)", "arm2d_hard", "fair", "quick",
                         {"random": experiments.Arm("random")}, (0, 1))
    monkeypatch.setitem(EXPERIMENTS, "tiny", tiny)
    monkeypatch.setattr(experiments, "ARCHIVES", tmp_path / "archives")
    out = tmp_path / "runs"
    assert experiments.main(["run", "tiny", "--seeds", "1", "--out", str(out)]) == 0
    assert "tiny/random: 1 runs, 0 already archived or in" in capsys.readouterr().out
    path = experiments.archive_experiment("tiny", out, tmp_path / "archives")
    _, records = archive.read(path)
    assert [(r["arm"], r["seed"], r["config_hash"]) for r in records] == [
        ("random", 1, experiments.config_hash(tiny, "random"))]
    assert records[0]["provenance"]["cpu"]["torch_capability"]  # the CPU kind travels with the run
    assert experiments.main(["archive", "tiny", "--out", str(out), "--note", "seed 0 is to run"]) == 0
    assert archive.read(path)[0]["note"] == "seed 0 is to run"  # kept by a later archive, removed by ''
    experiments.archive_experiment("tiny", out, tmp_path / "archives")
    assert archive.read(path)[0]["note"] == "seed 0 is to run"
    assert experiments.main(["run", "tiny", "--seeds", "1", "--out", str(tmp_path / "elsewhere")]) == 0
    assert "1 already archived or in" in capsys.readouterr().out  # a fresh machine resumes from the archive
    tampered = [{**records[0], "metrics": {**records[0]["metrics"], "final_return": 99.0}}]
    archive.write(path, "tiny", tampered)
    with pytest.raises(archive.ArchiveError, match="other results than the store's"):
        experiments.archive_experiment("tiny", out, tmp_path / "archives")


def test_reference_runs_are_the_archived_reference_experiments_and_skip_those_not_run(tmp_path, monkeypatch, capsys):
    """`eval.leaderboard --reference` on a task whose reference experiment was declared but not archived
    raised ArchiveError (a traceback); it now pools what is archived and names what is still to run."""
    from eval import leaderboard

    key = ("arm2d_easy_code", "paper", "paper")
    assert experiments.reference_experiments([key]) == ["figure7e_easy"]
    runs = experiments.reference_runs([key])
    assert runs and {(r["task"], r["protocol"], r["preset"]) for r in runs} == {key}
    mine = tmp_path / "mine"  # a user's store of that task: the archived runs themselves will do
    archive.into_store(experiments.archive_path("figure7e_easy"), mine)
    monkeypatch.setattr(experiments, "ARCHIVES", tmp_path / "none")  # no archive: every reference still to run
    assert experiments.reference_runs([key]) == []
    with pytest.raises(SystemExit):
        leaderboard.main(["--runs", str(mine), "--reference", "--out", str(tmp_path / "out")])
    assert "declared but not run yet: figure7e_easy (python -m eval.experiments run NAME" in capsys.readouterr().err


def test_every_task_has_a_declared_reference_experiment_at_the_paper_preset():
    """Issue 45: arm10_hard had no reference run at all, not even a declared one to run."""
    import suite

    for task in suite.TASKS:
        protocols = ("fair", "paper") if not task.endswith("_code") else ("paper",)
        assert any(experiments.reference_experiments([(task, p, "paper")]) for p in protocols), task


def test_the_quickstart_experiment_is_the_main_command_as_it_runs():
    """The README shows the quickstart archive as what `python -m eval.run --task arm2d_hard` prints: the
    experiment must schedule exactly the command's runs (task, budgets, configs and their hashes, seeds)."""
    from eval import run

    def identity(spec):  # where the runs go and whether they film are not part of a run's result
        return sorted((k, repr(v)) for k, v in spec.items() if k not in {"out", "video", "video_steps"})

    experiment = EXPERIMENTS["quickstart"]
    declared = [s for arm in experiment.arms.values() for s in experiments.arm_spec(experiment, arm, experiment.seeds,
                                                                                    "unused")]
    command = run.parse_args(["--task", "arm2d_hard"]).specs
    assert sorted(map(identity, declared)) == sorted(map(identity, command))
    assert not experiment.reference
