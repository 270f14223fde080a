"""eval.metrics: diffusion time, IQM and its interval, probability of improvement, exact diffusion time."""


import numpy as np
import pytest
from rliable import metrics as rly_metrics
from scipy import stats

from eval.metrics import (bootstrap_mean_interval, diffusion_time, exact_diffusion_time, probability_of_improvement,
                          summarize, trailing_mean)


def test_diffusion_time_is_the_first_success_and_censors_at_the_cap():
    assert diffusion_time([False, False, True, True], cap=10) == (3, True)
    assert diffusion_time([True], cap=1) == (1, True)
    assert diffusion_time([False] * 5, cap=5) == (6, False)
    assert diffusion_time([False, False, True], cap=2) == (3, False)  # a success after the cap does not count
    with pytest.raises(ValueError, match="cap"):
        diffusion_time([True], cap=0)


def test_summary_matches_rliable_and_scipy_on_fixed_scores():
    scores = np.array([[1, 2, 3, 4], [5, 6, 7, 100], [2, 2, 2, 2]], dtype=float)
    summary = summarize(scores)
    assert summary.n == 12 and summary.mean == pytest.approx(scores.mean())
    assert summary.std == pytest.approx(scores.std())  # population std, as the paper
    assert summary.iqm == pytest.approx(rly_metrics.aggregate_iqm(scores))
    assert summary.iqm == pytest.approx(stats.trim_mean(scores.ravel(), 0.25))
    assert summary.ci_low <= summary.iqm <= summary.ci_high
    assert summarize(scores) == summary  # the bootstrap is seeded


def test_probability_of_improvement_counts_lower_times_and_higher_returns_as_better():
    assert probability_of_improvement([1, 1, 1], [5, 5, 5], lower_is_better=True) == pytest.approx(1.0)
    assert probability_of_improvement([5, 5], [1, 1], lower_is_better=True) == pytest.approx(0.0)
    assert probability_of_improvement([2, 2], [2, 2], lower_is_better=True) == pytest.approx(0.5)
    assert probability_of_improvement([5, 5], [1, 1], lower_is_better=False) == pytest.approx(1.0)
    # two of four runs beat every run of a baseline that never scores; the other two tie: (2 + 2 * 0.5) / 4
    assert probability_of_improvement([0, 0, 3, 7], [0, 0, 0], lower_is_better=False) == pytest.approx(0.75)


def test_exact_diffusion_of_a_run_uses_the_datas_model_and_the_methods_options(uniform_data):
    import suite
    from agents.baselines.eigenoptions import Eigenoptions
    from agents.baselines.random import RandomAgent
    from agents.baselines.flat_soft_q import SoftQAgent
    from agents.baselines.tabular import StateIndex
    from eval.runner import exact_diffusion

    layout = suite.make("fourrooms_grid").layout
    index = StateIndex.from_dataset(uniform_data)
    cells = [tuple(int(v) for v in obs) for obs in index.observations]
    assert len(cells) == 260  # the walk saw every cell: its model is the grid's
    position = {cell: i for i, cell in enumerate(cells)}
    true_model = np.array([[position[layout.step(cell, a)] for a in range(4)] for cell in cells])
    primitives = exact_diffusion(RandomAgent(uniform_data.obs_space, 4, seed=0), uniform_data)
    assert primitives == pytest.approx(exact_diffusion_time(true_model))
    eigen = Eigenoptions(uniform_data.obs_space, 4, seed=0)
    eigen.pretrain(uniform_data)
    with_options = exact_diffusion(eigen, uniform_data)
    assert 0 < with_options and with_options != pytest.approx(primitives)
    assert exact_diffusion(SoftQAgent(uniform_data.obs_space, 4, seed=0), uniform_data) is None


def test_exact_diffusion_time_of_a_hand_solved_chain():
    # states 0 - 1 - 2 on a path; a random walk over the moves available (two actions, -1 = not available)
    model = np.array([[1, -1], [0, 2], [1, -1]])
    # hitting times by hand: to 2 from 0 is 4 and from 1 is 3 (and symmetrically to 0); to 1 from 0 or 2 is 1
    assert exact_diffusion_time(model) == pytest.approx((1 + 4 + 3 + 3 + 4 + 1) / 6)
    # an option from 0 straight to 2 (through 1): from 0 the walk picks the move or the option, each half the time
    with_option = [[[1, 2]], [], []]
    # to 2: h0 = (1 + h1)/2 + 2/2, h1 = 1 + h0/2  ->  h0 = 8/3, h1 = 7/3; to 1 and to 0 the option is no faster
    expected = (1 + 8 / 3 + 3 + 7 / 3 + 4 + 1) / 6
    assert exact_diffusion_time(model, with_option) == pytest.approx(expected)


