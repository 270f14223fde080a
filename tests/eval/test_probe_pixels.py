"""eval.probe_pixels: can the CNN see the rooms, and which abstraction does DSAA's loss prefer?"""

import csv

import numpy as np
import pytest

from eval import probe_pixels as probe


def test_probe_pixels_tells_whether_the_cnn_can_see_the_rooms_and_which_abstraction_the_loss_prefers(tmp_path,
                                                                                                      capsys):
    """docs/probe_pixels.py on a small grid budget: the fresh CNN tells the cells apart, trained on the room
    labels it finds the rooms exactly, and DSAA's loss still scores the constant abstraction (Gumbel noise,
    a uniform marginal) below the rooms, whose SR error is higher."""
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
