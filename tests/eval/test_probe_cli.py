"""eval.probe_cli: what the probes that repeat an arm's runs share."""

import pytest

from eval import probe_planner, probe_retraining


@pytest.mark.parametrize("probe", [probe_planner, probe_retraining], ids=lambda m: m.__name__)
def test_a_dsaa_probes_bad_arguments_are_refused_with_the_bad_value(probe, capsys):
    for argv, message in ((["--seeds", "a"], "--seeds"), (["--episodes", "0"], "--episodes must be"),
                          (["--experiment", "table1_grid_fair"], "invalid choice"),
                          (["--variants", "x:dsaa.walk.no_such_field=1"], "no_such_field")):
        with pytest.raises(SystemExit):
            probe.main([*argv, "--out", "unused"])
        assert message in capsys.readouterr().err