def test_return_curve_interval_stays_inside_the_observed_returns_and_is_seeded():
    returns = np.array([[0.0, 0.0, 5.0], [0.0, 4.0, 5.0], [0.0, 0.0, 5.0], [3.0, 0.0, 5.0]])
    low, high = bootstrap_mean_interval(returns, seed=3)
    assert np.all(low >= returns.min(axis=0)) and np.all(high <= returns.max(axis=0))  # normal CI: below 0
    assert np.all(low <= returns.mean(axis=0)) and np.all(returns.mean(axis=0) <= high)
    assert low[2] == high[2] == 5.0  # no spread, no band
    assert low[0] == 0.0 and 0.0 < high[0] < 3.0  # one seed of four scored: the band reaches above 0, not to it
    again = bootstrap_mean_interval(returns, seed=3)
    assert np.array_equal(low, again[0]) and np.array_equal(high, again[1])
    with pytest.raises(ValueError, match="no runs"):
        bootstrap_mean_interval(np.zeros((0, 3)))


def test_the_bootstrap_depends_on_its_seed_alone_and_leaves_numpy_global_state_alone():
    scores = np.arange(20, dtype=float).reshape(5, 4)
    np.random.seed(123)
    before = np.random.get_state()[1].copy()
    first = summarize(scores, seed=1)
    assert np.array_equal(np.random.get_state()[1], before)
    np.random.seed(999)  # another global state: the same interval
    assert summarize(scores, seed=1) == first


def test_episodes_to_threshold_is_the_authors_stopping_rule_and_censors_a_run_that_never_meets_it():
    from eval.metrics import episodes_to_threshold

    run = [False] * 10 + [True] * 8  # 8 of the last 10 first at episode 18: 0.8 > 0.7
    assert episodes_to_threshold(run) == (18, True)
    assert episodes_to_threshold(run, threshold=0.75) == (18, True)
    assert episodes_to_threshold(run[:-1]) == (18, False)  # 7 of 10 is not above 0.7: censored at 17 + 1
    assert episodes_to_threshold([True] * 10) == (11, False)  # the rule needs more than `window` episodes
    assert episodes_to_threshold([True] * 11) == (11, True)
    for window, threshold in ((0, 0.7), (10, 1.0), (10, -0.1)):
        with pytest.raises(ValueError, match="window must be a positive integer"):
            episodes_to_threshold(run, window, threshold)


def test_success_curves_pad_a_stopped_run_with_successes_and_say_how_many_run():
    from eval.metrics import success_curves

    padded, unpadded, running = success_curves([[False, True], [False, False, False, True]], 5, stopped=[True, False])
    np.testing.assert_allclose(padded, [0.0, 0.5, 0.5, 1.0, 0.5])  # run 1 counts 1 after it stopped; run 2 0 after
    np.testing.assert_allclose(unpadded[:4], [0.0, 0.5, 0.0, 1.0])
    assert np.isnan(unpadded[4]) and list(running) == [2, 2, 1, 1, 0]
    with pytest.raises(ValueError, match="needs runs and a positive length"):
        success_curves([], 5)


def test_the_trailing_mean_is_the_rate_the_stopping_rule_reads():
    """Each episode's mean over the last `window` (all so far before that), row by row."""
    successes = [[1, 0, 0, 1, 1, 1], [0, 0, 0, 0, 0, 1]]
    np.testing.assert_allclose(trailing_mean(successes, 3), [[1, 0.5, 1 / 3, 1 / 3, 2 / 3, 1],
                                                             [0, 0, 0, 0, 0, 1 / 3]])
    np.testing.assert_allclose(trailing_mean(successes, 1), successes)
    assert trailing_mean([[1, 1]], 10).tolist() == [[1.0, 1.0]]  # a window longer than the run
    with pytest.raises(ValueError, match="window must be a positive integer, got 0"):
        trailing_mean(successes, 0)
