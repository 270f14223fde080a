"""eval.check_iterations: reruns an archived arm seed's exploration iterations and compares them."""

import re

import pytest


@pytest.mark.slow
def test_check_iterations_compares_a_rerun_with_the_archived_iterations(monkeypatch, capsys):
    """On a tiny budget it cannot match the paper-budget run, and must say so; it takes the seeding and the
    overrides from the archived run and its declared arm."""
    import agents.dsaa.abstraction
    import agents.dsaa.agent
    from eval import check_iterations as check
    from eval import presets

    tiny = presets.Budget(2000, 1, 1, 1, 100, training_scale=0.01, exploration_iterations=2)
    monkeypatch.setattr(presets, "PRETRAINED_ARMS", tiny)
    entropy, train = agents.dsaa.abstraction.negative_entropy, agents.dsaa.agent.train_abstraction
    coverage = agents.dsaa.agent.coverage
    assert check.main(["--task", "arm2d_hard", "--experiment", "legacy_offset_seeding", "--arm", "dsaa_beta2",
                       "--set", "dsaa.abstraction.beta=2", "--seed", "0"]) == 1
    out = capsys.readouterr().out
    assert "| iteration | data balance | committed |" in out and "some iterations differ" in out
    assert "Retrained with the archived run's seeding, 'offset' (agents.dsaa.agent.iteration_seeds)." in out
    assert re.search(r"^\| 1 \| [0-9.]+ \| [0-9.]+ \| \d+ \| \d+ \| \d+ \| [\d,]+ \|", out, re.M)
    final = re.findall(r"^\| (\d) \| ([\d,]+) \| ([\d,]+) \| [-\d, ]+ \|$", out, re.M)
    assert [int(s) for s, _, _ in final] == list(range(8))  # the arms' N = 8 abstract states
    assert sum(int(n.replace(",", "")) for _, n, _ in final) == tiny.reward_free_steps
    assert all(int(b.replace(",", "")) <= int(n.replace(",", "")) for _, n, b in final)
    restored = (agents.dsaa.abstraction.negative_entropy, agents.dsaa.agent.train_abstraction,
                agents.dsaa.agent.coverage)
    assert restored == (entropy, train, coverage)
    # --iterations 1: the abstraction of the seed's uniform data alone, against the archived iteration 0
    check.main(["--task", "arm10_easy", "--arm", "dsaa_beta2", "--seed", "8", "--iterations", "1"])
    out = capsys.readouterr().out
    assert re.findall(r"^\| (\d) \| [0-9.]+ \| [0-9.]+ \| \d+ \| \d+ \| \d+ \| [\d,]+ \|", out, re.M) == ["0"]
    assert "Retrained with the archived run's seeding, 'independent'" in out  # the fixed runs name theirs
    for bad in (["--seed", "99"],  # no such archived seed
                ["--iterations", "3", "--seed", "0"],  # more than the preset's 2
                ["--arm", "dsaa_beta2", "--seed", "0"],  # arm2d_hard's experiment has no such arm
                ["--experiment", "nope", "--seed", "0"],
                ["--set", "dsaa.abstraction.betta=2", "--seed", "0"]):
        with pytest.raises(SystemExit):
            check.main(["--task", "arm2d_hard", *bad])
    errors = capsys.readouterr().err
    for named in ("seed 99", "--iterations must be in 1..2 (the preset's), got 3", "no runs of arm 'dsaa_beta2'",
                  "'nope'", "betta"):
        assert named in errors, named
